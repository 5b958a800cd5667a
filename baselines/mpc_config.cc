#include "baselines/mpc_config.h"

#include <string>
#include <utility>

namespace ra::baselines {
namespace {

constexpr std::pair<MpcMode, std::string_view> kModes[] = {{MpcMode::kFull, "full"}, {MpcMode::kReceding, "receding"}};
constexpr std::pair<MpcObjective, std::string_view> kObjectives[] = {{MpcObjective::kTracking, "tracking"},
                                                                     {MpcObjective::kReward, "reward"}};

using namespace ra::config;
using C = MpcConfig;

}  // namespace

const Table<MpcConfig>& MpcConfigFields() {
  static const Table<C> table = {
      Enum("mode", &C::mode, kModes, "`full`: one NLP over the whole episode; `receding`: a horizon-H NLP every step"),
      Integer("horizon", &C::horizon, "steps", In(1, kMaxHorizon), "H (receding only)"),
      Enum("objective", &C::objective, kObjectives,
           "`tracking`: minimise Σ w_d d² + w_ψ ψ²; `reward`: maximise the first reward (smoothed)"),
      Number("w_d", &C::w_d, "1/m²", In(0, 1e6), "tracking weight on d²"),
      Number("w_psi", &C::w_psi, "1/rad²", In(0, 1e6), "tracking weight on ψ²"),
      Number("w_ddelta", &C::w_ddelta, "1/rad²", In(0, 1e6), "weight on Δδ² (both objectives)"),
      Number("reward_scale", &C::reward_scale, "", In(1e-6, 1e6), "reward objective: minimise −scale·Σ r"),
      Number("smooth_epsilon", &C::smooth_epsilon, "", In(1e-9, 1.0),
             "smoothing of abs/min/max/clamp/sign (reward objective)"),
      Number("lane_margin", &C::lane_margin, "m", In(0, 1.0), "kept from the lane edge by the NLP"),
      Bool("quantize", &C::quantize, "receding: drive the nearest discrete action"),
      Integer("max_iterations", &C::max_iterations, "", In(1, kMaxMpcIterations), "Ipopt max_iter per NLP"),
      Number("time_limit_s", &C::time_limit_s, "s", In(1e-3, kMaxMpcTimeLimit), "per NLP, CPU and wall clock"),
      Number("tolerance", &C::tolerance, "", In(1e-12, 1e-2), "Ipopt tol"),
      Bool("exact_hessian", &C::exact_hessian, "false: L-BFGS (Ipopt limited-memory)"),
      Integer("anchor_rounds", &C::anchor_rounds, "", In(0, 10),
              "re-solves after re-anchoring the lane model (full)"),
      Number("anchor_tolerance", &C::anchor_tolerance, "m", In(0.1, 10.0),
             "a node may drift this far from its anchor before a re-solve"),
  };
  return table;
}

std::string_view MpcModeName(MpcMode m) { return NameOf(kModes, m); }
std::string_view MpcObjectiveName(MpcObjective o) { return NameOf(kObjectives, o); }

Status MpcConfig::Validate() const {
  RA_TRY(ValidateFields(MpcConfigFields(), *this, "mpc"));
  if (objective == MpcObjective::kTracking && w_d + w_psi + w_ddelta <= 0) {
    return FieldError("mpc.w_d", "tracking needs at least one positive weight");
  }
  return {};
}

nlohmann::json ToJson(const MpcConfig& c) { return config::ToJson(MpcConfigFields(), c); }

Result<MpcConfig> MpcConfigFromJson(const nlohmann::json& j, const MpcConfig& base) {
  RA_ASSIGN_OR_RETURN(MpcConfig c, config::FromJson(MpcConfigFields(), j, "mpc", base));
  RA_TRY(c.Validate());
  return c;
}

}  // namespace ra::baselines
