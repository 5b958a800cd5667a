#include "sim/env_config.h"

#include <cmath>

#include <fmt/format.h>

namespace ra::sim {
namespace {

constexpr const char* kPrefix = "env";

std::string F(const char* name) { return std::string(kPrefix) + "." + name; }

using namespace ra::config;
using C = EnvConfig;

}  // namespace

const Table<EnvConfig>& EnvConfigFields() {
  static const Table<C> table = {
      Number("speed", &C::speed, "m/s", InLoOpen(0, 100), "constant longitudinal speed v"),
      Number("lf", &C::lf, "m", Gt(0), "centre of mass to front axle"),
      Number("lr", &C::lr, "m", Gt(0), "centre of mass to rear axle"),
      Number("dt", &C::dt, "s", Gt(0), "control and integration step"),
      Number("delta_max", &C::delta_max, "rad", InOpen(0, 1.5), "steering clamp \\|δ\\| ≤ delta_max"),
      Number("steer_step", &C::steer_step, "rad", Gt(0), "magnitude of the ± steering increment per action"),
      Number("lane_half_width", &C::lane_half_width, "m", Gt(0), "w: the largest allowed \\|d\\| of the centre of mass"),
      Integer("max_steps", &C::max_steps, "steps", In(1, kMaxStepsCap), "truncation limit"),
      Number("lookahead", &C::lookahead, "m", Gt(0), "spacing Δ_look of the 8 lookahead points"),
      Number("kappa_max", &C::kappa_max, "1/m", Gt(0), "largest \\|curvature\\| of a segment (1/30)"),
      Number("segment_min", &C::segment_min, "m", Gt(0), "shortest constant-curvature segment"),
      Number("segment_max", &C::segment_max, "m", Gt(0), "longest constant-curvature segment, ≥ `segment_min`"),
      Number("ramp", &C::ramp, "m", Gt(0), "clothoid length for a curvature change of `kappa_max`"),
      Number("straight_prob", &C::straight_prob, "", In(0, 1), "probability that a segment is straight"),
      Number("heading_limit", &C::heading_limit, "rad", InLoOpen(0, 1.4),
             "\\|track heading\\| beyond which the generator turns back (≈ 60°)"),
      Number("sample_spacing", &C::sample_spacing, "m", InLoOpen(0, 5), "centerline sample spacing"),
      Number("start_offset_max", &C::start_offset_max, "m", Ge(0),
             "\\|d₀\\| bound of the seeded start, < `lane_half_width`"),
      Number("start_heading_max", &C::start_heading_max, "rad", Ge(0), "\\|ψ₀\\| bound of the seeded start"),
  };
  return table;
}

Status EnvConfig::Validate() const {
  RA_TRY(ValidateFields(EnvConfigFields(), *this, kPrefix));
  if (segment_max < segment_min) {
    return FieldError(F("segment_max"), "must be >= env.segment_min");
  }
  if (start_offset_max >= lane_half_width) {
    return FieldError(F("start_offset_max"), "must be < env.lane_half_width");
  }
  // The track must stay a manageable array: the longest episode's distance in samples.
  if (const double points = TrackSamples(); points > 2.0e7) {
    const double length = TrackLength();
    // Name the field that is out of line: a sub-centimetre spacing (the service's floor
    // is 0.01 m) rather than the episode length that merely multiplies it.
    const char* culprit = sample_spacing < 0.01 ? "sample_spacing" : "max_steps";
    return FieldError(F(culprit), fmt::format("a track of {:.3g} m (speed*dt*max_steps, the lookahead, 20 m) sampled "
                                              "every {:g} m needs {:.3g} points, over the limit of 2e7; raise "
                                              "env.sample_spacing or lower env.max_steps or env.speed",
                                              length, sample_spacing, points));
  }
  return {};
}

nlohmann::json ToJson(const EnvConfig& c) { return config::ToJson(EnvConfigFields(), c); }

Result<EnvConfig> EnvConfigFromJson(const nlohmann::json& j, const EnvConfig& base) {
  RA_ASSIGN_OR_RETURN(EnvConfig c, config::FromJson(EnvConfigFields(), j, kPrefix, base));
  RA_TRY(c.Validate());
  return c;
}

}  // namespace ra::sim
