// The per-table check of `rewardaudit migrate`: SHA-256 over the canonical text of each row
// in primary-key order, computed from cells (migrate_table.h), so SQLite and PostgreSQL
// give the same digest for the same rows whatever their column types are called. The only
// file of service/ops/ that sees OpenSSL.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "service/ops/migrate_table.h"

namespace ra::service::ops {

// A row's canonical text, one field per column: "N" for NULL, "I<decimal>" for an integer,
// "R<shortest round-trip decimal>" for a double, "T<length>:<bytes>" for text and
// "B<length>:<bytes>" for bytes, each field ended by ';'. Lengths make it unambiguous.
std::string CanonicalRow(const TableShape& shape, const RowCells& row);

class TableDigest {
 public:
  // The column names and types open the digest: a column renamed or retyped on one side
  // changes it even in an empty table.
  explicit TableDigest(const TableShape& shape);
  ~TableDigest();
  TableDigest(const TableDigest&) = delete;
  TableDigest& operator=(const TableDigest&) = delete;

  void Add(const RowCells& row);
  std::int64_t rows() const { return rows_; }
  std::string Hex();  // lower-case hex; ends the digest

 private:
  struct Ctx;
  const TableShape& shape_;
  std::unique_ptr<Ctx> ctx_;
  std::int64_t rows_ = 0;
};

}  // namespace ra::service::ops
