// Delivers job-end webhooks (docs/service.md, "Webhooks"). The store is the outbox: a
// submission with `notify` writes a pending delivery; whichever process records the job's
// final state, this thread in the server finds the delivery due (woken by the job change
// counter, else polling), POSTs the job's summary signed with HMAC-SHA256, and records
// every attempt (attempts, last status). Non-2xx answers and transport errors are retried
// with exponential backoff up to max_attempts; pending deliveries survive a restart.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "service/jobs/job_events.h"
#include "service/store/store.h"

namespace ra::service {

struct WebhookConfig {
  std::vector<std::string> allow;  // destination hosts ("127.0.0.1", "ci.example.com:8443"); empty = off
  std::string secret;              // HMAC-SHA256 key of X-Rewardaudit-Signature
  int max_attempts = 5;            // POSTs per delivery before it is marked failed
  double backoff_s = 1.0;          // wait before the first retry; doubles per retry (≤ 10 min)
  double timeout_s = 5.0;          // connect / read / write timeout of one POST
};

// The JSON body POSTed for a final job: {"event":"job.finished", "job":{id, kind, state,
// timestamps, attempts, links}, "error", and for gate jobs "verdict" and "reasons"}.
std::string WebhookPayload(const JobRecord& job);

class WebhookDispatcher {
 public:
  WebhookDispatcher(const WebhookConfig& config, Store& store, JobEvents& events);
  ~WebhookDispatcher();
  void Start();
  // Finishes the POST in flight (bounded by timeout_s) and joins; pending ones stay stored.
  void Stop();

 private:
  void Loop();
  void Deliver(WebhookRecord hook);
  void Sleep(std::uint64_t seen_version);

  const WebhookConfig& config_;
  Store& store_;
  JobEvents& events_;
  std::thread thread_;
  std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false;
};

}  // namespace ra::service
