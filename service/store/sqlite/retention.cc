// JobRetention on SQLite: deletes through the writer in one transaction each; the file
// gives freed pages back by incremental vacuum (new stores are made with auto_vacuum =
// INCREMENTAL, open.cc; older ones once with ReclaimSpace(rewrite)).
#include <string>

#include "service/store/backend_roles.h"
#include "service/store/job_rules.h"
#include "service/store/retention_rules.h"
#include "service/store/rows.h"
#include "service/store/sqlite/pool.h"
#include "service/store/time_util.h"

namespace ra::service::sqlite {
namespace {

// The one integer a single-row query answers (COUNT, SUM, a PRAGMA).
Result<std::int64_t> Scalar(Connection& c, const std::string& sql) {
  RA_TRY_STMT(q, c, sql);
  RA_ASSIGN_OR_RETURN(const bool row, q.Step());
  const std::int64_t v = row ? q.Int(0) : 0;
  q.Reset();
  return v;
}

Result<std::string> MetaValue(Connection& c, const char* key) {
  RA_TRY_STMT(q, c, "SELECT value FROM meta WHERE key = ?");
  q.Bind(1, key);
  RA_ASSIGN_OR_RETURN(const bool row, q.Step());
  std::string v = row ? q.Text(0) : "";
  q.Reset();
  return v;
}

Status PutMeta(Connection& c, const char* key, const std::string& value) {
  RA_TRY_STMT(q, c, "INSERT INTO meta (key, value) VALUES (?, ?) ON CONFLICT (key) DO UPDATE SET value = excluded.value");
  q.Bind(1, key).Bind(2, value);
  return q.Run();
}

// Deletes job `id` and its rows when MayDelete allows; inside the caller's transaction.
Status DeleteOne(Connection& c, std::string_view id) {
  JobRecord job;
  {
    RA_TRY_STMT(q, c, std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = ?");
    q.Bind(1, id);
    RA_ASSIGN_OR_RETURN(const bool row, q.Step());
    if (!row) return NotFound("job", id);
    job = DecodeJob(q);
    q.Reset();
  }
  std::string used_by;
  {
    RA_TRY_STMT(q, c, "SELECT id FROM jobs WHERE from_job = ? ORDER BY seq LIMIT 1");
    q.Bind(1, id);
    RA_ASSIGN_OR_RETURN(const bool row, q.Step());
    if (row) used_by = q.Text(0);
    q.Reset();
  }
  RA_TRY(MayDelete(job, used_by));
  for (const char* table : kJobChildTables) {
    RA_TRY_STMT(d, c, std::string("DELETE FROM ") + table + " WHERE job_id = ?");
    d.Bind(1, id);
    RA_TRY(d.Run());
  }
  RA_TRY_STMT(d, c, "DELETE FROM jobs WHERE id = ?");
  d.Bind(1, id);
  return d.Run();
}

bool Skippable(const Error& e) { return e.kind == ErrorKind::kNotFound || e.kind == ErrorKind::kConflict; }

class Retention final : public JobRetention {
  ConnectionPool& pool_;

 public:
  explicit Retention(ConnectionPool& pool) : pool_(pool) {}

  Status DeleteJob(std::string_view id) override {
    auto c = pool_.Writer();
    Transaction tx(*c);
    RA_TRY(tx.Begin());
    RA_TRY(DeleteOne(*c, id));
    return tx.Commit();
  }

  Result<std::vector<std::string>> DeleteJobs(const std::vector<std::string>& ids) override {
    auto c = pool_.Writer();
    Transaction tx(*c);
    RA_TRY(tx.Begin());
    std::vector<std::string> deleted;
    for (const std::string& id : ids) {
      if (auto s = DeleteOne(*c, id); !s) {
        if (!Skippable(s.error())) return std::unexpected(s.error());
        continue;
      }
      deleted.push_back(id);
    }
    RA_TRY(tx.Commit());
    return deleted;
  }

  Result<JobRecord> SetPinned(std::string_view id, bool pinned) override {
    auto c = pool_.Writer();
    RA_TRY_STMT(q, *c, std::string("UPDATE jobs SET pinned = ? WHERE id = ? RETURNING ") + kJobColumns);
    q.Bind(1, std::int64_t{pinned ? 1 : 0}).Bind(2, id);
    RA_ASSIGN_OR_RETURN(const bool row, q.Step());
    if (!row) return NotFound("job", id);
    JobRecord j = DecodeJob(q);
    RA_ASSIGN_OR_RETURN(const bool more, q.Step());  // steps the UPDATE to its end
    (void)more;
    q.Reset();
    return j;
  }

  Result<std::vector<GcCandidate>> GcCandidates(std::int64_t after_seq, int limit) override {
    auto c = pool_.Reader();
    RA_TRY_STMT(q, *c,
                std::string("SELECT j.seq, j.id, j.kind, j.finished_at, ") + kJobBytesSql + " FROM jobs j WHERE " +
                    kGcEligibleSql + " AND j.seq > ? ORDER BY j.seq LIMIT ?");
    q.Bind(1, after_seq).Bind(2, std::int64_t{limit});
    std::vector<GcCandidate> out;
    for (;;) {
      RA_ASSIGN_OR_RETURN(const bool row, q.Step());
      if (!row) break;
      out.push_back({q.Int(0), q.Text(1), q.Text(2), q.Text(3), q.Int(4)});
    }
    return out;
  }

  Result<std::int64_t> DataBytes() override {
    auto c = pool_.Reader();
    return Scalar(*c, std::string("SELECT COALESCE(SUM(") + kJobBytesSql + "), 0) FROM jobs j");
  }

  Result<StoreStats> Stats() override {
    auto c = pool_.Reader();
    StoreStats s;
    RA_ASSIGN_OR_RETURN(const std::int64_t page, Scalar(*c, "PRAGMA page_size"));
    RA_ASSIGN_OR_RETURN(const std::int64_t pages, Scalar(*c, "PRAGMA page_count"));
    RA_ASSIGN_OR_RETURN(const std::int64_t free_pages, Scalar(*c, "PRAGMA freelist_count"));
    s.disk_bytes = page * pages;
    s.free_bytes = page * free_pages;
    for (const char* table : kStoreTables) {
      RA_ASSIGN_OR_RETURN(const std::int64_t n, Scalar(*c, std::string("SELECT COUNT(*) FROM ") + table));
      s.rows.push_back({table, n});
    }
    RA_ASSIGN_OR_RETURN(const std::string last, MetaValue(*c, kMetaLastGc));
    s.last_gc_ms = last.empty() ? 0 : std::stoll(last);
    RA_ASSIGN_OR_RETURN(const std::string total, MetaValue(*c, kMetaGcDeleted));
    s.gc_deleted_total = total.empty() ? 0 : std::stoll(total);
    return s;
  }

  Status RecordGc(std::int64_t deleted) override {
    auto c = pool_.Writer();
    Transaction tx(*c);
    RA_TRY(tx.Begin());
    RA_ASSIGN_OR_RETURN(const std::string total, MetaValue(*c, kMetaGcDeleted));
    RA_TRY(PutMeta(*c, kMetaGcDeleted, std::to_string((total.empty() ? 0 : std::stoll(total)) + deleted)));
    RA_TRY(PutMeta(*c, kMetaLastGc, std::to_string(NowMs())));
    return tx.Commit();
  }

  Status ReclaimSpace(bool rewrite) override {
    auto c = pool_.Writer();
    RA_ASSIGN_OR_RETURN(const std::int64_t mode, Scalar(*c, "PRAGMA auto_vacuum"));
    constexpr std::int64_t kIncremental = 2;
    // Changing auto_vacuum on a store with tables takes effect only through a VACUUM,
    // which rewrites the whole file: done when asked (rewardaudit gc --vacuum), never by
    // a periodic pass.
    if (mode != kIncremental && rewrite) RA_TRY(c->Exec("PRAGMA auto_vacuum = INCREMENTAL; VACUUM;"));
    RA_TRY(c->Exec("PRAGMA incremental_vacuum;"));
    // A checkpoint that copies the whole log truncates the file to its pages; PASSIVE never
    // waits for readers (a later checkpoint finishes the job).
    return c->Exec("PRAGMA wal_checkpoint(PASSIVE);");
  }
};

}  // namespace

}  // namespace ra::service::sqlite

namespace ra::service {

template <>
std::unique_ptr<JobRetention> StoreRoles<sqlite::ConnectionPool>::Retention(sqlite::ConnectionPool& pool) {
  return std::make_unique<sqlite::Retention>(pool);
}

}  // namespace ra::service
