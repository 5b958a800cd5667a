// The predictive-validity study's config as JSON (a `study` job with
// "kind": "predictive-validity", docs/config.md PredictiveStudyConfig): the same fields as
// the CLI's flags, driven by one table.
#include <string>

#include "common/json_reader.h"
#include "dqn/agent_input.h"
#include "dqn/dqn_config.h"
#include "experiments/predictive_validity/predictive_study.h"
#include "mcts/mcts_config.h"
#include "sim/tracks_json.h"

namespace ra::experiments {
namespace {

using C = PredictiveArgs;

constexpr std::size_t kMaxLevels = 8;

config::Field<C> SpeedsField() {
  auto f = config::MakeField<C>("speeds", config::FieldType::kArray, "m/s", {},
                                "levels: planner, learnability and agents at every speed");
  f.range_text = "2–8 increasing numbers in (0, 100]";
  f.schema = {{"minItems", 2}, {"maxItems", kMaxLevels}, {"items", {{"type", "number"}}}};
  f.get = [](const C& c) { return nlohmann::json(c.speeds); };
  f.read = [](C& c, JsonReader& r) -> Status {
    const nlohmann::json* v = r.Child("speeds");
    if (!v) return {};
    if (!v->is_array() || v->size() < 2 || v->size() > kMaxLevels) {
      return FieldError("speeds", "must be an array of 2 to 8 speeds");
    }
    c.speeds.clear();
    for (const auto& x : *v) {
      if (!x.is_number() || !(x.get<double>() > 0 && x.get<double>() <= 100)) {
        return FieldError("speeds", "must hold speeds in (0, 100] m/s");
      }
      c.speeds.push_back(x.get<double>());
    }
    return {};
  };
  return f;
}

config::Field<C> RolloutField() {
  auto f = config::MakeField<C>("rollout", config::FieldType::kString, "", {}, "the planner's rollout policy");
  for (auto p : {mcts::RolloutPolicy::kRandom, mcts::RolloutPolicy::kHold, mcts::RolloutPolicy::kPurePursuit,
                 mcts::RolloutPolicy::kGreedy}) {
    f.allowed.emplace_back(mcts::RolloutName(p));
  }
  f.get = [](const C& c) { return nlohmann::json(std::string(mcts::RolloutName(c.rollout))); };
  f.read = [allowed = f.allowed](C& c, JsonReader& r) -> Status {
    std::string text;
    if (auto s = r.String("rollout", text); !s || !r.Has("rollout")) return s;
    auto policy = mcts::RolloutFromName(text);
    if (!policy) return FieldError("rollout", config::AllowedMessage(allowed) + ", got \"" + text + "\"");
    c.rollout = *policy;
    return {};
  };
  return f;
}

config::Field<C> LearnabilityField() {
  return config::Nested(
      "learnability", &C::learnability, [](const learnability::LearnabilityConfig& l) { return learnability::ToJson(l); },
      [](const nlohmann::json& j, const learnability::LearnabilityConfig& base)
          -> Result<learnability::LearnabilityConfig> {
        auto l = learnability::LearnabilityConfigFromJson(j, base);
        if (!l) {
          Error e = l.error();
          // Validate names "learnability.<field>" already; the table's reader names "<field>".
          if (!e.field.starts_with("learnability")) e.field = e.field.empty() ? "learnability" : "learnability." + e.field;
          return std::unexpected(std::move(e));
        }
        return l;
      },
      "LearnabilityConfig", "the learnability measurement (its tracks capped at `tracks.count`)");
}

}  // namespace

const config::Table<PredictiveArgs>& PredictiveStudyFields() {
  static const config::Table<C> table = {
      SpeedsField(),
      sim::TracksField(&C::seed0, &C::tracks, "count 1–1000",
                       "the evaluation tracks `{seed, count}` shared by planner, learnability and agents"),
      config::Integer("dqn_steps", &C::dqn_steps, "steps", config::In(2000, static_cast<double>(dqn::kMaxSteps)),
                      "training steps of every steering agent and the paper-faithful one"),
      config::Integer("train_seeds", &C::train_seeds, "", config::In(1, 20), "agents per reward and level"),
      config::Number("probe_fraction", &C::probe_fraction, "", config::InOpen(0, 1),
                     "the probe: the training evaluated after this share of its steps (rounded down to 1000)"),
      config::Bool("paper_agent", &C::paper_agent, "also train the paper-faithful agent at `paper_speed`"),
      config::Number("paper_speed", &C::paper_speed, "m/s", config::InLoOpen(0, 100),
                     "speed of the paper-faithful agent, one of `speeds`"),
      config::Integer("paper_frame_stack", &C::paper_frame_stack, "frames", config::In(1, dqn::kMaxFrameStack),
                      "frames the paper-faithful agent (variant spec) stacks"),
      config::Integer("iterations", &C::iterations, "", config::In(1, 20000), "planner K, fixed per decision"),
      config::Integer("depth", &C::depth, "steps", config::In(1, 1000), "planner horizon H"),
      config::Number("gamma", &C::gamma, "", config::InLoOpen(0, 1), "planner discount"),
      RolloutField(),
      LearnabilityField(),
      config::Integer("max_steps", &C::max_steps, "steps", config::In(1, 10000),
                      "episode step limit, training and evaluation"),
      config::Integer("bootstrap", &C::bootstrap, "", config::In(100, 100000),
                      "reward resamples per τ and ρ interval"),
  };
  return table;
}

nlohmann::json ToJson(const PredictiveArgs& a) { return config::ToJson(PredictiveStudyFields(), a); }

Result<PredictiveArgs> PredictiveArgsFromJson(const nlohmann::json& j) {
  if (!j.is_object()) return FieldError("", "a study config must be a JSON object");
  RA_ASSIGN_OR_RETURN(PredictiveArgs a, config::FromJson(PredictiveStudyFields(), j, "", PredictiveArgs{}));
  RA_TRY(config::ValidateFields(PredictiveStudyFields(), a, ""));
  // Rewards are the job's: validate with placeholders for the count check only.
  PredictiveArgs check = a;
  if (check.specs.size() < 2) check.specs.assign(2, "");
  RA_TRY(ValidatePredictive(check));
  return a;
}

}  // namespace ra::experiments
