#include "service/webhooks/webhook_dispatcher.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "service/http/http_client.h"
#include "service/jobs/job_view.h"
#include "service/webhooks/webhook_signature.h"
#include "service/webhooks/webhook_url.h"

namespace ra::service {
namespace {

using Clock = std::chrono::steady_clock;

std::int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

constexpr int kBatch = 16;
constexpr double kMaxBackoffS = 600;

}  // namespace

std::string WebhookPayload(const JobRecord& job) {
  nlohmann::json summary = nlohmann::json::parse(JobJson(job, {.config = false, .result = false}), nullptr, false);
  nlohmann::json body = {{"event", "job.finished"}, {"job", summary}, {"error", nullptr}};
  if (!job.error_json.empty()) body["error"] = nlohmann::json::parse(job.error_json, nullptr, false);
  if (job.kind == "gate" && job.state == JobState::kSucceeded) {
    const auto result = nlohmann::json::parse(job.result_json, nullptr, false);
    if (result.is_object()) {
      body["verdict"] = result.value("verdict", "");
      body["reasons"] = result.value("reasons", nlohmann::json::array());
      body["links"] = {{"verdict", "/v1/jobs/" + job.id + "/verdict"},
                       {"junit", "/v1/jobs/" + job.id + "/artifacts/junit.xml"}};
    }
  }
  return body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

WebhookDispatcher::WebhookDispatcher(const WebhookConfig& config, Store& store, JobEvents& events)
    : config_(config), store_(store), events_(events) {}

WebhookDispatcher::~WebhookDispatcher() { Stop(); }

void WebhookDispatcher::Start() { thread_ = std::thread([this] { Loop(); }); }

void WebhookDispatcher::Stop() {
  {
    std::lock_guard lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void WebhookDispatcher::Loop() {
  for (;;) {
    {
      std::lock_guard lock(mu_);
      if (stop_) return;
    }
    const auto seen = events_.Version();  // before the query: no lost wake-up
    auto due = store_.DueWebhooks(NowMs(), kBatch);
    if (!due) {
      spdlog::error("event=webhook_query_failed error=\"{}\"", due.error().message);
    } else if (!due->empty()) {
      for (WebhookRecord& hook : *due) {
        {
          std::lock_guard lock(mu_);
          if (stop_) return;
        }
        Deliver(std::move(hook));
      }
      continue;
    }
    Sleep(seen);
  }
}

// Until a job changes, Stop(), or the next poll (retries become due by the clock).
void WebhookDispatcher::Sleep(std::uint64_t seen_version) {
  const double poll_s = std::clamp(config_.backoff_s / 2, 0.01, 1.0);
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(poll_s));
  if (!events_.ShuttingDown()) {
    events_.WaitChange(seen_version, deadline);
    return;
  }
  // Shutting down: the change counter no longer blocks; finish what is due while the
  // workers' grace period runs.
  std::unique_lock lock(mu_);
  cv_.wait_until(lock, deadline, [&] { return stop_; });
}

void WebhookDispatcher::Deliver(WebhookRecord hook) {
  auto job = store_.GetJob(hook.job_id);
  auto url = ParseWebhookUrl(hook.url);
  hook.attempts += 1;
  if (!job || !url) {
    hook.state = "failed";
    hook.last_status = 0;
    hook.last_error = !job ? job.error().message : url.error().message;
  } else {
    OutgoingPost post;
    post.origin = url->origin();
    post.path = url->path;
    post.body = WebhookPayload(*job);
    post.timeout_s = config_.timeout_s;
    post.headers = {{kSignatureHeader, SignWebhookBody(config_.secret, post.body)},
                    {"X-Rewardaudit-Event", "job.finished"},
                    {"X-Rewardaudit-Delivery", hook.id},
                    {"X-Rewardaudit-Attempt", std::to_string(hook.attempts)},
                    {"User-Agent", "rewardaudit-webhook"}};
    auto status = PostJson(post);
    hook.last_status = status ? *status : 0;
    hook.last_error = status ? "" : status.error().message;
    const bool ok = status && *status >= 200 && *status < 300;
    if (ok) {
      hook.state = "delivered";
    } else if (hook.attempts >= config_.max_attempts) {
      hook.state = "failed";
    } else {
      const double wait_s = std::min(kMaxBackoffS, config_.backoff_s * std::pow(2.0, hook.attempts - 1));
      hook.next_attempt_ms = NowMs() + static_cast<std::int64_t>(wait_s * 1000);
    }
  }
  spdlog::info("event=webhook job={} delivery={} attempt={} status={} state={}{}", hook.job_id, hook.id, hook.attempts,
               hook.last_status, hook.state, hook.last_error.empty() ? "" : " error=\"" + hook.last_error + "\"");
  if (auto s = store_.RecordWebhookAttempt(hook); !s) {
    spdlog::error("event=webhook_record_failed delivery={} error=\"{}\"", hook.id, s.error().message);
  }
}

}  // namespace ra::service
