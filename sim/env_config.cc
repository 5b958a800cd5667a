#include "sim/env_config.h"

#include <cmath>

#include <fmt/format.h>

#include "common/json_reader.h"

namespace ra::sim {
namespace {

constexpr const char* kPrefix = "env";

std::string F(const char* name) { return std::string(kPrefix) + "." + name; }

Status Positive(const char* name, double v) {
  if (!std::isfinite(v)) return FieldError(F(name), "must be a finite number");
  if (v <= 0) return FieldError(F(name), "must be > 0, got " + std::to_string(v));
  return {};
}

Status NonNegative(const char* name, double v) {
  if (!std::isfinite(v)) return FieldError(F(name), "must be a finite number");
  if (v < 0) return FieldError(F(name), "must be >= 0, got " + std::to_string(v));
  return {};
}

}  // namespace

Status EnvConfig::Validate() const {
  for (auto [name, v] : {std::pair{"speed", speed}, {"lf", lf}, {"lr", lr}, {"dt", dt},
                         {"delta_max", delta_max}, {"steer_step", steer_step},
                         {"lane_half_width", lane_half_width}, {"lookahead", lookahead},
                         {"kappa_max", kappa_max}, {"segment_min", segment_min},
                         {"segment_max", segment_max}, {"ramp", ramp},
                         {"heading_limit", heading_limit}, {"sample_spacing", sample_spacing}}) {
    if (auto s = Positive(name, v); !s) return s;
  }
  for (auto [name, v] : {std::pair{"straight_prob", straight_prob},
                         {"start_offset_max", start_offset_max},
                         {"start_heading_max", start_heading_max}}) {
    if (auto s = NonNegative(name, v); !s) return s;
  }
  if (max_steps < 1 || max_steps > kMaxStepsCap) {
    return FieldError(F("max_steps"), "must be in [1, " + std::to_string(kMaxStepsCap) +
                                          "], got " + std::to_string(max_steps));
  }
  if (speed > 100) return FieldError(F("speed"), "must be <= 100 m/s");
  if (delta_max >= 1.5) return FieldError(F("delta_max"), "must be < 1.5 rad");
  if (straight_prob > 1) return FieldError(F("straight_prob"), "must be in [0, 1]");
  if (segment_max < segment_min) {
    return FieldError(F("segment_max"), "must be >= env.segment_min");
  }
  if (heading_limit > 1.4) return FieldError(F("heading_limit"), "must be <= 1.4 rad");
  if (sample_spacing > 5) return FieldError(F("sample_spacing"), "must be <= 5 m");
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

nlohmann::json ToJson(const EnvConfig& c) {
  return {{"speed", c.speed},
          {"lf", c.lf},
          {"lr", c.lr},
          {"dt", c.dt},
          {"delta_max", c.delta_max},
          {"steer_step", c.steer_step},
          {"lane_half_width", c.lane_half_width},
          {"max_steps", c.max_steps},
          {"lookahead", c.lookahead},
          {"kappa_max", c.kappa_max},
          {"segment_min", c.segment_min},
          {"segment_max", c.segment_max},
          {"ramp", c.ramp},
          {"straight_prob", c.straight_prob},
          {"heading_limit", c.heading_limit},
          {"sample_spacing", c.sample_spacing},
          {"start_offset_max", c.start_offset_max},
          {"start_heading_max", c.start_heading_max}};
}

Result<EnvConfig> EnvConfigFromJson(const nlohmann::json& j, const EnvConfig& base) {
  EnvConfig c = base;
  JsonReader r(j, kPrefix);
  Status s;
  auto read = [&](const char* key, double& out) {
    if (s) s = r.Number(key, out);
  };
  read("speed", c.speed);
  read("lf", c.lf);
  read("lr", c.lr);
  read("dt", c.dt);
  read("delta_max", c.delta_max);
  read("steer_step", c.steer_step);
  read("lane_half_width", c.lane_half_width);
  if (s) s = r.Integer("max_steps", c.max_steps);
  read("lookahead", c.lookahead);
  read("kappa_max", c.kappa_max);
  read("segment_min", c.segment_min);
  read("segment_max", c.segment_max);
  read("ramp", c.ramp);
  read("straight_prob", c.straight_prob);
  read("heading_limit", c.heading_limit);
  read("sample_spacing", c.sample_spacing);
  read("start_offset_max", c.start_offset_max);
  read("start_heading_max", c.start_heading_max);
  RA_TRY(s);
  RA_TRY(r.RejectUnknown());
  RA_TRY(c.Validate());
  return c;
}

}  // namespace ra::sim
