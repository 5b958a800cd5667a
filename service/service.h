// The service (docs/service.md): store + worker pool + route table + HTTP server, wired together.
//
//   auto svc = Service::Create(config);      // opens the store, recovers abandoned jobs
//   auto port = (*svc)->Start();             // binds, starts workers and the HTTP thread
//   ...                                      // SIGTERM arrives
//   (*svc)->Shutdown();                      // stop HTTP, finish or re-queue jobs
#pragma once

#include <atomic>
#include <memory>
#include <thread>

#include "common/error.h"
#include "service/http/http_server.h"
#include "service/worker/job_events.h"
#include "service/jobs/job_kind.h"
#include "service/http/metrics.h"
#include "service/http/request_pipeline.h"
#include "service/http/router.h"
#include "service/retention_loop.h"
#include "service/server_lock.h"
#include "service/service_config.h"
#include "service/service_context.h"
#include "service/store/store.h"
#include "service/worker/job_executor.h"
#include "service/webhooks/webhook_dispatcher.h"

namespace ra::service {

class Service {
 public:
  static Result<std::unique_ptr<Service>> Create(ServiceConfig config);
  ~Service();

  // Binds the listening socket, starts workers and serving; returns the port.
  Result<int> Start();
  // Idempotent: stops accepting, wakes long polls, lets running jobs finish within the
  // grace period and re-queues the rest, closes the store.
  void Shutdown();

  int port() const { return port_; }
  const Router& router() const { return router_; }
  Store& store() { return *store_; }
  const ServiceConfig& config() const { return config_; }
  const JobKindRegistry& kinds() const { return kinds_; }
  const RetentionLoop& retention() const { return *retention_; }

 private:
  explicit Service(ServiceConfig config) : config_(std::move(config)) {}

  ServiceConfig config_;
  std::unique_ptr<ServerLock> lock_;  // declared before store_: released after it closes
  std::unique_ptr<Store> store_;
  Metrics metrics_;
  JobKindRegistry kinds_;
  JobEvents events_;
  std::atomic<bool> shutting_down_{false};
  std::unique_ptr<JobExecutor> workers_;
  std::unique_ptr<WebhookDispatcher> webhooks_;
  std::unique_ptr<RetentionLoop> retention_;
  std::unique_ptr<ServiceContext> context_;
  Router router_;
  std::unique_ptr<RequestPipeline> pipeline_;
  std::unique_ptr<HttpServer> http_;
  std::thread serve_thread_;
  int port_ = 0;
  std::shared_ptr<std::atomic<int>> bound_port_ = std::make_shared<std::atomic<int>>(0);  // for the Host check
  bool started_ = false;
  bool stopped_ = false;
};

}  // namespace ra::service
