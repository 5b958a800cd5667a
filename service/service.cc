#include "service/service.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>

#include "service/jobs/fault_kind.h"
#include "service/routes.h"
#include "service/worker/worker_pool.h"
#include "service/worker/worker_supervisor.h"

namespace ra::service {

Result<std::unique_ptr<Service>> Service::Create(ServiceConfig config) {
  if (config.token.empty() && !IsLoopbackHost(config.http.host)) {
    return MakeError(ErrorKind::kInvalidArgument, "token_required",
                     "refusing to listen on " + config.http.host +
                         " without a token: anyone who can reach it could submit and cancel jobs; "
                         "pass --token (or env RA_TOKEN), or bind 127.0.0.1");
  }
  std::unique_ptr<Service> s(new Service(std::move(config)));
  // A SQLite file belongs to one server (start-up recovery assumes so); a PostgreSQL
  // database is shared by design and its recovery touches only jobs with no live lease.
  // A SQLite URI file name is refused before anything opens (docs/service.md, "One server
  // per store"); when a server is already using the file it names, that is the answer the
  // operator needs, so it comes first. Another URL scheme is refused the same way.
  const std::string& db = s->config_.db_path;
  if (IsSqliteUri(db)) {
    const std::string named = SqliteUriPath(db);
    if (auto pid = ServerLock::Holder(named)) {
      return MakeError(ErrorKind::kUnavailable, "store_locked",
                       "another rewardaudit server (pid " + *pid + ") is using the store " + named + " (named by '" +
                           db + "'); SQLite URI file names are not accepted either: pass the path");
    }
  }
  RA_TRY(CheckStoreName(db));
  if (!IsPostgresUrl(db)) {
    RA_ASSIGN_OR_RETURN(auto lock, ServerLock::Acquire(s->config_.db_path));
    s->lock_ = std::move(lock);
  }
  RA_ASSIGN_OR_RETURN(auto store, OpenStore(s->config_.db_path, 4));
  s->store_ = std::move(store);
  // Jobs left running by a crash: run them again (results are deterministic).
  RA_ASSIGN_OR_RETURN(auto recovered, s->store_->RecoverAbandoned(s->config_.process.max_attempts));
  if (recovered > 0) spdlog::warn("event=recovered requeued={} reason=\"left running by a previous process\"", recovered);

  RegisterBuiltinKinds(s->kinds_);
  for (const auto& k : s->config_.extra_kinds) s->kinds_.Add(k);
  if (s->config_.process.fault_injection) RegisterFaultKind(s->kinds_);
  if (s->config_.isolation == Isolation::kProcess) {
    s->workers_ = std::make_unique<WorkerSupervisor>(s->config_, *s->store_, s->metrics_, s->events_);
  } else {
    s->workers_ = std::make_unique<WorkerPool>(s->config_, *s->store_, s->kinds_, s->metrics_, s->events_);
  }
  s->webhooks_ = std::make_unique<WebhookDispatcher>(s->config_.webhooks, *s->store_, s->events_);
  s->retention_ = std::make_unique<RetentionLoop>(s->config_.retention, *s->store_, s->events_);
  s->context_.reset(new ServiceContext{s->config_, *s->store_, s->metrics_, s->kinds_, *s->workers_, s->events_,
                                       s->shutting_down_});
  RegisterAllRoutes(s->router_, *s->context_);
  s->pipeline_ = std::make_unique<RequestPipeline>(s->router_, s->metrics_, s->config_.token,
                                                   s->config_.http.max_body_bytes,
                                                   OriginPolicy(s->config_.http.host, s->bound_port_),
                                                   s->config_.read_token);
  RequestPipeline* pipeline = s->pipeline_.get();
  s->http_ = std::make_unique<HttpServer>(s->config_.http, [pipeline](HttpRequest& r) { return pipeline->Handle(r); });
  return s;
}

Service::~Service() { Shutdown(); }

Result<int> Service::Start() {
  auto port = http_->Bind();
  if (!port) return port;
  port_ = *port;
  bound_port_->store(port_);
  workers_->Start();
  webhooks_->Start();
  retention_->Start();
  serve_thread_ = std::thread([this] { http_->Serve(); });
  started_ = true;
  if (!http_->WaitUntilServing(10.0)) {
    return MakeError(ErrorKind::kIo, "serve_failed", "the HTTP server did not start accepting within 10 s");
  }
  spdlog::info("event=listening host={} port={} workers={} isolation={} db=\"{}\" auth={} reads={}", config_.http.host, port_,
               config_.workers, config_.isolation == Isolation::kProcess ? "process" : "thread", RedactedStore(config_.db_path), config_.token.empty() ? "off" : "on",
               config_.read_token.empty() ? "open" : "token");
  return port_;
}

void Service::Shutdown() {
  if (stopped_) return;
  stopped_ = true;
  // The whole shutdown keeps to the grace: what the workers leave of it is the webhooks'.
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(std::max(0.0, config_.shutdown_grace_s)));
  shutting_down_.store(true);
  events_.Shutdown();  // long polls answer now
  if (retention_) retention_->Stop();  // waits for a pass under way to finish
  if (http_) http_->Stop();
  if (serve_thread_.joinable()) serve_thread_.join();
  if (workers_) workers_->Shutdown();
  // After the workers, so jobs ending in the grace period notify; a POST still in flight at
  // the deadline is aborted and stays pending for the next start.
  if (webhooks_) webhooks_->Stop(deadline);
  if (started_) spdlog::info("event=stopped");
}

}  // namespace ra::service
