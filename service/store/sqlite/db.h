// A thin RAII layer over the SQLite C API: connection, cached prepared statements,
// transactions. Errors come back as Result with ErrorKind::kIo (kConflict for
// constraint violations). Only service/store/ sees sqlite3.h.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>

#include "common/error.h"

struct sqlite3;
struct sqlite3_stmt;

namespace ra::service::sqlite {

class Statement;

// SQLite URI file names are off for the whole process (SQLITE_CONFIG_URI 0, set once
// before the first open; Debian builds SQLite with URIs on): `file:ra.db` would otherwise
// open ra.db while the server lock (service/server_lock.cc) sits on a file literally named
// `file:ra.db` (docs/service.md, "One server per store"). Every open below calls it.
void DisableUris();

// The absolute name of the file SQLite opens for `path` (sqlite3_db_filename), creating
// it when missing like the store does; the server lock is taken on exactly this file.
Result<std::string> ResolveFile(const std::string& path);

class Connection {
 public:
  static Result<std::unique_ptr<Connection>> Open(const std::string& path, bool read_only,
                                                  int busy_timeout_ms);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // Runs one or more statements without results.
  Status Exec(std::string_view sql);
  // A prepared statement for `sql`, compiled once per connection and reset for reuse.
  Result<Statement*> Prepare(const std::string& sql);

  Error LastError(std::string_view what) const;
  sqlite3* handle() const { return db_; }

 private:
  explicit Connection(sqlite3* db) : db_(db) {}
  sqlite3* db_;
  std::unordered_map<std::string, std::unique_ptr<Statement>> cache_;
};

// Bind parameters are 1-based like SQLite's. Step() returns true while a row is ready.
class Statement {
 public:
  Statement(Connection& conn, sqlite3_stmt* stmt) : conn_(conn), stmt_(stmt) {}
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  void Reset();
  Statement& Bind(int index, std::string_view text);
  Statement& Bind(int index, std::int64_t value);
  Statement& Bind(int index, double value);
  Statement& BindBlob(int index, std::string_view bytes);
  Statement& BindNull(int index);
  Statement& BindOptional(int index, std::optional<double> value);
  Statement& BindTextOrNull(int index, std::string_view text);  // empty ⇒ NULL

  Result<bool> Step();
  // Steps to completion (for statements without rows).
  Status Run();

  std::string Text(int col) const;  // NULL ⇒ ""
  std::int64_t Int(int col) const;
  double Real(int col) const;
  std::optional<double> OptionalReal(int col) const;
  std::string Blob(int col) const;
  bool Null(int col) const;  // the column's value is SQL NULL
  int Changes() const;

 private:
  Connection& conn_;
  sqlite3_stmt* stmt_;
};

// `var`: the prepared statement for `sql` on `conn`, or the caller returns the error.
#define RA_TRY_STMT(var, conn, sql)                      \
  auto var##_r = (conn).Prepare(sql);                    \
  if (!var##_r) return std::unexpected(var##_r.error()); \
  Statement& var = **var##_r

// BEGIN IMMEDIATE … COMMIT; rolls back unless Commit() succeeded.
class Transaction {
 public:
  explicit Transaction(Connection& conn) : conn_(conn) {}
  ~Transaction();
  Status Begin();
  Status Commit();

 private:
  Connection& conn_;
  bool open_ = false;
};

}  // namespace ra::service::sqlite
