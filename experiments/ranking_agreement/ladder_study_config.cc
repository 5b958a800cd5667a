// The ladder study's config as JSON (the `study` job kind) and its validation.
#include <string>

#include "common/json_reader.h"
#include "dqn/agent_input.h"
#include "dqn/dqn_config.h"
#include "experiments/ranking_agreement/ladder_study.h"
#include "mcts/rank.h"
#include "sim/env_config.h"
#include "sim/tracks_json.h"

namespace ra::experiments {
namespace {

using C = LadderStudyArgs;

const std::vector<std::string> kVariants = {"spec", "steering"};

std::vector<std::string> RolloutNames() {
  std::vector<std::string> out;
  for (auto p : {mcts::RolloutPolicy::kRandom, mcts::RolloutPolicy::kHold, mcts::RolloutPolicy::kPurePursuit,
                 mcts::RolloutPolicy::kGreedy}) {
    out.emplace_back(mcts::RolloutName(p));
  }
  return out;
}

// A LadderRequest whose errors name this field ("speed_ladder.levels", not "ladder.levels").
config::Field<C> LadderField(const std::string& name, mcts::LadderConfig C::*m, std::string doc) {
  return config::Nested(
      name, m, [](const mcts::LadderConfig& l) { return mcts::ToJson(l); },
      [name](const nlohmann::json& j, const mcts::LadderConfig&) -> Result<mcts::LadderConfig> {
        auto ladder = mcts::LadderConfigFromJson(j);
        if (!ladder && ladder.error().field.starts_with("ladder")) {
          Error e = ladder.error();
          e.field = name + e.field.substr(6);
          if (e.message.starts_with("ladder")) e.message = name + e.message.substr(6);
          return std::unexpected(std::move(e));
        }
        return ladder;
      },
      "LadderRequest", std::move(doc));
}

config::Field<C> CheckpointsField() {
  auto f = config::MakeField<C>("dqn_checkpoints", config::FieldType::kArray, "steps", {},
                                "training budgets of the learning-speed side, increasing, each ≥ 1000");
  f.range_text = "2 or more increasing integers ≥ 1000";
  f.schema = {{"minItems", 2}, {"items", {{"type", "integer"}, {"minimum", 1000}}}};
  f.get = [](const C& c) { return nlohmann::json(c.dqn_checkpoints); };
  f.read = [](C& c, JsonReader& r) -> Status {
    const nlohmann::json* v = r.Child("dqn_checkpoints");
    if (!v) return {};
    if (!v->is_array()) return FieldError("dqn_checkpoints", "must be an array of training budgets");
    c.dqn_checkpoints.clear();
    for (const auto& x : *v) {
      if (!x.is_number_integer()) return FieldError("dqn_checkpoints", "must hold whole numbers of steps only");
      c.dqn_checkpoints.push_back(x.get<std::int64_t>());
      if (c.dqn_checkpoints.size() > 64) return FieldError("dqn_checkpoints", "must list at most 64 budgets");
    }
    return {};
  };
  return f;
}

config::Field<C> VariantField() {
  auto f = config::MakeField<C>("variant", config::FieldType::kString, "", {},
                                "the DQN agent: `steering` (the 10 observations and δ) or `spec` (the paper's 10)");
  f.allowed = kVariants;
  f.get = [](const C& c) { return nlohmann::json(c.variant); };
  f.read = [](C& c, JsonReader& r) -> Status {
    std::string text;
    if (auto s = r.String("variant", text); !s || !r.Has("variant")) return s;
    if (text != kVariants[0] && text != kVariants[1]) {
      return FieldError("variant", config::AllowedMessage(kVariants) + ", got \"" + text + "\"");
    }
    c.variant = text;
    return {};
  };
  return f;
}

config::Field<C> RolloutsField() {
  auto f = config::MakeField<C>("rollouts", config::FieldType::kArray, "", {},
                                "MCTS rollout policies compared against the same agents; the first is the main one");
  const std::vector<std::string> names = RolloutNames();
  f.range_text = "1–4 of " + config::AllowedMessage(names).substr(8);
  f.schema = {{"minItems", 1}, {"maxItems", 4}, {"items", {{"type", "string"}, {"enum", names}}}};
  f.get = [](const C& c) {
    nlohmann::json out = nlohmann::json::array();
    for (auto r : c.rollouts) out.push_back(std::string(mcts::RolloutName(r)));
    return out;
  };
  f.read = [](C& c, JsonReader& r) -> Status {
    const nlohmann::json* v = r.Child("rollouts");
    if (!v) return {};
    if (!v->is_array() || v->empty() || v->size() > 4) {
      return FieldError("rollouts", "must be an array of 1 to 4 rollout policies");
    }
    c.rollouts.clear();
    for (const auto& x : *v) {
      if (!x.is_string()) return FieldError("rollouts", "must hold rollout policy names");
      RA_ASSIGN_OR_RETURN(auto policy, mcts::RolloutFromName(x.get<std::string>()));
      for (auto seen : c.rollouts) {
        if (seen == policy) return FieldError("rollouts", "lists \"" + x.get<std::string>() + "\" twice");
      }
      c.rollouts.push_back(policy);
    }
    return {};
  };
  return f;
}

}  // namespace

Status ValidateLadderStudy(const LadderStudyArgs& a) {
  RA_TRY(config::ValidateFields(LadderStudyFields(), a, ""));
  if (a.speed_ladder.axis != mcts::LadderAxis::kSpeed) return FieldError("speed_ladder.axis", "must be \"speed\"");
  if (a.budget_ladder.axis != mcts::LadderAxis::kIterations) {
    return FieldError("budget_ladder.axis", "must be \"iterations\"");
  }
  if (auto s = a.speed_ladder.Validate(); !s) {
    return FieldError("speed_ladder.levels", s.error().message);
  }
  if (auto s = a.budget_ladder.Validate(); !s) {
    return FieldError("budget_ladder.levels", s.error().message);
  }
  // Every level must be an environment the simulator takes (the agents train there too).
  const auto env_at = [&](double speed, const std::string& field) -> Status {
    sim::EnvConfig env;
    env.speed = speed;
    env.max_steps = a.max_steps;
    if (auto s = env.Validate(); !s) {
      return FieldError(field, "speed " + nlohmann::json(speed).dump() + ": " + s.error().message);
    }
    return {};
  };
  for (double speed : a.speed_ladder.levels) RA_TRY(env_at(speed, "speed_ladder.levels"));
  RA_TRY(env_at(a.budget_speed, "budget_speed"));
  if (a.tracks < 2 || a.tracks > 10000) {
    return FieldError("tracks.count", "must be in [2, 10000], got " + std::to_string(a.tracks));
  }
  if (a.seed0 > (std::uint64_t{1} << 62)) return FieldError("tracks.seed", "must be below 2^62");
  if (a.dqn_checkpoints.size() < 2) return FieldError("dqn_checkpoints", "needs at least 2 training budgets");
  for (std::size_t i = 0; i < a.dqn_checkpoints.size(); ++i) {
    if (a.dqn_checkpoints[i] < 1000 || (i > 0 && a.dqn_checkpoints[i] <= a.dqn_checkpoints[i - 1])) {
      return FieldError("dqn_checkpoints", "must be increasing training budgets >= 1000 steps");
    }
  }
  if (a.rollouts.empty()) return FieldError("rollouts", "needs at least one rollout policy");
  if (a.variant != kVariants[0] && a.variant != kVariants[1]) {
    return FieldError("variant", config::AllowedMessage(kVariants) + ", got \"" + a.variant + "\"");
  }
  return {};
}

const config::Table<LadderStudyArgs>& LadderStudyFields() {
  static const config::Table<C> table = [] {
    auto speed = LadderField("speed_ladder", &C::speed_ladder,
                             "the MCTS speed ladder; DQN agents are trained and evaluated at every level");
    speed.required = true;
    return config::Table<C>{
        std::move(speed),
        LadderField("budget_ladder", &C::budget_ladder,
                    "the MCTS iterations ladder, at `budget_speed`, compared with the DQN training budgets"),
        CheckpointsField(),
        config::Number("budget_speed", &C::budget_speed, "m/s", config::InLoOpen(0, 100),
                       "speed of the budget comparison"),
        sim::TracksField(&C::seed0, &C::tracks, "count 2–10000",
                         "the evaluation tracks `{seed, count}`: every MCTS level and every agent's evaluation"),
        config::Integer("dqn_steps", &C::dqn_steps, "steps", config::In(1000, static_cast<double>(dqn::kMaxSteps)),
                        "training steps of every agent on the speed ladder"),
        config::Integer("train_seeds", &C::train_seeds, "", config::In(2, 20), "agents per reward and level"),
        VariantField(),
        config::Integer("frame_stack", &C::frame_stack, "frames", config::In(1, dqn::kMaxFrameStack),
                        "observations per network input (4 with `spec`: the paper-faithful agent)"),
        RolloutsField(),
        config::Integer("iterations", &C::iterations, "", config::In(1, 20000),
                        "MCTS iterations per decision on the speed ladder"),
        config::Integer("max_steps", &C::max_steps, "steps", config::In(1, 10000),
                        "episode step limit, training and evaluation"),
        config::Integer("bootstrap", &C::bootstrap, "", config::In(100, 100000),
                        "bootstrap resamples for the τ intervals"),
    };
  }();
  return table;
}

nlohmann::json ToJson(const LadderStudyArgs& a) { return config::ToJson(LadderStudyFields(), a); }

Result<LadderStudyArgs> LadderStudyArgsFromJson(const nlohmann::json& j) {
  if (!j.is_object()) return FieldError("", "a study config must be a JSON object");
  RA_ASSIGN_OR_RETURN(LadderStudyArgs a, config::FromJson(LadderStudyFields(), j, "", LadderStudyArgs{}));
  RA_TRY(ValidateLadderStudy(a));
  return a;
}

}  // namespace ra::experiments
