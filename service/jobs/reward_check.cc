#include "service/jobs/reward_check.h"

#include <cmath>

#include "reward/audit.h"
#include "reward/limits.h"
#include "reward/step_vars.h"
#include "sim/audit_box.h"

namespace ra::service {
namespace {

std::string Prefixed(std::string_view prefix, std::string_view field) {
  if (prefix.empty()) return std::string(field);
  return std::string(prefix) + "." + std::string(field);
}

nlohmann::json Bound(double x) {
  if (!std::isfinite(x)) return nullptr;  // JSON has no infinity: null = unbounded
  return x;
}

nlohmann::json IntervalJson(const reward::Interval& i) { return nlohmann::json::array({Bound(i.lo), Bound(i.hi)}); }

nlohmann::json VariableNames(reward::VarMask mask) {
  nlohmann::json out = nlohmann::json::array();
  for (int i = 0; i < reward::kNumVars; ++i) {
    if (mask & reward::VarBit(static_cast<reward::Var>(i))) {
      out.push_back(std::string(reward::kVarNames[static_cast<std::size_t>(i)]));
    }
  }
  return out;
}

Result<reward::ParamOverrides> ReadOverrides(const nlohmann::json* params, std::string_view field) {
  reward::ParamOverrides out;
  if (params == nullptr || params->is_null()) return out;
  if (!params->is_object()) {
    return FieldError(Prefixed(field, "params"), "must be an object of parameter name to number");
  }
  for (const auto& [name, value] : params->items()) {
    if (!value.is_number() || !std::isfinite(value.get<double>())) {
      return FieldError(Prefixed(field, "params." + name), "must be a finite number");
    }
    out[name] = value.get<double>();
  }
  return out;
}

nlohmann::json Describe(const reward::CompiledReward& r, const reward::AuditReport& a) {
  nlohmann::json params = nlohmann::json::array();
  for (const auto& p : r.Params()) {
    nlohmann::json j = {{"name", p.name}, {"value", p.value}, {"line", p.span.line}, {"col", p.span.col}};
    if (p.has_range) j["range"] = nlohmann::json::array({Bound(p.lo), Bound(p.hi)});
    params.push_back(std::move(j));
  }
  nlohmann::json warnings = nlohmann::json::array();
  for (const auto& w : a.warnings) {
    warnings.push_back({{"code", w.code}, {"message", w.message}, {"line", w.span.line}, {"col", w.span.col}});
  }
  return {{"params", std::move(params)},
          {"variables", VariableNames(r.UsedVariables())},
          {"nodes", r.NodeCount()},
          {"instructions", r.InstructionCount()},
          {"audit",
           {{"range", IntervalJson(a.range)},
            {"in_lane", IntervalJson(a.in_lane)},
            {"off_track", IntervalJson(a.off_track)},
            {"depends_on", VariableNames(a.depends_on)},
            {"in_lane_depends_on", VariableNames(a.in_lane_depends_on)},
            {"warnings", std::move(warnings)}}}};
}

}  // namespace

Result<CheckedReward> CheckReward(std::string_view source, const nlohmann::json* params,
                                  const sim::EnvConfig& env, std::string_view field) {
  RA_ASSIGN_OR_RETURN(auto overrides, ReadOverrides(params, field));
  auto compiled = reward::Compile(source, overrides);
  if (!compiled) {
    Error e = compiled.error();
    if (e.kind == ErrorKind::kInvalidArgument && !e.field.empty()) {
      e.field = Prefixed(field, "params." + e.field);  // a bad override: 422 naming it
      e.code = "invalid_param";
      return std::unexpected(std::move(e));
    }
    // Any problem with the text (syntax, types, limits) is a DSL error with its position.
    return std::unexpected(Error{ErrorKind::kParse, "dsl_error", e.message, e.span,
                                 Prefixed(field, "source")});
  }
  auto shared = std::make_shared<const reward::CompiledReward>(std::move(*compiled));
  RA_ASSIGN_OR_RETURN(auto audit, reward::Audit(*shared, sim::AuditBoxFor(env)));
  CheckedReward out;
  out.compiled = shared;
  out.params = nlohmann::json::object();
  for (const auto& [name, value] : overrides) out.params[name] = value;
  out.description = Describe(*shared, audit);
  return out;
}

Result<std::shared_ptr<const reward::CompiledReward>> CompileEntry(const nlohmann::json& entry) {
  if (!entry.is_object() || !entry.contains("source") || !entry["source"].is_string()) {
    return MakeError(ErrorKind::kInternal, "bad_entry", "stored reward entry has no source");
  }
  const nlohmann::json* params = entry.contains("params") ? &entry["params"] : nullptr;
  RA_ASSIGN_OR_RETURN(auto overrides, ReadOverrides(params, ""));
  RA_ASSIGN_OR_RETURN(auto compiled, reward::Compile(entry["source"].get<std::string>(), overrides));
  return std::make_shared<const reward::CompiledReward>(std::move(compiled));
}

Result<std::shared_ptr<const reward::CompiledReward>> CompileNamedEntry(const nlohmann::json& config,
                                                                        const std::string& name) {
  for (const auto& entry : config.at("rewards")) {
    if (entry.at("name").get<std::string>() == name) return CompileEntry(entry);
  }
  return MakeError(ErrorKind::kInternal, "bad_task", "the job has no reward named '" + name + "'");
}

}  // namespace ra::service
