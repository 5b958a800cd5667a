// Choosing the backend from the --db value: a URL with a PostgreSQL scheme is a shared
// database, anything else a SQLite file (the embedded default).
#include "service/store/store.h"

namespace ra::service {

bool IsPostgresUrl(std::string_view db) { return db.starts_with("postgresql://") || db.starts_with("postgres://"); }

std::string RedactedStore(std::string_view db) {
  std::string out(db);
  if (!IsPostgresUrl(db)) return out;
  const auto scheme_end = out.find("://") + 3;
  const auto at = out.find('@', scheme_end);
  const auto colon = out.find(':', scheme_end);
  if (at != std::string::npos && colon != std::string::npos && colon < at) out.replace(colon + 1, at - colon - 1, "***");
  return out;
}

Result<std::unique_ptr<Store>> OpenStore(const std::string& db, int connections) {
  if (IsPostgresUrl(db)) return OpenPostgresStore(db, {.connections = connections});
  if (db.find("://") != std::string::npos) {
    return MakeError(ErrorKind::kInvalidArgument, "bad_store_url",
                     "unknown store URL scheme in '" + db + "': use postgresql://USER@HOST:PORT/DB or a SQLite file path");
  }
  return OpenSqliteStore(db, {.read_connections = connections});
}

}  // namespace ra::service
