#include "dqn/dqn_config.h"

#include <string>

#include "dqn/agent_input.h"
#include "sim/lane_env.h"

namespace ra::dqn {
namespace {

constexpr const char* kPrefix = "dqn";

std::string F(std::string_view name) { return std::string(kPrefix) + "." + std::string(name); }

using namespace ra::config;
using C = DqnConfig;

// "hidden": an array of layer widths, read and checked by hand.
Field<C> HiddenField() {
  auto f = MakeField<C>("hidden", FieldType::kArray, "units", {},
                        "hidden layer widths; the net is k·10 (k·11) → hidden → 3");
  f.range_text = "1–" + std::to_string(kMaxHiddenLayers) + " layers of 1–" + std::to_string(kMaxWidth);
  f.schema = {{"minItems", 1}, {"maxItems", kMaxHiddenLayers},
              {"items", {{"type", "integer"}, {"minimum", 1}, {"maximum", kMaxWidth}}}};
  f.get = [](const C& c) { return nlohmann::json(c.hidden); };
  f.read = [](C& c, JsonReader& r) -> Status {
    const nlohmann::json* v = r.Child("hidden");
    if (!v) return {};
    if (!v->is_array()) return FieldError(F("hidden"), "must be an array of layer widths");
    if (v->size() > static_cast<std::size_t>(kMaxHiddenLayers)) {
      return FieldError(F("hidden"), "must list at most " + std::to_string(kMaxHiddenLayers) + " layer widths");
    }
    c.hidden.clear();
    for (const auto& w : *v) {
      if (!w.is_number_integer()) return FieldError(F("hidden"), "widths must be integers");
      const auto width = w.get<std::int64_t>();
      if (width < 1 || width > kMaxWidth) {
        return FieldError(F("hidden"), "widths must be in [1, " + std::to_string(kMaxWidth) + "]");
      }
      c.hidden.push_back(static_cast<int>(width));
    }
    return {};
  };
  return f;
}

}  // namespace

const Table<DqnConfig>& DqnConfigFields() {
  static const Table<C> table = {
      HiddenField(),
      Bool("observe_steering", &C::observe_steering, "append the steering angle δ (rad) to the 10 observations"),
      Integer("frame_stack", &C::frame_stack, "frames", In(1, kMaxFrameStack),
              "frames the network sees, oldest first; the net is k·10 (k·11) → hidden → 3"),
      Number("lr", &C::lr, "", InLoOpen(0, 1), "Adam learning rate"),
      Number("adam_beta1", &C::adam_beta1, "", In(0, 0.999999), "Adam first-moment decay"),
      Number("adam_beta2", &C::adam_beta2, "", In(0, 0.999999), "Adam second-moment decay"),
      Number("adam_eps", &C::adam_eps, "", InLoOpen(0, 1), "Adam denominator epsilon"),
      Number("huber_delta", &C::huber_delta, "", InLoOpen(0, 1e6),
             "TD error where the loss turns from quadratic to linear"),
      Number("max_grad_norm", &C::max_grad_norm, "", In(0, 1e9),
             "global gradient L2-norm clip (Stable-Baselines3's default); 0 = off"),
      Number("gamma", &C::gamma, "", In(0, 0.9999), "discount per step"),
      Bool("double_dqn", &C::double_dqn, "double-DQN target (van Hasselt et al. 2016): online argmax, target value"),
      Integer("replay_capacity", &C::replay_capacity, "transitions", In(1, kMaxReplay),
              "uniform replay ring; × `frame_stack` ≤ " + std::to_string(kMaxReplay)),
      Integer("batch_size", &C::batch_size, "transitions", In(1, kMaxBatch), "transitions per update"),
      Integer("learning_starts", &C::learning_starts, "steps", In(0, kMaxSteps),
              "environment steps collected before the first update"),
      Integer("train_every", &C::train_every, "steps", In(1, 1000000), "environment steps between updates"),
      Integer("target_update_every", &C::target_update_every, "steps", In(1, kMaxSteps),
              "environment steps between target-network syncs"),
      Number("tau", &C::tau, "", InLoOpen(0, 1), "sync: target ← τ·online + (1 − τ)·target; 1 = hard copy"),
      Number("epsilon_start", &C::epsilon_start, "", In(0, 1), "ε-greedy: ε at the first step"),
      Number("epsilon_end", &C::epsilon_end, "", In(0, 1), "ε-greedy: ε after the decay"),
      Number("epsilon_fraction", &C::epsilon_fraction, "", InLoOpen(0, 1),
             "fraction of `steps` over which ε falls linearly"),
      Integer("steps", &C::steps, "steps", In(1, kMaxSteps), "environment steps of training"),
      Integer("seed", &C::seed, "", Ge(0), "everything random derives from it (init, exploration, replay, tracks)"),
      Integer("curve_every", &C::curve_every, "updates", In(1, 1000000), "updates per loss / mean-Q / ε curve point"),
      Nested("env", &C::env, [](const sim::EnvConfig& e) { return sim::ToJson(e); },
             [](const nlohmann::json& j, const sim::EnvConfig& base) { return sim::EnvConfigFromJson(j, base); },
             "EnvConfig", "the training environment (errors name `env.<field>`)"),
  };
  return table;
}

std::vector<int> DqnConfig::LayerSizes() const {
  std::vector<int> sizes;
  sizes.push_back(InputShape().Size());
  sizes.insert(sizes.end(), hidden.begin(), hidden.end());
  sizes.push_back(sim::kNumActions);
  return sizes;
}

Status DqnConfig::Validate() const {
  if (hidden.empty() || static_cast<int>(hidden.size()) > kMaxHiddenLayers) {
    return FieldError(F("hidden"), "must list 1 to " + std::to_string(kMaxHiddenLayers) +
                                       " layer widths, got " + std::to_string(hidden.size()));
  }
  for (std::size_t i = 0; i < hidden.size(); ++i) {
    if (hidden[i] < 1 || hidden[i] > kMaxWidth) {
      return FieldError(F("hidden[" + std::to_string(i) + "]"), "must be in [1, " + std::to_string(kMaxWidth) +
                                                                   "], got " + std::to_string(hidden[i]));
    }
  }
  RA_TRY(ValidateFields(DqnConfigFields(), *this, kPrefix));
  // Each stored transition holds two stacks, so memory grows with k: the cap is on
  // transitions × frames, which keeps the worst case of a single-frame config.
  if (static_cast<std::int64_t>(replay_capacity) * frame_stack > kMaxReplay) {
    return FieldError(F("replay_capacity"), "times frame_stack must be at most " + std::to_string(kMaxReplay) +
                                                ", got " + std::to_string(replay_capacity) + " × " +
                                                std::to_string(frame_stack));
  }
  return env.Validate();
}

nlohmann::json ToJson(const DqnConfig& c) { return config::ToJson(DqnConfigFields(), c); }

Result<DqnConfig> DqnConfigFromJson(const nlohmann::json& j, const DqnConfig& base) {
  RA_ASSIGN_OR_RETURN(DqnConfig c, config::FromJson(DqnConfigFields(), j, kPrefix, base));
  RA_TRY(c.Validate());
  return c;
}

}  // namespace ra::dqn
