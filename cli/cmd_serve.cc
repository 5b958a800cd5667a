// `rewardaudit serve`: the HTTP/JSON service on a SQLite file or a shared PostgreSQL
// database (docs/service.md; docs/scale-out.md).
// Prints "listening on http://HOST:PORT" once it accepts connections (with --port 0 the
// port is the one the OS picked), runs until SIGTERM or SIGINT, then shuts down
// gracefully: running jobs finish within --shutdown-grace or go back to the queue.
#include <pthread.h>
#include <signal.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "cli/command_registry.h"
#include "cli/config_file.h"
#include "cli/secrets.h"
#include "cli/settings_flags.h"
#include "service/service.h"
#include "service/service_settings.h"
#include "service/worker/fault_hold.h"

namespace ra::cli {
namespace {

void SetUpLogging(const std::string& level) {
  auto logger = spdlog::stderr_color_mt("rewardaudit");
  spdlog::set_default_logger(logger);
  // logfmt-style lines with a UTC RFC 3339 timestamp.
  spdlog::set_pattern("ts=%Y-%m-%dT%H:%M:%S.%eZ level=%l %v", spdlog::pattern_time_type::utc);
  spdlog::set_level(spdlog::level::from_str(level));
  spdlog::flush_on(spdlog::level::warn);
}

int RunServe(service::ServeSettings s) {
  service::ServiceConfig& config = s.config;
  const service::FaultHoldOptions hold{config.process.fault_hold_after_claims, config.process.fault_hold_on,
                                       config.process.fault_marker};
  if (const std::string e = service::FaultHoldUsageError(hold, config.process.fault_injection); !e.empty()) {
    std::fprintf(stderr, "error: %s\n", e.c_str());
    return kExitUsage;
  }
  SetUpLogging(s.log_level);
  // Signals are taken by sigwait below; every thread started from here inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  config.isolation = s.isolation == "thread" ? service::Isolation::kThread : service::Isolation::kProcess;
  config.token = SecretSetting(config.token, "RA_TOKEN", "token");
  config.read_token = SecretSetting(config.read_token, "RA_READ_TOKEN", "read-token");
  config.webhooks.secret = SecretSetting(config.webhooks.secret, "RA_WEBHOOK_SECRET", "webhook-secret");
  // Unsigned notifications would let anyone who can reach a receiver forge verdicts.
  if (!config.webhooks.allow.empty() && config.webhooks.secret.empty()) {
    std::fprintf(stderr, "error: --webhook-allow needs a signing secret (--webhook-secret or env RA_WEBHOOK_SECRET)\n");
    return kExitUsage;
  }

  const std::string host = config.http.host;
  if (config.workers == 0 && !service::IsPostgresUrl(config.db_path)) {
    std::fprintf(stderr, "error: --workers 0 needs a shared store (--db postgresql://…): nothing would run the jobs\n");
    return kExitUsage;
  }
  auto svc = service::Service::Create(std::move(config));
  if (!svc) {
    std::fprintf(stderr, "error: %s\n", svc.error().message.c_str());
    // A --db that names no reachable store is a start-up (usage) error, like a bad flag.
    const std::string& code = svc.error().code;
    return code == "bad_store_url" || code == "store_unreachable" ? kExitUsage : kExitFailure;
  }
  auto port = (*svc)->Start();
  if (!port) {
    std::fprintf(stderr, "error: %s\n", port.error().message.c_str());
    return kExitFailure;
  }
  std::printf("listening on http://%s:%d\n", host.c_str(), *port);
  std::fflush(stdout);

  int sig = 0;
  sigwait(&signals, &sig);
  spdlog::info("event=signal signal={}", sig == SIGTERM ? "SIGTERM" : "SIGINT");
  (*svc)->Shutdown();
  spdlog::default_logger()->flush();
  return kExitOk;
}

CommandRegistrar serve_command("serve", [](CLI::App& app, CliContext& ctx) {
  auto settings = std::make_shared<service::ServeSettings>();
  CLI::App* sub = app.add_subcommand("serve", "Run the HTTP/JSON service (jobs, store, OpenAPI contract)");
  AddServeFlags(*sub, *settings);
  // Secrets are not rows of the settings table (nor of its docs): each defaults to its
  // environment variable, else its systemd credential (RunServe; docs/operations.md).
  sub->add_option("--token", settings->config.token,
                  "Bearer token required on mutating routes (default: env RA_TOKEN, else credential 'token')");
  sub->add_option("--read-token", settings->config.read_token,
                  "Bearer token required on every read but /healthz and the dashboard's files (default: env "
                  "RA_READ_TOKEN, else credential 'read-token'; none: reads open, and without --token only for a "
                  "loopback Host)");
  sub->add_option("--webhook-secret", settings->config.webhooks.secret,
                  "HMAC-SHA256 key signing webhook bodies (default: env RA_WEBHOOK_SECRET, else credential "
                  "'webhook-secret')");
  auto config_file = std::make_shared<std::string>();
  AddConfigFileOption(*sub, *config_file);
  sub->callback([sub, settings, config_file, &ctx] {
    if (auto applied = ApplyConfigFile(*sub, *config_file); !applied) {
      std::fprintf(stderr, "error: %s\n", applied.error().message.c_str());
      ctx.exit_code = kExitUsage;
      return;
    }
    ctx.exit_code = RunServe(*settings);
  });
});

}  // namespace
}  // namespace ra::cli
