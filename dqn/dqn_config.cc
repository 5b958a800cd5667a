#include "dqn/dqn_config.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>

#include "common/json_reader.h"
#include "dqn/agent_input.h"
#include "sim/lane_env.h"

namespace ra::dqn {
namespace {

constexpr const char* kPrefix = "dqn";

std::string F(std::string_view name) { return std::string(kPrefix) + "." + std::string(name); }

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

Status InRange(std::string_view name, double v, double lo, double hi, bool lo_open) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  if (ok) return {};
  return FieldError(F(name), std::string("must be in ") + (lo_open ? "(" : "[") + Num(lo) +
                                 ", " + Num(hi) + "], got " + Num(v));
}

Status IntInRange(std::string_view name, std::int64_t v, std::int64_t lo, std::int64_t hi) {
  if (v >= lo && v <= hi) return {};
  return FieldError(F(name), "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                 "], got " + std::to_string(v));
}

constexpr std::array<std::string_view, 24> kKeys = {
    "hidden",          "observe_steering", "frame_stack", "lr",       "adam_beta1",     "adam_beta2",
    "adam_eps",        "huber_delta", "max_grad_norm",  "gamma",
    "double_dqn",      "replay_capacity", "batch_size", "learning_starts",
    "train_every",     "target_update_every", "tau",    "epsilon_start",
    "epsilon_end",     "epsilon_fraction", "steps",     "seed",
    "curve_every",     "env"};

}  // namespace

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
    if (auto s = IntInRange("hidden[" + std::to_string(i) + "]", hidden[i], 1, kMaxWidth); !s) {
      return s;
    }
  }
  Status s;
  auto check = [&](Status t) {
    if (s && !t) s = t;
  };
  check(InRange("lr", lr, 0, 1, true));
  check(InRange("adam_beta1", adam_beta1, 0, 0.999999, false));
  check(InRange("adam_beta2", adam_beta2, 0, 0.999999, false));
  check(InRange("adam_eps", adam_eps, 0, 1, true));
  check(InRange("huber_delta", huber_delta, 0, 1e6, true));
  check(InRange("max_grad_norm", max_grad_norm, 0, 1e9, false));
  check(InRange("gamma", gamma, 0, 0.9999, false));
  check(IntInRange("frame_stack", frame_stack, 1, kMaxFrameStack));
  check(IntInRange("replay_capacity", replay_capacity, 1, kMaxReplay));
  // Each stored transition holds two stacks, so memory grows with k: the cap is on
  // transitions × frames, which keeps the worst case of a single-frame config.
  if (s && static_cast<std::int64_t>(replay_capacity) * frame_stack > kMaxReplay) {
    s = FieldError(F("replay_capacity"), "times frame_stack must be at most " +
                                             std::to_string(kMaxReplay) + ", got " +
                                             std::to_string(replay_capacity) + " × " +
                                             std::to_string(frame_stack));
  }
  check(IntInRange("batch_size", batch_size, 1, kMaxBatch));
  check(IntInRange("learning_starts", learning_starts, 0, kMaxSteps));
  check(IntInRange("train_every", train_every, 1, 1000000));
  check(IntInRange("target_update_every", target_update_every, 1, kMaxSteps));
  check(InRange("tau", tau, 0, 1, true));
  check(InRange("epsilon_start", epsilon_start, 0, 1, false));
  check(InRange("epsilon_end", epsilon_end, 0, 1, false));
  check(InRange("epsilon_fraction", epsilon_fraction, 0, 1, true));
  check(IntInRange("steps", steps, 1, kMaxSteps));
  check(IntInRange("curve_every", curve_every, 1, 1000000));
  if (!s) return s;
  if (auto e = env.Validate(); !e) return e;
  return {};
}

