#include "service/store/composed_store.h"

#include "common/check.h"

namespace ra::service {
namespace {

class ComposedStore final : public Store {
 public:
  explicit ComposedStore(StoreParts p) : p_(std::move(p)) {
    RA_CHECK(p_.health && p_.rewards && p_.jobs && p_.leases && p_.tasks && p_.artifacts && p_.webhooks &&
             p_.workers && p_.retention);
  }
  std::string Backend() const override { return p_.health->Backend(); }
  int SchemaVersion() const override { return p_.health->SchemaVersion(); }
  Status Ping() override { return p_.health->Ping(); }
  Result<std::string> IntegrityCheck() override { return p_.health->IntegrityCheck(); }

  Result<RewardInsert> InsertReward(const RewardRecord& r) override { return p_.rewards->InsertReward(r); }
  Result<RewardRecord> GetReward(std::string_view id) override { return p_.rewards->GetReward(id); }
  Result<RewardPage> ListRewards(int limit, std::int64_t after) override {
    return p_.rewards->ListRewards(limit, after);
  }
  Status DeleteReward(std::string_view id) override { return p_.rewards->DeleteReward(id); }

  Result<JobRecord> InsertJob(const NewJob& job, int max_queued) override {
    return p_.jobs->InsertJob(job, max_queued);
  }
  Result<std::optional<JobRecord>> FindSucceeded(std::string_view kind, std::string_view hash,
                                                 std::string_view config_json) override {
    return p_.jobs->FindSucceeded(kind, hash, config_json);
  }
  Result<JobRecord> GetJob(std::string_view id) override { return p_.jobs->GetJob(id); }
  Result<JobPage> ListJobs(const JobFilter& f) override { return p_.jobs->ListJobs(f); }
  Result<CancelOutcome> CancelJob(std::string_view id) override { return p_.jobs->CancelJob(id); }
  Result<std::vector<JobCount>> CountJobs() override { return p_.jobs->CountJobs(); }
  Result<std::int64_t> CountQueued() override { return p_.jobs->CountQueued(); }

  using Store::ClaimNextJob;
  using Store::RecoverAbandoned;
  Result<std::optional<JobRecord>> ClaimNextJob(const LeaseRequest& lease) override {
    return p_.leases->ClaimNextJob(lease);
  }
  Result<LeaseStatus> RenewLease(std::string_view id, std::string_view owner, double lease_s) override {
    return p_.leases->RenewLease(id, owner, lease_s);
  }
  Result<std::optional<AbandonedJob>> AbandonLease(std::string_view owner, const std::string& cause,
                                                   int max_attempts) override {
    return p_.leases->AbandonLease(owner, cause, max_attempts);
  }
  Result<std::vector<AbandonedJob>> ExpireLeases(int max_attempts) override {
    return p_.leases->ExpireLeases(max_attempts);
  }
  Result<bool> UpdateProgress(std::string_view id, double progress, std::optional<double> eta_s) override {
    return p_.leases->UpdateProgress(id, progress, eta_s);
  }
  Status FinishJob(std::string_view id, const JobOutcome& outcome) override {
    return p_.leases->FinishJob(id, outcome);
  }
  Status RequeueJob(std::string_view id) override { return p_.leases->RequeueJob(id); }
  Result<int> RecoverAbandoned(int max_attempts) override { return p_.leases->RecoverAbandoned(max_attempts); }

  Status AddTasks(std::string_view job_id, const std::vector<NewTask>& tasks) override {
    return p_.tasks->AddTasks(job_id, tasks);
  }
  Result<std::optional<TaskRecord>> ClaimTask(const TaskClaim& claim) override { return p_.tasks->ClaimTask(claim); }
  Result<LeaseStatus> RenewTaskLease(std::string_view job_id, std::string_view key, std::string_view owner,
                                     double lease_s) override {
    return p_.tasks->RenewTaskLease(job_id, key, owner, lease_s);
  }
  Status FinishTask(std::string_view job_id, std::string_view key, bool ok, const std::string& text) override {
    return p_.tasks->FinishTask(job_id, key, ok, text);
  }
  Result<TaskCounts> CountTasks(std::string_view job_id) override { return p_.tasks->CountTasks(job_id); }
  Result<std::vector<TaskRecord>> ListTasks(std::string_view job_id) override { return p_.tasks->ListTasks(job_id); }

  Result<std::vector<ArtifactRecord>> ListArtifacts(std::string_view job_id) override {
    return p_.artifacts->ListArtifacts(job_id);
  }
  Result<ArtifactRecord> GetArtifact(std::string_view id) override { return p_.artifacts->GetArtifact(id); }
  Result<ArtifactRecord> GetArtifactInfo(std::string_view id) override { return p_.artifacts->GetArtifactInfo(id); }
  Result<std::string> ReadArtifactRange(std::string_view id, std::int64_t offset, std::int64_t length) override {
    return p_.artifacts->ReadArtifactRange(id, offset, length);
  }

  Result<WebhookRecord> InsertWebhook(std::string_view job_id, std::string_view url) override {
    return p_.webhooks->InsertWebhook(job_id, url);
  }
  Result<std::vector<WebhookRecord>> DueWebhooks(std::int64_t now_ms, int limit) override {
    return p_.webhooks->DueWebhooks(now_ms, limit);
  }
  Status RecordWebhookAttempt(const WebhookRecord& hook) override { return p_.webhooks->RecordWebhookAttempt(hook); }
  Result<std::vector<WebhookRecord>> ListWebhooks(std::string_view job_id) override {
    return p_.webhooks->ListWebhooks(job_id);
  }

  Status PutWorker(const WorkerRecord& w) override { return p_.workers->PutWorker(w); }
  Status RemoveWorker(std::string_view id) override { return p_.workers->RemoveWorker(id); }
  Result<std::vector<WorkerRecord>> ListWorkers(double live_within_s) override {
    return p_.workers->ListWorkers(live_within_s);
  }

  Status DeleteJob(std::string_view id) override { return p_.retention->DeleteJob(id); }
  Result<std::vector<std::string>> DeleteJobs(const std::vector<std::string>& ids) override {
    return p_.retention->DeleteJobs(ids);
  }
  Result<JobRecord> SetPinned(std::string_view id, bool pinned) override { return p_.retention->SetPinned(id, pinned); }
  Result<std::vector<GcCandidate>> GcCandidates(std::int64_t after_seq, int limit) override {
    return p_.retention->GcCandidates(after_seq, limit);
  }
  Result<std::int64_t> DataBytes() override { return p_.retention->DataBytes(); }
  Result<StoreStats> Stats() override { return p_.retention->Stats(); }
  Status RecordGc(std::int64_t deleted) override { return p_.retention->RecordGc(deleted); }
  Status ReclaimSpace(bool rewrite) override { return p_.retention->ReclaimSpace(rewrite); }

 private:
  StoreParts p_;
};

}  // namespace

std::unique_ptr<Store> ComposeStore(StoreParts parts) { return std::make_unique<ComposedStore>(std::move(parts)); }

}  // namespace ra::service
