// The two dialects' DDL (service/store/sqlite/migrations.cc, postgres/migrations.cc) build
// the same schema: the same tables, the same columns in the same order with matching
// types, nullability, defaults and primary keys, and the same named indexes. Each side is
// read back from the database's own catalogue after a real migration, so the test sees
// what the DDL made, not what it says.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "service/store/migrations.h"
#include "service/store/postgres/db.h"
#include "service/store/sqlite/db.h"
#include "service/store/store.h"
#include "tests/service/test_util.h"
#include "tests/store/pg_test_db.h"

namespace ra::service {
namespace {

// One column as both dialects can state it.
struct Column {
  std::string name;
  std::string type;     // integer | bigint | text | real | blob
  bool not_null = false;
  std::string dflt;     // the default's literal ("" when none)
  bool primary = false;

  bool operator==(const Column&) const = default;
};

struct Schema {
  std::map<std::string, std::vector<Column>> tables;
  std::set<std::string> indexes;
};

std::string Describe(const Column& c) {
  return c.name + " " + c.type + (c.not_null ? " not null" : "") + (c.dflt.empty() ? "" : " default " + c.dflt) +
         (c.primary ? " primary" : "");
}

// SQLite has one integer type; which width a column needs is said by its name: sequence
// numbers, sizes and Unix-ms times outgrow 32 bits, counts and flags do not.
std::string IntegerWidth(const std::string& column) {
  const bool wide = column == "seq" || column == "size" ||
                    (column.size() > 3 && column.ends_with("_ms"));
  return wide ? "bigint" : "integer";
}

std::string SqliteType(const std::string& declared, const std::string& column) {
  if (declared == "INTEGER") return IntegerWidth(column);
  if (declared == "TEXT") return "text";
  if (declared == "REAL") return "real";
  if (declared == "BLOB") return "blob";
  return "unknown:" + declared;
}

std::string PgType(const std::string& declared) {
  if (declared == "integer") return "integer";
  if (declared == "bigint") return "bigint";
  if (declared == "text") return "text";
  if (declared == "double precision") return "real";
  if (declared == "bytea") return "blob";
  return "unknown:" + declared;
}

// PostgreSQL states a default with its cast ("''::text"); a sequence's default is the key
// SQLite makes implicitly.
std::string PgDefault(const std::string& d) {
  if (d.starts_with("nextval(")) return "";
  return d.substr(0, d.find("::"));
}

Schema ReadSqlite(const std::string& file) {
  Schema s;
  auto conn = sqlite::Connection::Open(file, true, 1000);
  EXPECT_TRUE(conn) << (conn ? "" : conn.error().message);
  if (!conn) return s;
  auto q = (*conn)->Prepare(
      "SELECT m.name, p.name, p.type, p.\"notnull\", COALESCE(p.dflt_value, ''), p.pk FROM sqlite_master m"
      " JOIN pragma_table_info(m.name) p WHERE m.type = 'table' AND m.name NOT LIKE 'sqlite_%'"
      " ORDER BY m.name, p.cid");
  EXPECT_TRUE(q);
  while (q && (*q)->Step().value_or(false)) {
    const sqlite::Statement& r = **q;
    const bool primary = r.Int(5) != 0;
    s.tables[r.Text(0)].push_back(
        {r.Text(1), SqliteType(r.Text(2), r.Text(1)), r.Int(3) != 0 || primary, r.Text(4), primary});
  }
  auto idx = (*conn)->Prepare(
      "SELECT name FROM sqlite_master WHERE type = 'index' AND name NOT LIKE 'sqlite_autoindex_%'");
  EXPECT_TRUE(idx);
  while (idx && (*idx)->Step().value_or(false)) s.indexes.insert((*idx)->Text(0));
  return s;
}

Schema ReadPostgres(const std::string& url) {
  Schema s;
  auto conn = pg::Connection::Open(url);
  EXPECT_TRUE(conn) << (conn ? "" : conn.error().message);
  if (!conn) return s;
  auto cols = (*conn)->Exec(
      "SELECT c.table_name, c.column_name, c.data_type, c.is_nullable, COALESCE(c.column_default, ''),"
      " EXISTS (SELECT 1 FROM information_schema.table_constraints t"
      "   JOIN information_schema.key_column_usage k ON k.constraint_name = t.constraint_name"
      "   AND k.table_schema = t.table_schema AND k.table_name = t.table_name"
      "   WHERE t.constraint_type = 'PRIMARY KEY' AND t.table_schema = c.table_schema"
      "   AND t.table_name = c.table_name AND k.column_name = c.column_name)::INTEGER"
      " FROM information_schema.columns c WHERE c.table_schema = current_schema()"
      " ORDER BY c.table_name, c.ordinal_position");
  EXPECT_TRUE(cols) << (cols ? "" : cols.error().message);
  for (int i = 0; cols && i < cols->Count(); ++i) {
    s.tables[cols->Text(i, 0)].push_back({cols->Text(i, 1), PgType(cols->Text(i, 2)), cols->Text(i, 3) == "NO",
                                          PgDefault(cols->Text(i, 4)), cols->Int(i, 5) != 0});
  }
  // Indexes we named: not those behind PRIMARY KEY and UNIQUE constraints, which both
  // dialects make on their own (and the column lists above already compare).
  auto idx = (*conn)->Exec(
      "SELECT indexname FROM pg_indexes WHERE schemaname = current_schema() AND indexname NOT IN"
      " (SELECT conname FROM pg_constraint WHERE contype IN ('p', 'u'))");
  EXPECT_TRUE(idx) << (idx ? "" : idx.error().message);
  for (int i = 0; idx && i < idx->Count(); ++i) s.indexes.insert(idx->Text(i, 0));
  return s;
}

TEST(StoreSchema, BothDialectsBuildTheSameTablesColumnByColumn) {
  const testing::PgCluster cluster = testing::SharedPgCluster();
  if (cluster.url.empty()) GTEST_SKIP() << "PostgreSQL store tests skipped: " << cluster.unavailable;
  std::string error;
  auto db = testing::CreatePgDatabase(cluster.url, &error);
  ASSERT_TRUE(db) << error;
  testing::TempDir dir;
  {
    auto lite = OpenStore(dir.File("schema.db"), 1);
    ASSERT_TRUE(lite) << lite.error().message;
    auto pg = OpenStore(*db, 1);
    ASSERT_TRUE(pg) << pg.error().message;
  }
  const Schema lite = ReadSqlite(dir.File("schema.db"));
  const Schema pg = ReadPostgres(*db);
  testing::DropPgDatabase(cluster.url, *db);

  ASSERT_GE(lite.tables.size(), 8u);  // rewards … tasks and schema_migrations
  std::set<std::string> lite_tables, pg_tables;
  for (const auto& [name, _] : lite.tables) lite_tables.insert(name);
  for (const auto& [name, _] : pg.tables) pg_tables.insert(name);
  EXPECT_EQ(lite_tables, pg_tables);
  for (const auto& [table, lite_columns] : lite.tables) {
    const auto other = pg.tables.find(table);
    if (other == pg.tables.end()) continue;
    std::vector<std::string> a, b;
    for (const Column& c : lite_columns) a.push_back(Describe(c));
    for (const Column& c : other->second) b.push_back(Describe(c));
    EXPECT_EQ(a, b) << "table " << table << " differs (SQLite left, PostgreSQL right)";
  }
  EXPECT_FALSE(lite.indexes.empty());
  EXPECT_EQ(lite.indexes, pg.indexes);
}

// SchemaTables(), which a whole-store copy follows, names every table the migrations made
// (the catalogue's, apart from the table of applied versions), each after those it references.
TEST(StoreSchema, SchemaTablesListsTheCatalogueInCreationOrder) {
  testing::TempDir dir;
  ASSERT_TRUE(OpenStore(dir.File("tables.db"), 1));
  std::set<std::string> catalogue;
  for (const auto& [name, _] : ReadSqlite(dir.File("tables.db")).tables) catalogue.insert(name);
  const std::vector<std::string> listed = SchemaTables();
  std::set<std::string> expected(listed.begin(), listed.end());
  EXPECT_EQ(expected.size(), listed.size()) << "a table is listed twice";
  expected.insert("schema_migrations");
  EXPECT_EQ(expected, catalogue);
  const auto at = [&](const std::string& t) { return std::find(listed.begin(), listed.end(), t) - listed.begin(); };
  EXPECT_LT(at("jobs"), at("artifacts"));
  EXPECT_LT(at("jobs"), at("tasks"));
  EXPECT_TRUE(IsLiveStateTable("workers"));
  EXPECT_FALSE(IsLiveStateTable("jobs"));
}

// The comparison itself can fail: a column PostgreSQL declares 32 bits wide where the
// name says it holds milliseconds would differ.
TEST(StoreSchema, AMillisecondColumnMustBeWide) {
  EXPECT_EQ(SqliteType("INTEGER", "lease_expires_ms"), "bigint");
  EXPECT_EQ(SqliteType("INTEGER", "attempts"), "integer");
  EXPECT_NE(Column({"next_attempt_ms", SqliteType("INTEGER", "next_attempt_ms"), true, "0", false}),
            Column({"next_attempt_ms", PgType("integer"), true, "0", false}));
  EXPECT_EQ(PgDefault("''::text"), "''");
  EXPECT_EQ(PgDefault("nextval('tasks_seq_seq'::regclass)"), "");
}

}  // namespace
}  // namespace ra::service