nlohmann::json ToJson(const DqnConfig& c) {
  return {{"hidden", c.hidden},
          {"lr", c.lr},
          {"adam_beta1", c.adam_beta1},
          {"adam_beta2", c.adam_beta2},
          {"adam_eps", c.adam_eps},
          {"huber_delta", c.huber_delta},
          {"max_grad_norm", c.max_grad_norm},
          {"gamma", c.gamma},
          {"double_dqn", c.double_dqn},
          {"observe_steering", c.observe_steering},
          {"frame_stack", c.frame_stack},
          {"replay_capacity", c.replay_capacity},
          {"batch_size", c.batch_size},
          {"learning_starts", c.learning_starts},
          {"train_every", c.train_every},
          {"target_update_every", c.target_update_every},
          {"tau", c.tau},
          {"epsilon_start", c.epsilon_start},
          {"epsilon_end", c.epsilon_end},
          {"epsilon_fraction", c.epsilon_fraction},
          {"steps", c.steps},
          {"seed", c.seed},
          {"curve_every", c.curve_every},
          {"env", sim::ToJson(c.env)}};
}

Result<DqnConfig> DqnConfigFromJson(const nlohmann::json& j, const DqnConfig& base) {
  if (!j.is_object()) return FieldError(kPrefix, "must be an object");
  // The reader handles scalars; "hidden" (array) and "env" (object) are read by hand, so
  // unknown keys are checked here against the full list.
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (std::find(kKeys.begin(), kKeys.end(), std::string_view(it.key())) == kKeys.end()) {
      return FieldError(F(it.key()), "unknown key");
    }
  }
  DqnConfig c = base;
  if (auto it = j.find("hidden"); it != j.end()) {
    if (!it->is_array()) return FieldError(F("hidden"), "must be an array of layer widths");
    if (it->size() > static_cast<std::size_t>(kMaxHiddenLayers)) {
      return FieldError(F("hidden"), "must list at most " + std::to_string(kMaxHiddenLayers) +
                                         " layer widths");
    }
    c.hidden.clear();
    for (const auto& w : *it) {
      if (!w.is_number_integer()) return FieldError(F("hidden"), "widths must be integers");
      const auto width = w.get<std::int64_t>();
      if (width < 1 || width > kMaxWidth) {
        return FieldError(F("hidden"), "widths must be in [1, " + std::to_string(kMaxWidth) + "]");
      }
      c.hidden.push_back(static_cast<int>(width));
    }
  }
  if (auto it = j.find("env"); it != j.end()) {
    RA_ASSIGN_OR_RETURN(auto env, sim::EnvConfigFromJson(*it, c.env));
    c.env = env;
  }
  JsonReader r(j, kPrefix);
  Status s;
  auto num = [&](const char* key, double& out) {
    if (s) s = r.Number(key, out);
  };
  auto integer = [&](const char* key, int& out) {
    if (s) s = r.Integer(key, out);
  };
  num("lr", c.lr);
  num("adam_beta1", c.adam_beta1);
  num("adam_beta2", c.adam_beta2);
  num("adam_eps", c.adam_eps);
  num("huber_delta", c.huber_delta);
  num("max_grad_norm", c.max_grad_norm);
  num("gamma", c.gamma);
  if (s) s = r.Bool("double_dqn", c.double_dqn);
  if (s) s = r.Bool("observe_steering", c.observe_steering);
  integer("frame_stack", c.frame_stack);
  integer("replay_capacity", c.replay_capacity);
  integer("batch_size", c.batch_size);
  integer("learning_starts", c.learning_starts);
  integer("train_every", c.train_every);
  integer("target_update_every", c.target_update_every);
  num("tau", c.tau);
  num("epsilon_start", c.epsilon_start);
  num("epsilon_end", c.epsilon_end);
  num("epsilon_fraction", c.epsilon_fraction);
  if (s) s = r.Integer("steps", c.steps);
  if (s) s = r.Unsigned("seed", c.seed);
  integer("curve_every", c.curve_every);
  RA_TRY(s);
  RA_TRY(c.Validate());
  return c;
}

}  // namespace ra::dqn
