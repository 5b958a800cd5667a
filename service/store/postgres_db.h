// A thin RAII layer over libpq: connection, result, parameters, transaction and a fixed
// pool of connections. Only service/store/postgres_*.cc see libpq-fe.h. Every statement
// uses text parameters ($1, $2 …) except artifact bytes, which travel as binary so no
// escaping touches them. Errors come back as Result: kUnavailable "db_unavailable" when
// the connection is gone (the caller may retry after Reset), kConflict for unique
// violations, kIo for the rest.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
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

// BEGIN … COMMIT; rolls back unless Commit() succeeded.
class Transaction {
 public:
  explicit Transaction(Connection& c) : c_(c) {}
  ~Transaction();
  Status Begin();
  Status Commit();

 private:
  Connection& c_;
  bool open_ = false;
};

// `size` connections shared by the store's callers; a caller waits for a free one.
class Pool {
 public:
  class Lease {
   public:
    Lease(Pool* p, Connection* c) : pool_(p), conn_(c) {}
    Lease(Lease&& o) noexcept : pool_(o.pool_), conn_(o.conn_) { o.pool_ = nullptr; }
    Lease(const Lease&) = delete;
    ~Lease() {
      if (pool_) pool_->Release(conn_);
    }
    Connection& operator*() const { return *conn_; }
    Connection* operator->() const { return conn_; }

   private:
    Pool* pool_;
    Connection* conn_;
  };

  explicit Pool(std::vector<std::unique_ptr<Connection>> conns);
  // A free connection, reconnected first if the database dropped it.
  Lease Acquire();

 private:
  void Release(Connection* c);
  std::vector<std::unique_ptr<Connection>> conns_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::vector<Connection*> free_;
};

}  // namespace ra::service::pg
