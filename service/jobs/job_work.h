// The work a job will do, as its kind declares it (JobKind::DeclareWork) from the
// normalised config. PrepareJob (job_request.cc) admits a job only through AdmitWork
// (work_caps.h), which applies every shared cap to every part declared here: the
// single-field caps and the total simulator steps of a ranking, the physical sense of
// every environment (a ranking's on each ladder level), the arithmetic of a training. A
// kind cannot skip a check by forgetting to call it; declaring nothing at all is refused
// as an internal error (docs/service.md, "Admission").
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "common/error.h"
#include "dqn/dqn_config.h"
#include "mcts/rank.h"
#include "service/service_config.h"
#include "sim/env_config.h"

namespace ra::service {

struct JobWork {
  struct Env {
    sim::EnvConfig env;
    std::string field = "env";  // how errors name it
  };
  struct Ranking {
    mcts::RankConfig rank;       // its env is checked as "env", its ladder's levels too
    int candidates = 1;          // rewards ranked together
    double repeats = 1;          // whole rankings run (tune: its budget)
    std::string repeats_field;   // the field that sets `repeats`
    // Each candidate's learnability is measured too, once at the ranking's base config
    // (docs/learnability.md), at the default learnability config.
    bool learnability = false;
  };
  struct Training {
    dqn::DqnConfig dqn;  // its env is checked as "dqn.env"
    int eval_tracks = 0;
    int eval_max_steps = 0;
  };
  std::vector<Env> envs;
  std::vector<Ranking> rankings;
  std::vector<Training> trainings;
  // Totals only one kind has (a study's ladders and agents together), run after the above.
  std::vector<std::function<Status(const JobLimits&)>> own_checks;
  // A kind that runs no simulator at all (fault injection, tests) says so explicitly.
  bool no_simulation = false;

  bool Empty() const { return envs.empty() && rankings.empty() && trainings.empty() && own_checks.empty(); }
};

}  // namespace ra::service
