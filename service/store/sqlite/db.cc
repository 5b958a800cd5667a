#include "service/store/sqlite/db.h"

#include <sqlite3.h>

#include <mutex>

namespace ra::service::sqlite {

void DisableUris() {
  static std::once_flag once;
  // SQLITE_MISUSE only if SQLite was initialised before (nothing here does that); the
  // `file:` refusal in OpenStore still holds then.
  std::call_once(once, [] { sqlite3_config(SQLITE_CONFIG_URI, 0); });
}

Result<std::string> ResolveFile(const std::string& path) {
  DisableUris();
  sqlite3* db = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX,
                                 nullptr);
  if (rc != SQLITE_OK) {
    std::string msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    sqlite3_close(db);
    return MakeError(ErrorKind::kIo, "store_open_failed", "cannot open store '" + path + "': " + msg);
  }
  const char* name = sqlite3_db_filename(db, "main");
  std::string out = name && *name ? name : path;
  sqlite3_close(db);
  return out;
}

Result<std::unique_ptr<Connection>> Connection::Open(const std::string& path, bool read_only,
                                                     int busy_timeout_ms) {
  DisableUris();
  sqlite3* db = nullptr;
  const int flags = (read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE) |
                    SQLITE_OPEN_NOMUTEX;
  const int rc = sqlite3_open_v2(path.c_str(), &db, flags, nullptr);
  if (rc != SQLITE_OK) {
    std::string msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    sqlite3_close(db);
    return MakeError(ErrorKind::kIo, "store_open_failed",
                     "cannot open store '" + path + "': " + msg);
  }
  sqlite3_busy_timeout(db, busy_timeout_ms);
  sqlite3_extended_result_codes(db, 1);
  return std::unique_ptr<Connection>(new Connection(db));
}

Connection::~Connection() {
  cache_.clear();  // finalize statements before closing
  sqlite3_close(db_);
}

Error Connection::LastError(std::string_view what) const {
  const int rc = sqlite3_errcode(db_);
  const bool constraint = (rc & 0xff) == SQLITE_CONSTRAINT;
  return Error{constraint ? ErrorKind::kConflict : ErrorKind::kIo,
               constraint ? "constraint_violation" : "store_error",
               std::string(what) + ": " + sqlite3_errmsg(db_),
               {},
               {}};
}

Status Connection::Exec(std::string_view sql) {
  char* err = nullptr;
  const std::string text(sql);
  if (sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    return MakeError(ErrorKind::kIo, "store_error", "store: " + msg);
  }
  return {};
}

Result<Statement*> Connection::Prepare(const std::string& sql) {
  auto it = cache_.find(sql);
  if (it != cache_.end()) {
    it->second->Reset();
    return it->second.get();
  }
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v3(db_, sql.c_str(), static_cast<int>(sql.size()),
                         SQLITE_PREPARE_PERSISTENT, &stmt, nullptr) != SQLITE_OK) {
    return std::unexpected(LastError("prepare"));
  }
  auto owned = std::make_unique<Statement>(*this, stmt);
  Statement* raw = owned.get();
  cache_.emplace(sql, std::move(owned));
  return raw;
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

void Statement::Reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

Statement& Statement::Bind(int index, std::string_view text) {
  sqlite3_bind_text(stmt_, index, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT);
  return *this;
}
Statement& Statement::Bind(int index, std::int64_t value) {
  sqlite3_bind_int64(stmt_, index, value);
  return *this;
}
Statement& Statement::Bind(int index, double value) {
  sqlite3_bind_double(stmt_, index, value);
  return *this;
}
Statement& Statement::BindBlob(int index, std::string_view bytes) {
  sqlite3_bind_blob64(stmt_, index, bytes.data(), bytes.size(), SQLITE_TRANSIENT);
  return *this;
}
Statement& Statement::BindNull(int index) {
  sqlite3_bind_null(stmt_, index);
  return *this;
}
Statement& Statement::BindOptional(int index, std::optional<double> value) {
  return value ? Bind(index, *value) : BindNull(index);
}
Statement& Statement::BindTextOrNull(int index, std::string_view text) {
  return text.empty() ? BindNull(index) : Bind(index, text);
}

Result<bool> Statement::Step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  Error e = conn_.LastError("step");
  sqlite3_reset(stmt_);
  return std::unexpected(std::move(e));
}

Status Statement::Run() {
  for (;;) {
    RA_ASSIGN_OR_RETURN(auto row, Step());
    if (!row) return {};
  }
}

std::string Statement::Text(int col) const {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, col));
  if (!p) return {};
  return std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col)));
}
std::int64_t Statement::Int(int col) const { return sqlite3_column_int64(stmt_, col); }
double Statement::Real(int col) const { return sqlite3_column_double(stmt_, col); }
std::optional<double> Statement::OptionalReal(int col) const {
  if (sqlite3_column_type(stmt_, col) == SQLITE_NULL) return std::nullopt;
  return sqlite3_column_double(stmt_, col);
}
std::string Statement::Blob(int col) const {
  const void* p = sqlite3_column_blob(stmt_, col);
  if (!p) return {};
  return std::string(static_cast<const char*>(p),
                     static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col)));
}
bool Statement::Null(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
int Statement::Changes() const { return sqlite3_changes(conn_.handle()); }

Transaction::~Transaction() {
  if (open_) (void)conn_.Exec("ROLLBACK");
}

Status Transaction::Begin() {
  if (auto s = conn_.Exec("BEGIN IMMEDIATE"); !s) return s;
  open_ = true;
  return {};
}

Status Transaction::Commit() {
  if (auto s = conn_.Exec("COMMIT"); !s) return s;
  open_ = false;
  return {};
}

}  // namespace ra::service::sqlite
