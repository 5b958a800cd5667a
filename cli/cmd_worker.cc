// `rewardaudit worker`: one worker process (service/worker/worker_process.h). `serve` starts
// these itself (`--supervised`); started by hand — on any host, against a shared
// PostgreSQL store — it claims jobs until SIGTERM or SIGINT, finishing the jobs it runs.
#include <cstdio>
#include <memory>
#include <string>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "cli/command_registry.h"
#include "cli/settings_flags.h"
#include "service/service_settings.h"
#include "service/worker/worker_process.h"
#include "service/worker/worker_registration.h"

namespace ra::cli {
namespace {

CommandRegistrar worker_command("worker", [](CLI::App& app, CliContext& ctx) {
  auto settings = std::make_shared<service::WorkerSettings>();
  CLI::App* sub = app.add_subcommand("worker", "Run jobs from the store (serve starts these itself)");
  AddWorkerFlags(*sub, *settings);
  sub->callback([settings, &ctx] {
    service::WorkerProcessOptions* o = &settings->options;
    const std::string* level = &settings->log_level;
    if (const std::string e = service::FaultHoldUsageError(o->fault_hold, o->fault_injection); !e.empty()) {
      std::fprintf(stderr, "error: %s\n", e.c_str());
      ctx.exit_code = kExitUsage;
      return;
    }
    auto logger = spdlog::stderr_color_mt("worker");
    spdlog::set_default_logger(logger);
    spdlog::set_pattern("ts=%Y-%m-%dT%H:%M:%S.%eZ level=%l %v", spdlog::pattern_time_type::utc);
    spdlog::set_level(spdlog::level::from_str(*level));
    spdlog::flush_on(spdlog::level::info);  // the supervisor reads our last lines after a crash
    if (o->worker_id.empty()) o->worker_id = service::HostName() + "-" + std::to_string(::getpid());
    ctx.exit_code = service::RunWorkerProcess(*o);
  });
});

}  // namespace
}  // namespace ra::cli
