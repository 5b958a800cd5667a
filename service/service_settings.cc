#include "service/service_settings.h"

#include <nlohmann/json.hpp>

namespace ra::service {
namespace {

using config::Bounds;
using config::In;
using config::NoBounds;
using SS = ServeSettings;
using WS = WorkerSettings;
using SC = ServiceConfig;
using WP = WorkerProcessConfig;
using WO = WorkerProcessOptions;

// A row; `serve` / `worker` are the field it sets in each command (nullopt: not a flag there).
Setting Row(std::string flag, std::string unit, Bounds bounds, std::string doc,
            std::optional<SettingRef<SS>> serve, std::optional<SettingRef<WS>> worker = std::nullopt) {
  return {std::move(flag), std::move(unit), bounds, {}, std::move(doc), std::move(serve), std::move(worker)};
}

Setting OneOf(Setting s, std::vector<std::string> allowed) {
  s.allowed = std::move(allowed);
  return s;
}

Setting NoDefault(Setting s) {
  s.show_default = false;
  return s;
}

std::vector<Setting> MakeTable() {
  constexpr double kTiB = 1099511627776.0;
  constexpr auto w = &WS::options;
  constexpr auto c = &SS::config;
  return {
      Row("--db", "", NoBounds(),
          "Store: a SQLite file (created when missing) or a shared PostgreSQL database, postgresql://USER@HOST:PORT/DB",
          At<SS>(c, &SC::db_path), At<WS>(w, &WO::db_path)),
      Row("--host", "", NoBounds(), "Address to bind (loopback unless told otherwise)",
          At<SS>(c, &SC::http, &HttpServerOptions::host)),
      Row("--port", "", In(0, 65535), "TCP port; 0 picks a free one and prints it",
          At<SS>(c, &SC::http, &HttpServerOptions::port)),
      Row("--workers", "", In(0, 64),
          "Worker processes (jobs run at once); 0 with a PostgreSQL store: workers started elsewhere run them",
          At<SS>(c, &SC::workers)),
      OneOf(Row("--isolation", "", NoBounds(),
                "process: jobs run in supervised worker processes; thread: inside the server (no crash containment)",
                At<SS>(&SS::isolation)),
            {"process", "thread"}),
      NoDefault(Row("--worker-id", "", NoBounds(),
                    "Stable worker name, unique across hosts (default: HOST-PID); a worker restarted under the "
                    "same name re-queues its previous incarnation's jobs at once",
                    std::nullopt, At<WS>(w, &WO::worker_id))),
      Row("--concurrency", "", In(1, 256), "Jobs this worker runs at once", std::nullopt,
          At<WS>(w, &WO::concurrency)),
      Row("--exit-when-idle", "s", In(0, 1e7),
          "Exit 0 once nothing was claimable for this many seconds (0 = run until SIGTERM; for Slurm, Kubernetes Jobs)",
          std::nullopt, At<WS>(w, &WO::exit_when_idle_s)),
      Row("--max-attempts", "", In(1, 100),
          "Crashes (or lapsed leases) of a job's worker before the job fails for good",
          At<SS>(c, &SC::process, &WP::max_attempts), At<WS>(w, &WO::max_attempts)),
      Row("--worker-memory-mb", "MiB", In(0, 1 << 30), "Address-space limit per worker process, MiB (0 = none)",
          At<SS>(c, &SC::process, &WP::memory_limit_mb)),
      Row("--memory-limit-mb", "MiB", In(0, 1 << 30), "Address-space limit (RLIMIT_AS), MiB; 0 = none", std::nullopt,
          At<WS>(w, &WO::memory_limit_mb)),
      Row("--cancel-grace", "s", In(0, 600), "Seconds a cancelled job's worker may take to stop before it is killed",
          At<SS>(c, &SC::process, &WP::cancel_grace_s)),
      Row("--job-timeout", "s", In(0, 1e7), "Seconds a job may run before it is killed (0 = no limit)",
          At<SS>(c, &SC::process, &WP::job_timeout_s)),
      Row("--lease", "s", In(0.5, 3600), "Claim lease, s (renewed by heartbeat)",
          At<SS>(c, &SC::process, &WP::lease_s), At<WS>(w, &WO::lease_s)),
      Row("--heartbeat", "s", In(0.05, 600), "Lease renewal interval, s",
          At<SS>(c, &SC::process, &WP::heartbeat_s), At<WS>(w, &WO::heartbeat_s)),
      Row("--job-threads", "", In(0, 256), "Threads per job (0 = all cores)", At<SS>(c, &SC::job_threads),
          At<WS>(w, &WO::job_threads)),
      Row("--task-size", "episodes", In(0, 10000),
          "Episodes per task when a worker splits a rank job it claimed (0 = each job runs whole in one worker; "
          "results are the same either way)",
          At<SS>(c, &SC::task_size), At<WS>(w, &WO::task_size)),
      NoDefault(Row("--progress-interval", "s", In(0.001, 60), "Least time between progress writes, s", std::nullopt,
                    At<WS>(w, &WO::progress_interval_s))),
      NoDefault(Row("--supervised", "", NoBounds(), "Commands on stdin, status lines on --status-fd (set by serve)",
                    std::nullopt, At<WS>(w, &WO::supervised))),
      NoDefault(Row("--status-fd", "", NoBounds(), "File descriptor for status lines (supervised)", std::nullopt,
                    At<WS>(w, &WO::status_fd))),
      NoDefault(Row("--max-artifact-bytes", "bytes", In(1024, kTiB), "Largest artifact a job may store", std::nullopt,
                    At<WS>(w, &WO::max_artifact_bytes))),
      Row("--max-queue", "jobs", In(1, 1000000), "Queued jobs beyond which submissions get 429",
          At<SS>(c, &SC::max_queue)),
      Row("--max-body", "bytes", In(1024, 64 << 20), "Largest request body, bytes (413 beyond)",
          At<SS>(c, &SC::http, &HttpServerOptions::max_body_bytes)),
      Row("--http-threads", "", In(4, 1024), "HTTP connection threads",
          At<SS>(c, &SC::http, &HttpServerOptions::threads)),
      Row("--head-timeout", "s", In(0.5, 300), "Seconds from connecting to a complete request head (408 or closed beyond)",
          At<SS>(c, &SC::http, &HttpServerOptions::head_timeout_s)),
      Row("--max-connections", "", In(16, 1 << 20),
          "Connections waiting for a request head, all clients; beyond, the oldest idle one of the client holding "
          "most is closed (at most the open-file limit - 256)",
          At<SS>(c, &SC::http, &HttpServerOptions::max_connections)),
      Row("--max-client-connections", "", In(1, 1 << 20),
          "Connections waiting for a request head from one client address; beyond, its oldest idle one is closed",
          At<SS>(c, &SC::http, &HttpServerOptions::max_client_connections)),
      Row("--plot-replay-budget", "steps/min", In(0, 1e13),
          "Estimated simulator steps of plot search replays (tree.svg at a new step, trajectories of another seed) "
          "one client address may start per minute without a token; 0: replays need a token (429 with Retry-After "
          "beyond)",
          At<SS>(c, &SC::plot_replay_steps_per_minute)),
      Row("--shutdown-grace", "s", In(0, 3600), "Seconds running jobs may finish at shutdown",
          At<SS>(c, &SC::shutdown_grace_s)),
      Row("--max-sim-steps", "steps", In(1e3, 1e15), "Estimated simulator steps a rank or tune job may take",
          At<SS>(c, &SC::limits, &JobLimits::max_sim_steps)),
      Row("--max-train-work", "multiply-adds", In(1e6, 1e17), "Estimated multiply-adds a train job may take",
          At<SS>(c, &SC::limits, &JobLimits::max_train_work)),
      Row("--max-study-work", "multiply-adds", In(1e6, 1e18),
          "Estimated multiply-adds the trainings of a study job may take, all agents together",
          At<SS>(c, &SC::limits, &JobLimits::max_study_work)),
      Row("--max-track-points", "samples", In(1000, 1e8), "Centerline samples a track may have",
          At<SS>(c, &SC::limits, &JobLimits::max_track_points)),
      [] {
        Setting s = Row("--webhook-allow", "", NoBounds(),
                        "Host (or host:port) job webhooks may be sent to; repeat or comma-separate. Default: none (off)",
                        At<SS>(&SS::config, &SC::webhooks, &WebhookConfig::allow));
        s.delimiter = ',';
        s.show_default = false;
        return s;
      }(),
      Row("--webhook-attempts", "", In(1, 20), "POSTs per webhook before it is marked failed",
          At<SS>(c, &SC::webhooks, &WebhookConfig::max_attempts)),
      Row("--webhook-backoff", "s", In(0.01, 600), "Seconds before the first webhook retry (doubles)",
          At<SS>(c, &SC::webhooks, &WebhookConfig::backoff_s)),
      Row("--webhook-timeout", "s", In(0.1, 60),
          "Seconds one whole webhook POST may take (connect, send, the answer's status line)",
          At<SS>(c, &SC::webhooks, &WebhookConfig::timeout_s)),
      Row("--retention-max-age-days", "days", In(0, 36500),
          "GC: finished jobs older than this are deleted (never pinned ones, nor one a later job builds on); 0 = "
          "no age limit",
          At<SS>(c, &SC::retention, &RetentionConfig::policy, &RetentionPolicy::max_age_days)),
      Row("--retention-max-store-mb", "MiB", In(0, 1ll << 30),
          "GC: the oldest finished jobs are deleted until what the jobs hold is under this; 0 = no size limit",
          At<SS>(c, &SC::retention, &RetentionConfig::policy, &RetentionPolicy::max_store_mb)),
      Row("--retention-interval", "s", In(0, 1e7),
          "Seconds between GC passes (the first at start) while a retention limit is set; 0 = none",
          At<SS>(c, &SC::retention, &RetentionConfig::interval_s)),
      OneOf(Row("--log-level", "", NoBounds(), "Least severity logged to stderr (logfmt lines)", At<SS>(&SS::log_level),
                At<WS>(&WS::log_level)),
            {"trace", "debug", "info", "warn", "error", "off"}),
      NoDefault(Row("--fault-injection", "", NoBounds(),
                    "Test only: accept the 'fault' job kind (abort, segv, hang, alloc on purpose)",
                    At<SS>(c, &SC::process, &WP::fault_injection), At<WS>(w, &WO::fault_injection))),
      NoDefault(Row("--fault-hold-after-claims", "claims", In(1, 1000000),
                    "Test only (needs --fault-injection): at this claim a worker writes --fault-marker and blocks "
                    "forever, holding the lease without renewing it",
                    At<SS>(c, &SC::process, &WP::fault_hold_after_claims),
                    At<WS>(w, &WO::fault_hold, &FaultHoldOptions::after_claims))),
      Row("--fault-hold-on", "", NoBounds(),
          "Test only: claims that count: any, job, task, or a task type (episodes, training, rank)",
          At<SS>(c, &SC::process, &WP::fault_hold_on), At<WS>(w, &WO::fault_hold, &FaultHoldOptions::on)),
      NoDefault(Row("--fault-marker", "", NoBounds(),
                    "Test only: file the holding worker writes (exclusively): pid, worker, job, task, attempt, lease",
                    At<SS>(c, &SC::process, &WP::fault_marker), At<WS>(w, &WO::fault_hold, &FaultHoldOptions::marker))),
  };
}

template <class S>
std::string TypeOf(const SettingRef<S>& ref) {
  constexpr const char* kNames[] = {"number", "integer", "integer", "integer", "string", "boolean", "array"};
  return kNames[ref.index()];
}

template <class S>
std::string DefaultOf(const SettingRef<S>& ref) {
  S defaults;
  return std::visit([&](const auto& get) { return nlohmann::json(get(defaults)).dump(); }, ref);
}

}  // namespace

const std::vector<Setting>& CommandSettings() {
  static const std::vector<Setting> table = MakeTable();
  return table;
}

std::string SettingsMarkdownTable() {
  std::string out =
      "| flag | `serve` | `worker` | type | default | unit | range | meaning |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const Setting& s : CommandSettings()) {
    const std::string type = s.serve ? TypeOf(*s.serve) : TypeOf(*s.worker);
    std::string def = "–";
    if (s.show_default) {
      const std::string serve = s.serve ? DefaultOf(*s.serve) : "";
      const std::string worker = s.worker ? DefaultOf(*s.worker) : "";
      def = !s.serve ? "`" + worker + "`"
            : !s.worker || serve == worker ? "`" + serve + "`"
                                           : "serve `" + serve + "`, worker `" + worker + "`";
    }
    std::string range;
    for (const std::string& a : s.allowed) range += (range.empty() ? "`" : ", `") + a + "`";
    if (range.empty()) range = config::BoundsText(s.bounds, type == "integer");
    out += "| `" + s.flag + "` | " + (s.serve ? "yes" : "–") + " | " + (s.worker ? "yes" : "–") + " | " + type +
           " | " + def + " | " + (s.unit.empty() ? "–" : s.unit) + " | " + (range.empty() ? "–" : range) + " | " +
           s.doc + " |\n";
  }
  return out;
}

}  // namespace ra::service
