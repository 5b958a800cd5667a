#include "baselines/mpc_config.h"

#include <cmath>
#include <string>

#include "common/json_reader.h"

namespace ra::baselines {
namespace {

std::string F(const char* name) { return std::string("mpc.") + name; }

Status InRange(const char* name, double v, double lo, double hi) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    return FieldError(F(name), "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                   "], got " + std::to_string(v));
  }
  return {};
}

}  // namespace

std::string_view MpcModeName(MpcMode m) { return m == MpcMode::kFull ? "full" : "receding"; }
std::string_view MpcObjectiveName(MpcObjective o) {
  return o == MpcObjective::kTracking ? "tracking" : "reward";
}

Status MpcConfig::Validate() const {
  if (auto s = InRange("horizon", horizon, 1, kMaxHorizon); !s) return s;
  for (auto [name, v] : {std::pair{"w_d", w_d}, {"w_psi", w_psi}, {"w_ddelta", w_ddelta}}) {
    if (auto s = InRange(name, v, 0, 1e6); !s) return s;
  }
  if (objective == MpcObjective::kTracking && w_d + w_psi + w_ddelta <= 0) {
    return FieldError(F("w_d"), "tracking needs at least one positive weight");
  }
  if (auto s = InRange("reward_scale", reward_scale, 1e-6, 1e6); !s) return s;
  if (auto s = InRange("smooth_epsilon", smooth_epsilon, 1e-9, 1.0); !s) return s;
  if (auto s = InRange("lane_margin", lane_margin, 0, 1.0); !s) return s;
  if (auto s = InRange("max_iterations", max_iterations, 1, kMaxMpcIterations); !s) return s;
  if (auto s = InRange("time_limit_s", time_limit_s, 1e-3, kMaxMpcTimeLimit); !s) return s;
  if (auto s = InRange("tolerance", tolerance, 1e-12, 1e-2); !s) return s;
  if (auto s = InRange("anchor_rounds", anchor_rounds, 0, 10); !s) return s;
  if (auto s = InRange("anchor_tolerance", anchor_tolerance, 0.1, 10.0); !s) return s;
  return {};
}

nlohmann::json ToJson(const MpcConfig& c) {
  return {{"mode", MpcModeName(c.mode)},
          {"horizon", c.horizon},
          {"objective", MpcObjectiveName(c.objective)},
          {"w_d", c.w_d},
          {"w_psi", c.w_psi},
          {"w_ddelta", c.w_ddelta},
          {"reward_scale", c.reward_scale},
          {"smooth_epsilon", c.smooth_epsilon},
          {"lane_margin", c.lane_margin},
          {"quantize", c.quantize},
          {"max_iterations", c.max_iterations},
          {"time_limit_s", c.time_limit_s},
          {"tolerance", c.tolerance},
          {"exact_hessian", c.exact_hessian},
          {"anchor_rounds", c.anchor_rounds},
          {"anchor_tolerance", c.anchor_tolerance}};
}

Result<MpcConfig> MpcConfigFromJson(const nlohmann::json& j, const MpcConfig& base) {
  MpcConfig c = base;
  JsonReader r(j, "mpc");
  std::string mode(MpcModeName(c.mode)), objective(MpcObjectiveName(c.objective));
  Status s = r.String("mode", mode);
  if (s) s = r.Integer("horizon", c.horizon);
  if (s) s = r.String("objective", objective);
  if (s) s = r.Number("w_d", c.w_d);
  if (s) s = r.Number("w_psi", c.w_psi);
  if (s) s = r.Number("w_ddelta", c.w_ddelta);
  if (s) s = r.Number("reward_scale", c.reward_scale);
  if (s) s = r.Number("smooth_epsilon", c.smooth_epsilon);
  if (s) s = r.Number("lane_margin", c.lane_margin);
  if (s) s = r.Bool("quantize", c.quantize);
  if (s) s = r.Integer("max_iterations", c.max_iterations);
  if (s) s = r.Number("time_limit_s", c.time_limit_s);
  if (s) s = r.Number("tolerance", c.tolerance);
  if (s) s = r.Bool("exact_hessian", c.exact_hessian);
  if (s) s = r.Integer("anchor_rounds", c.anchor_rounds);
  if (s) s = r.Number("anchor_tolerance", c.anchor_tolerance);
  if (s) s = r.RejectUnknown();
  RA_TRY(s);
  if (mode == "full") {
    c.mode = MpcMode::kFull;
  } else if (mode == "receding") {
    c.mode = MpcMode::kReceding;
  } else {
    return FieldError(F("mode"), "must be \"full\" or \"receding\", got \"" + mode + "\"");
  }
  if (objective == "tracking") {
    c.objective = MpcObjective::kTracking;
  } else if (objective == "reward") {
    c.objective = MpcObjective::kReward;
  } else {
    return FieldError(F("objective"),
                      "must be \"tracking\" or \"reward\", got \"" + objective + "\"");
  }
  RA_TRY(c.Validate());
  return c;
}

}  // namespace ra::baselines
