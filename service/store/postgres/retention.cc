// JobRetention on PostgreSQL: the same semantics as sqlite/retention.cc. Deletes lock only
// the finished job rows they remove, so claims (FOR UPDATE SKIP LOCKED on queued rows)
// never wait on them; the GC pass hands them over in batches (retention_gc.h), one
// transaction each, so no transaction holds many rows for long.
#include <string>

#include "service/store/backend_roles.h"
#include "service/store/job_rules.h"
#include "service/store/postgres/pool.h"
#include "service/store/retention_rules.h"
#include "service/store/rows.h"
#include "service/store/time_util.h"

namespace ra::service::pg {
namespace {

Result<std::string> MetaValue(Connection& c, const char* key) {
  RA_PG_TRY(q, c.Exec("SELECT value FROM meta WHERE key = $1", {Text(key)}));
  return q->Count() == 0 ? std::string() : q->Text(0, 0);
}

Status PutMeta(Connection& c, const char* key, const std::string& value) {
  RA_TRY(c.Exec("INSERT INTO meta (key, value) VALUES ($1, $2) ON CONFLICT (key) DO UPDATE SET value = excluded.value",
                {Text(key), Text(value)}));
  return {};
}

// Deletes job `id` and its rows when MayDelete allows; inside the caller's transaction.
Status DeleteOne(Connection& c, std::string_view id) {
  RA_PG_TRY(q, c.Exec(std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = $1 FOR UPDATE", {Text(id)}));
  if (q->Count() == 0) return NotFound("job", id);
  const JobRecord job = DecodeJob(Row(*q, 0));
  RA_PG_TRY(user, c.Exec("SELECT id FROM jobs WHERE from_job = $1 ORDER BY seq LIMIT 1", {Text(id)}));
  RA_TRY(MayDelete(job, user->Count() == 0 ? std::string() : user->Text(0, 0)));
  for (const char* table : kJobChildTables) {
    RA_TRY(c.Exec(std::string("DELETE FROM ") + table + " WHERE job_id = $1", {Text(id)}));
  }
  RA_TRY(c.Exec("DELETE FROM jobs WHERE id = $1", {Text(id)}));
  return {};
}

bool Skippable(const Error& e) { return e.kind == ErrorKind::kNotFound || e.kind == ErrorKind::kConflict; }

class Retention final : public JobRetention {
  Pool& pool_;

 public:
  explicit Retention(Pool& pool) : pool_(pool) {}

  Status DeleteJob(std::string_view id) override {
    return Run(pool_, [&](Connection& c) -> Status {
      Transaction tx(c);
      RA_TRY(tx.Begin());
      RA_TRY(DeleteOne(c, id));
      return tx.Commit();
    });
  }

  Result<std::vector<std::string>> DeleteJobs(const std::vector<std::string>& ids) override {
    return Run(pool_, [&](Connection& c) -> Result<std::vector<std::string>> {
      Transaction tx(c);
      RA_TRY(tx.Begin());
      std::vector<std::string> deleted;
      for (const std::string& id : ids) {
        // A refusal is decided before any row is touched, so the transaction goes on.
        if (auto s = DeleteOne(c, id); !s) {
          if (!Skippable(s.error())) return std::unexpected(s.error());
          continue;
        }
        deleted.push_back(id);
      }
      RA_TRY(tx.Commit());
      return deleted;
    });
  }

  Result<JobRecord> SetPinned(std::string_view id, bool pinned) override {
    return Run(pool_, [&](Connection& c) -> Result<JobRecord> {
      RA_PG_TRY(q, c.Exec(std::string("UPDATE jobs SET pinned = $1 WHERE id = $2 RETURNING ") + kJobColumns,
                          {Int(pinned ? 1 : 0), Text(id)}));
      if (q->Count() == 0) return NotFound("job", id);
      return DecodeJob(Row(*q, 0));
    });
  }

  Result<std::vector<GcCandidate>> GcCandidates(std::int64_t after_seq, int limit) override {
    return Run(pool_, [&](Connection& c) -> Result<std::vector<GcCandidate>> {
      RA_PG_TRY(q, c.Exec(std::string("SELECT j.seq, j.id, j.kind, j.finished_at, ") + kJobBytesSql +
                              " FROM jobs j WHERE " + kGcEligibleSql +
                              " AND j.seq > $1::BIGINT ORDER BY j.seq LIMIT $2::BIGINT",
                          {Int(after_seq), Int(limit)}));
      std::vector<GcCandidate> out;
      for (int i = 0; i < q->Count(); ++i) {
        out.push_back({q->Int(i, 0), q->Text(i, 1), q->Text(i, 2), q->Text(i, 3), q->Int(i, 4)});
      }
      return out;
    });
  }

  Result<std::int64_t> DataBytes() override {
    return Run(pool_, [&](Connection& c) -> Result<std::int64_t> {
      RA_PG_TRY(q, c.Exec(std::string("SELECT COALESCE(SUM(") + kJobBytesSql + "), 0)::BIGINT FROM jobs j"));
      return q->Int(0, 0);
    });
  }

  Result<StoreStats> Stats() override {
    return Run(pool_, [&](Connection& c) -> Result<StoreStats> {
      StoreStats s;
      RA_PG_TRY(size, c.Exec("SELECT COALESCE(SUM(pg_total_relation_size(c.oid)), 0)::BIGINT FROM pg_class c"
                             " JOIN pg_namespace n ON n.oid = c.relnamespace"
                             " WHERE c.relkind = 'r' AND n.nspname = current_schema()"));
      s.disk_bytes = size->Int(0, 0);
      for (const char* table : kStoreTables) {
        RA_PG_TRY(n, c.Exec(std::string("SELECT COUNT(*) FROM ") + table));
        s.rows.push_back({table, n->Int(0, 0)});
      }
      RA_ASSIGN_OR_RETURN(const std::string last, MetaValue(c, kMetaLastGc));
      s.last_gc_ms = last.empty() ? 0 : std::stoll(last);
      RA_ASSIGN_OR_RETURN(const std::string total, MetaValue(c, kMetaGcDeleted));
      s.gc_deleted_total = total.empty() ? 0 : std::stoll(total);
      return s;
    });
  }

  Status RecordGc(std::int64_t deleted) override {
    return Run(pool_, [&](Connection& c) -> Status {
      Transaction tx(c);
      RA_TRY(tx.Begin());
      // Serialises passes of several servers on one database: the total adds up.
      RA_TRY(c.Exec("LOCK TABLE meta IN SHARE ROW EXCLUSIVE MODE"));
      RA_ASSIGN_OR_RETURN(const std::string total, MetaValue(c, kMetaGcDeleted));
      RA_TRY(PutMeta(c, kMetaGcDeleted, std::to_string((total.empty() ? 0 : std::stoll(total)) + deleted)));
      RA_TRY(PutMeta(c, kMetaLastGc, std::to_string(NowMs())));
      return tx.Commit();
    });
  }

  Status ReclaimSpace(bool) override { return {}; }
};

}  // namespace

}  // namespace ra::service::pg

namespace ra::service {

template <>
std::unique_ptr<JobRetention> StoreRoles<pg::Pool>::Retention(pg::Pool& pool) {
  return std::make_unique<pg::Retention>(pool);
}

}  // namespace ra::service
