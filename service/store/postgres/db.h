// A thin RAII layer over libpq: connection, result, parameters, transaction and a fixed
// pool of connections (pool.h). Only service/store/postgres/ sees libpq-fe.h. Every statement
// uses text parameters ($1, $2 …) except artifact bytes, which travel as binary so no
// escaping touches them. Errors come back as Result: kUnavailable "db_unavailable" when
// the connection is gone (the caller may retry after Reset), kConflict for unique
// violations, kIo for the rest.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/error.h"

typedef struct pg_conn PGconn;
typedef struct pg_result PGresult;

namespace ra::service::pg {

// One bound parameter: NULL, text or raw bytes.
struct Param {
  std::optional<std::string> value;  // nullopt ⇒ SQL NULL
  bool binary = false;               // bytea sent as raw bytes
};
Param Text(std::string_view s);
Param TextOrNull(std::string_view s);  // empty ⇒ NULL
Param Int(std::int64_t v);
Param Real(double v);
Param OptionalReal(std::optional<double> v);
Param Bytes(std::string_view b);

class Rows {
 public:
  explicit Rows(PGresult* r) : r_(r) {}
  Rows(Rows&& o) noexcept : r_(o.r_) { o.r_ = nullptr; }
  Rows& operator=(Rows&& o) noexcept;
  Rows(const Rows&) = delete;
  ~Rows();

  int Count() const;
  int Affected() const;  // rows an INSERT/UPDATE/DELETE touched
  bool Null(int row, int col) const;
  std::string Text(int row, int col) const;  // NULL ⇒ ""
  std::int64_t Int(int row, int col) const;
  double Real(int row, int col) const;
  std::optional<double> OptionalReal(int row, int col) const;

 private:
  PGresult* r_;
};

// Row `i` of `rows`, read by column: the row view rows.h's decoders take.
class Row {
 public:
  Row(const Rows& rows, int i) : rows_(rows), i_(i) {}
  std::string Text(int col) const { return rows_.Text(i_, col); }
  std::int64_t Int(int col) const { return rows_.Int(i_, col); }
  double Real(int col) const { return rows_.Real(i_, col); }
  std::optional<double> OptionalReal(int col) const { return rows_.OptionalReal(i_, col); }

 private:
  const Rows& rows_;
  int i_;
};

// The database's clock in Unix ms: leases and heartbeats are judged by one clock, not by
// each host's.
inline constexpr const char* kNowMs = "(EXTRACT(EPOCH FROM clock_timestamp()) * 1000)::BIGINT";

#define RA_PG_TRY(var, expr) \
  auto var = (expr);         \
  if (!var) return std::unexpected(var.error())

class Connection {
 public:
  // `url`: a libpq connection URI (postgresql://user@host:port/db?…).
  static Result<std::unique_ptr<Connection>> Open(const std::string& url);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  Result<Rows> Exec(const std::string& sql, const std::vector<Param>& params = {}, bool binary_result = false);
  // Several statements, no parameters, no rows (migrations).
  Status Script(const std::string& sql);
  bool Broken() const;
  // Reconnects a broken connection (after a database restart); false if it is still down.
  bool Reset();

 private:
  explicit Connection(PGconn* c) : conn_(c) {}
  Error LastError(PGresult* r) const;
  PGconn* conn_;
};

// What a committed transaction may lose if the database crashes (not on a clean restart).
enum class Durability {
  kDurable,       // nothing: COMMIT waits for the WAL flush
  kRecomputable,  // its last fraction of a second: what it writes can be redone (docs/scale-out.md)
};

// BEGIN … COMMIT; rolls back unless Commit() succeeded.
class Transaction {
 public:
  explicit Transaction(Connection& c) : c_(c) {}
  ~Transaction();
  Status Begin(Durability durability = Durability::kDurable);
  Status Commit();

 private:
  Connection& c_;
  bool open_ = false;
};

}  // namespace ra::service::pg
