#include "service/jobs/worker_process.h"

#include <pthread.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <memory>
#include <mutex>
#include <thread>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "service/jobs/fault_kind.h"
#include "service/jobs/job_execution.h"
#include "service/http/log_escape.h"
#include "service/store/store.h"

namespace ra::service {
namespace {

using Clock = std::chrono::steady_clock;

// What the command reader, the heartbeat and the job loop share.
struct WorkerState {
  std::mutex mu;
  std::condition_variable cv;
  bool wake = false;
  bool stop = false;
  std::string current;                    // the job running now
  std::shared_ptr<ExecutionFlags> flags;  // its flags
};

void ApplyMemoryLimit(std::int64_t mb) {
  if (mb <= 0) return;
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer reserves terabytes of address space for its shadow memory.
  spdlog::warn("event=memory_limit_skipped reason=\"AddressSanitizer build\" limit_mb={}", mb);
#else
  const rlim_t bytes = static_cast<rlim_t>(mb) << 20;
  rlimit lim{bytes, bytes};
  if (::setrlimit(RLIMIT_AS, &lim) != 0) spdlog::warn("event=memory_limit_failed limit_mb={}", mb);
#endif
}

void Report(int fd, const std::string& line) {
  if (fd < 0) return;
  const std::string out = line + "\n";
  [[maybe_unused]] const ssize_t n = ::write(fd, out.data(), out.size());
}

// Supervised: commands from stdin, one per line. EOF means the supervisor is gone: the
// job's lease will run out (or the next server's start-up recovers it), so stop at once.
void ReadCommands(WorkerState& state) {
  std::string buf;
  char chunk[256];
  for (;;) {
    const ssize_t n = ::read(0, chunk, sizeof chunk);
    if (n <= 0) ::_exit(0);
    buf.append(chunk, static_cast<std::size_t>(n));
    for (auto nl = buf.find('\n'); nl != std::string::npos; nl = buf.find('\n')) {
      const std::string cmd = buf.substr(0, nl);
      buf.erase(0, nl + 1);
      std::lock_guard lock(state.mu);
      if (cmd == "wake") {
        state.wake = true;
      } else if (cmd == "stop") {
        state.stop = true;
      } else if (cmd == "requeue") {
        state.stop = true;
        if (state.flags) {
          state.flags->requeue.store(true);
          state.flags->cancel.store(true);
        }
      } else if (cmd.starts_with("cancel ") && state.flags && state.current == cmd.substr(7)) {
        state.flags->cancel.store(true);
      }
      state.cv.notify_all();
    }
  }
}

// Unsupervised: SIGTERM/SIGINT stop claiming; the running job finishes.
void WaitForSignals(WorkerState& state, sigset_t signals) {
  int sig = 0;
  sigwait(&signals, &sig);
  std::lock_guard lock(state.mu);
  state.stop = true;
  state.cv.notify_all();
}

// Renews the lease every heartbeat until `done`; a lost lease or a requested cancel
// sets the job's flags.
void Heartbeat(Store& store, const WorkerProcessOptions& o, const std::string& job_id, ExecutionFlags& flags,
               WorkerState& state, const bool& done) {
  std::unique_lock lock(state.mu);
  while (!done) {
    state.cv.wait_for(lock, std::chrono::duration<double>(o.heartbeat_s), [&] { return done; });
    if (done) break;
    lock.unlock();
    auto lease = store.RenewLease(job_id, o.worker_id, o.lease_s);
    lock.lock();
    if (!lease) {
      spdlog::warn("event=heartbeat_failed job={} error=\"{}\"", job_id, LogEscape(lease.error().message));
      continue;
    }
    if (!lease->held) {
      flags.lease_lost.store(true);
      flags.cancel.store(true);
    } else if (lease->cancel_requested) {
      flags.cancel.store(true);
    }
  }
}

void RunOne(Store& store, const JobKindRegistry& kinds, JobEvents& events, const WorkerProcessOptions& o,
            WorkerState& state, const JobRecord& job) {
  auto flags = std::make_shared<ExecutionFlags>();
  {
    std::lock_guard lock(state.mu);
    state.current = job.id;
    state.flags = flags;
    if (job.cancel_requested) flags->cancel.store(true);
  }
  Report(o.status_fd, "claim " + job.id + " " + job.kind);
  spdlog::info("event=job_start job={} kind={} attempt={} worker={}", job.id, job.kind, job.attempts, o.worker_id);
  bool done = false;
  std::thread beat([&] { Heartbeat(store, o, job.id, *flags, state, done); });
  const auto start = Clock::now();
  Result<JobOutput> output =
      ExecuteJob(job, kinds, store, events, {o.progress_interval_s, o.job_threads, o.max_artifact_bytes}, *flags);
  if (output && flags->requeue.load()) flags->requeue.store(false);  // finished after all: keep it
  {
    std::lock_guard lock(state.mu);
    done = true;
    state.cv.notify_all();
  }
  beat.join();
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  std::string line = fmt::format("end {} requeued 0 0", job.id);
  if (flags->lease_lost.load()) {
    spdlog::warn("event=lease_lost job={} worker={} (another worker owns it now; result dropped)", job.id, o.worker_id);
  } else {
    const WrittenOutcome w = WriteJobOutcome(store, job, std::move(output), *flags, o.worker_id);
    if (!w.requeued) {
      line = fmt::format("end {} {} {:.3f} {}", job.id, JobStateName(w.state), seconds, w.sim_steps);
      spdlog::info("event=job_end job={} kind={} state={} seconds={:.3f}{}", job.id, job.kind,
                   JobStateName(w.state), seconds,
                   w.error_message.empty() ? "" : " error=\"" + LogEscape(w.error_message) + "\"");
    }
  }
  Report(o.status_fd, line);
  std::lock_guard lock(state.mu);
  state.current.clear();
  state.flags.reset();
}

}  // namespace

int RunWorkerProcess(const WorkerProcessOptions& o) {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  if (!o.supervised) pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  ApplyMemoryLimit(o.memory_limit_mb);
  auto store = OpenSqliteStore(o.db_path, {.read_connections = 1});
  if (!store) {
    spdlog::error("event=worker_store_failed error=\"{}\"", LogEscape(store.error().message));
    return 1;
  }
  JobKindRegistry kinds;
  RegisterBuiltinKinds(kinds);
  if (o.fault_injection) RegisterFaultKind(kinds);
  JobEvents events;  // nobody long-polls in a worker; the progress reporter bumps it
  WorkerState state;
  std::thread commands = o.supervised ? std::thread([&state] { ReadCommands(state); })
                                      : std::thread([&state, signals] { WaitForSignals(state, signals); });
  commands.detach();
  spdlog::info("event=worker_start worker={} pid={}", o.worker_id, ::getpid());
  for (;;) {
    {
      std::lock_guard lock(state.mu);
      if (state.stop) break;
      state.wake = false;
    }
    auto claimed = (*store)->ClaimNextJob(LeaseRequest{o.worker_id, o.lease_s});
    if (claimed && claimed->has_value()) {
      RunOne(**store, kinds, events, o, state, **claimed);
      continue;
    }
    if (!claimed) spdlog::error("event=claim_failed worker={} error=\"{}\"", o.worker_id, LogEscape(claimed.error().message));
    std::unique_lock lock(state.mu);
    // Poll now and then too: jobs may be queued by another process sharing the store.
    state.cv.wait_for(lock, std::chrono::seconds(1), [&] { return state.stop || state.wake; });
  }
  spdlog::info("event=worker_stop worker={}", o.worker_id);
  return 0;
}

}  // namespace ra::service
