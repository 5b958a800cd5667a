// `tune` jobs: search a spec's ranged parameters for the values that maximise the MCTS
// ranking metric on a small fixed seed set (docs/references.md, baselines/tune.h).
// Config: {rewards:[1], tune:{budget, algorithm: "bobyqa"|"direct-l"}, env, mcts, tracks}
// (tracks default to 5 from seed 1000000). Artifacts: the trace (JSON) and the spec
// rewritten with the best values.

#include <memory>

#include "baselines/tune.h"
#include "common/json_reader.h"
#include "service/wire/json_text.h"
#include "service/jobs/job_kind.h"
#include "service/jobs/job_work.h"
#include "service/jobs/work_caps.h"

namespace ra::service {
namespace {

Result<baselines::TuneConfig> ReadConfig(const nlohmann::json& config) {
  baselines::TuneConfig c;
  nlohmann::json rank = WithoutGenericKeys(config);
  rank.erase("tune");
  RA_ASSIGN_OR_RETURN(auto r, mcts::RankConfigFromJson(rank, baselines::TuneConfig::DefaultRank()));
  c.rank = r;
  if (config.contains("tune")) {
    JsonReader t(config["tune"], "tune");
    std::string algorithm(solvers::BoxAlgorithmName(c.algorithm));
    Status s = t.Integer("budget", c.budget);
    if (s) s = t.String("algorithm", algorithm);
    if (s) s = t.RejectUnknown();
    RA_TRY(s);
    auto a = solvers::BoxAlgorithmFromName(algorithm);
    if (!a) return FieldError("tune.algorithm", "must be one of bobyqa, direct-l");
    c.algorithm = *a;
  }
  RA_TRY(c.Validate());
  return c;
}

class TuneKind final : public JobKind {
 public:
  std::string_view Name() const override { return "tune"; }

  Result<nlohmann::json> Normalize(const nlohmann::json& request, const JobLimits& limits) const override {
    RA_ASSIGN_OR_RETURN(auto c, ReadConfig(request));
    RA_TRY(CapAt(c.budget, limits.max_tune_evaluations, "tune.budget"));
    nlohmann::json out = mcts::ToJson(c.rank);
    out["tune"] = {{"budget", c.budget}, {"algorithm", std::string(solvers::BoxAlgorithmName(c.algorithm))}};
    return out;
  }

  // `budget` rankings of the one reward, each under the rank config.
  Status DeclareWork(const nlohmann::json& config, JobWork& work) const override {
    RA_ASSIGN_OR_RETURN(auto c, ReadConfig(config));
    work.rankings.push_back({c.rank, 1, static_cast<double>(c.budget), "tune.budget", false});
    return {};
  }

  Result<JobOutput> Run(const JobContext& ctx) const override {
    RA_ASSIGN_OR_RETURN(auto c, ReadConfig(ctx.config));
    c.rank.threads = ctx.threads;
    const nlohmann::json& entry = ctx.config.at("rewards").at(0);
    std::string source = entry.at("source").get<std::string>();
    reward::ParamOverrides overrides;
    const nlohmann::json params = entry.value("params", nlohmann::json::object());
    for (const auto& [k, v] : params.items()) overrides[k] = v.get<double>();
    if (!overrides.empty()) {  // the given overrides are the search's starting point
      RA_ASSIGN_OR_RETURN(auto rewritten, baselines::RewriteParams(source, overrides));
      source = std::move(rewritten);
    }
    RA_ASSIGN_OR_RETURN(auto result, baselines::Tune(source, c, ctx.control));
    JobOutput out;
    out.result = baselines::ToJson(result);
    out.artifacts.push_back({"tune.json", "report", "application/json", DumpJson(out.result), ""});
    out.artifacts.push_back({"tuned.rwd", "report", "text/plain; charset=utf-8", result.rewritten_source, ""});
    return out;
  }
};

}  // namespace

void RegisterTuneKind(JobKindRegistry& registry) { registry.Add(std::make_shared<TuneKind>()); }

}  // namespace ra::service

