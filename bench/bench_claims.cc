// Claim rate of the store's queue (docs/scale-out.md): `--claimers` threads, each on its
// own connection as a separate worker process would be, claim a unit of work under a
// lease, finish it at once (an empty result) and claim the next, until `--tasks` are
// gone. `--mode tasks` (default): the units are tasks of one running job (the tasks table,
// what workers claim while they spread a rank job); `--mode jobs`: queued jobs. Prints
// tasks/s and the claim latency distribution (p50, p99, max). A plain program
// rather than a Google Benchmark: the figure is one timed run over a real database.
//
//   build/bench/bench_claims --db postgresql://ra@127.0.0.1:PORT/DB [--claimers 64] [--tasks 20000]
//                            [--mode tasks|jobs]
//   (bench/scale_out.sh starts a throw-away cluster and runs it)
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "service/store/store.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Args {
  std::string db;
  int claimers = 64;
  int tasks = 20000;
  std::string mode = "tasks";
};

Args Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--db") a.db = argv[i + 1];
    if (k == "--claimers") a.claimers = std::atoi(argv[i + 1]);
    if (k == "--tasks") a.tasks = std::atoi(argv[i + 1]);
    if (k == "--mode") a.mode = argv[i + 1];
  }
  return a;
}

double Quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = Parse(argc, argv);
  if (a.db.empty() || a.claimers < 1 || a.tasks < 1 || (a.mode != "tasks" && a.mode != "jobs")) {
    std::fprintf(stderr, "usage: bench_claims --db URL|FILE [--claimers N] [--tasks N] [--mode tasks|jobs]\n");
    return 2;
  }
  auto setup = ra::service::OpenStore(a.db, 1);
  if (!setup) {
    std::fprintf(stderr, "error: %s\n", setup.error().message.c_str());
    return 2;
  }
  const std::string run = std::to_string(std::chrono::system_clock::now().time_since_epoch().count());
  const bool tasks_mode = a.mode == "tasks";
  std::string job_id = "job_b" + run;
  if (tasks_mode) {
    // One running job (its coordinator's claim) holding every task.
    if (auto j = (*setup)->InsertJob({job_id, "bench", "{}", "h", {}, ""}, 1 << 30); !j) {
      std::fprintf(stderr, "insert failed: %s\n", j.error().message.c_str());
      return 1;
    }
    if (auto c = (*setup)->ClaimNextJob({"coordinator", 3600}); !c || !c->has_value()) {
      std::fprintf(stderr, "could not claim the job\n");
      return 1;
    }
    std::vector<ra::service::NewTask> batch;
    for (int i = 0; i < a.tasks; ++i) {
      batch.push_back({"t" + std::to_string(i), R"({"first":)" + std::to_string(i) + "}"});
      if (batch.size() == 1000 || i + 1 == a.tasks) {
        if (auto s = (*setup)->AddTasks(job_id, batch); !s) {
          std::fprintf(stderr, "add tasks failed: %s\n", s.error().message.c_str());
          return 1;
        }
        batch.clear();
      }
    }
  }
  for (int i = 0; !tasks_mode && i < a.tasks; ++i) {
    auto j = (*setup)->InsertJob({"job_b" + run + "_" + std::to_string(i), "bench", "{}", "h", {}, ""}, a.tasks + 1);
    if (!j) {
      std::fprintf(stderr, "insert failed: %s\n", j.error().message.c_str());
      return 1;
    }
  }
  std::vector<std::unique_ptr<ra::service::Store>> stores;
  for (int t = 0; t < a.claimers; ++t) {
    auto s = ra::service::OpenStore(a.db, 1);
    if (!s) {
      std::fprintf(stderr, "claimer %d: %s\n", t, s.error().message.c_str());
      return 2;
    }
    stores.push_back(std::move(*s));
  }
  std::vector<std::vector<double>> latency(static_cast<std::size_t>(a.claimers));
  std::atomic<int> errors{0};
  const auto start = Clock::now();
  std::vector<std::thread> threads;
  for (int t = 0; t < a.claimers; ++t) {
    threads.emplace_back([&, t] {
      ra::service::Store& store = *stores[static_cast<std::size_t>(t)];
      const ra::service::LeaseRequest lease{"bench-" + std::to_string(t), 60};
      for (;;) {
        const auto t0 = Clock::now();
        if (tasks_mode) {
          auto c = store.ClaimTask({"", lease.owner, lease.lease_s, 3});
          latency[static_cast<std::size_t>(t)].push_back(std::chrono::duration<double>(Clock::now() - t0).count());
          if (!c) {
            ++errors;
            continue;
          }
          if (!c->has_value()) return;
          if (!store.FinishTask((*c)->job_id, (*c)->key, true, "[]")) ++errors;
          continue;
        }
        auto c = store.ClaimNextJob(lease);
        latency[static_cast<std::size_t>(t)].push_back(std::chrono::duration<double>(Clock::now() - t0).count());
        if (!c) {
          ++errors;
          continue;
        }
        if (!c->has_value()) return;
        if (!store.FinishJob((*c)->id, {ra::service::JobState::kSucceeded, "{}", "", {}, lease.owner})) ++errors;
      }
    });
  }
  for (auto& t : threads) t.join();
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  std::vector<double> all;
  for (auto& v : latency) all.insert(all.end(), v.begin(), v.end());
  std::printf("backend=%s mode=%s claimers=%d tasks=%d wall_s=%.3f tasks_per_s=%.0f claim_p50_ms=%.3f claim_p99_ms=%.3f "
              "claim_max_ms=%.3f errors=%d\n",
              (*setup)->Backend().c_str(), a.mode.c_str(), a.claimers, a.tasks, wall, a.tasks / wall, 1e3 * Quantile(all, 0.5),
              1e3 * Quantile(all, 0.99), 1e3 * *std::max_element(all.begin(), all.end()), errors.load());
  return errors.load() == 0 ? 0 : 1;
}
