#include "service/store/postgres/db.h"

#include <libpq-fe.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace ra::service::pg {
namespace {

// NOTICEs ("relation already exists, skipping") are not ours to print on stderr.
void IgnoreNotice(void*, const char*) {}

std::string Trimmed(const char* s) {
  std::string out = s ? s : "";
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

}  // namespace

Param Text(std::string_view s) { return {std::string(s), false}; }
Param TextOrNull(std::string_view s) { return s.empty() ? Param{} : Text(s); }
Param Int(std::int64_t v) { return {std::to_string(v), false}; }
Param Real(double v) {
  // 17 significant digits: the double comes back bit for bit.
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return {std::string(buf), false};
}
Param OptionalReal(std::optional<double> v) { return v ? Real(*v) : Param{}; }
Param Bytes(std::string_view b) { return {std::string(b), true}; }

Rows& Rows::operator=(Rows&& o) noexcept {
  if (this != &o) {
    if (r_) PQclear(r_);
    r_ = o.r_;
    o.r_ = nullptr;
  }
  return *this;
}
Rows::~Rows() {
  if (r_) PQclear(r_);
}
int Rows::Count() const { return PQntuples(r_); }
int Rows::Affected() const { return std::atoi(PQcmdTuples(r_)); }
bool Rows::Null(int row, int col) const { return PQgetisnull(r_, row, col) != 0; }
std::string Rows::Text(int row, int col) const {
  if (Null(row, col)) return "";
  return std::string(PQgetvalue(r_, row, col), static_cast<std::size_t>(PQgetlength(r_, row, col)));
}
std::int64_t Rows::Int(int row, int col) const {
  return Null(row, col) ? 0 : std::strtoll(PQgetvalue(r_, row, col), nullptr, 10);
}
double Rows::Real(int row, int col) const { return Null(row, col) ? 0 : std::strtod(PQgetvalue(r_, row, col), nullptr); }
std::optional<double> Rows::OptionalReal(int row, int col) const {
  if (Null(row, col)) return std::nullopt;
  return Real(row, col);
}

Result<std::unique_ptr<Connection>> Connection::Open(const std::string& url) {
  // The URL is expanded by libpq; a connect timeout keeps an unreachable host from
  // hanging start-up (a URL that sets its own connect_timeout keeps it).
  const bool has_timeout = url.find("connect_timeout=") != std::string::npos;
  const char* keys[] = {"dbname", "application_name", has_timeout ? nullptr : "connect_timeout", nullptr};
  const char* values[] = {url.c_str(), "rewardaudit", has_timeout ? nullptr : "5", nullptr};
  PGconn* c = PQconnectdbParams(keys, values, 1);
  if (c == nullptr) return MakeError(ErrorKind::kUnavailable, "store_unreachable", "out of memory connecting");
  if (PQstatus(c) != CONNECTION_OK) {
    const std::string msg = Trimmed(PQerrorMessage(c));
    PQfinish(c);
    const bool bad_url = msg.find("invalid") != std::string::npos || msg.find("missing") != std::string::npos;
    return MakeError(bad_url ? ErrorKind::kInvalidArgument : ErrorKind::kUnavailable,
                     bad_url ? "bad_store_url" : "store_unreachable",
                     "cannot connect to the PostgreSQL store: " + msg);
  }
  PQsetNoticeProcessor(c, IgnoreNotice, nullptr);
  return std::unique_ptr<Connection>(new Connection(c));
}

Connection::~Connection() { PQfinish(conn_); }

bool Connection::Broken() const { return PQstatus(conn_) != CONNECTION_OK; }

bool Connection::Reset() {
  PQreset(conn_);
  return !Broken();
}

Error Connection::LastError(PGresult* r) const {
  const char* state = r ? PQresultErrorField(r, PG_DIAG_SQLSTATE) : nullptr;
  const std::string sqlstate = state ? state : "";
  std::string msg = Trimmed(r ? PQresultErrorMessage(r) : PQerrorMessage(conn_));
  if (msg.empty()) msg = Trimmed(PQerrorMessage(conn_));
  // Class 08 (connection exception), 57P0x (the server is shutting down or restarting),
  // 40001/40P01 (serialization failure, deadlock): the statement may succeed if retried.
  if (Broken() || sqlstate.starts_with("08") || sqlstate.starts_with("57P") || sqlstate == "40001" ||
      sqlstate == "40P01") {
    return Error{ErrorKind::kUnavailable, "db_unavailable", "PostgreSQL: " + msg, {}, {}};
  }
  if (sqlstate == "23505") return Error{ErrorKind::kConflict, "unique_violation", "PostgreSQL: " + msg, {}, {}};
  return Error{ErrorKind::kIo, "db_error", "PostgreSQL: " + msg + (sqlstate.empty() ? "" : " (" + sqlstate + ")"), {}, {}};
}

Result<Rows> Connection::Exec(const std::string& sql, const std::vector<Param>& params, bool binary_result) {
  std::vector<const char*> values(params.size());
  std::vector<int> lengths(params.size()), formats(params.size());
  for (std::size_t i = 0; i < params.size(); ++i) {
    values[i] = params[i].value ? params[i].value->data() : nullptr;
    lengths[i] = params[i].value ? static_cast<int>(params[i].value->size()) : 0;
    formats[i] = params[i].binary ? 1 : 0;
  }
  PGresult* r = PQexecParams(conn_, sql.c_str(), static_cast<int>(params.size()), nullptr, values.data(),
                             lengths.data(), formats.data(), binary_result ? 1 : 0);
  const ExecStatusType st = r ? PQresultStatus(r) : PGRES_FATAL_ERROR;
  if (st != PGRES_COMMAND_OK && st != PGRES_TUPLES_OK) {
    Error e = LastError(r);
    if (r) PQclear(r);
    return std::unexpected(std::move(e));
  }
  return Rows(r);
}

Status Connection::Script(const std::string& sql) {
  PGresult* r = PQexec(conn_, sql.c_str());
  const ExecStatusType st = r ? PQresultStatus(r) : PGRES_FATAL_ERROR;
  if (st != PGRES_COMMAND_OK && st != PGRES_TUPLES_OK) {
    Error e = LastError(r);
    if (r) PQclear(r);
    return std::unexpected(std::move(e));
  }
  PQclear(r);
  return {};
}

Transaction::~Transaction() {
  if (open_) (void)c_.Script("ROLLBACK");
}
Status Transaction::Begin(Durability durability) {
  // A later durable commit flushes the WAL up to itself, so whatever it was built on (a
  // job's outcome on its tasks' results) is on disk with it.
  const char* sql =
      durability == Durability::kDurable ? "BEGIN" : "BEGIN; SET LOCAL synchronous_commit TO OFF";
  if (auto s = c_.Script(sql); !s) return s;
  open_ = true;
  return {};
}
Status Transaction::Commit() {
  auto s = c_.Script("COMMIT");
  open_ = false;  // a failed COMMIT has rolled back already
  return s;
}

}  // namespace ra::service::pg
