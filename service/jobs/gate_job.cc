// `gate` jobs: the CI gate (gate/gate.h) of a candidate reward against a baseline, each a
// stored reward id or an inline spec. The verdict is in the result (and at
// GET /v1/jobs/{id}/verdict); junit.xml is an artifact for CI test reporters. Configs are
// normalised like every kind's, so gating an unchanged pair again is a cache hit. With
// "learnability": true the ranking's rows carry the learnability axis, as a rank job's do.
#include <memory>

#include "gate/gate.h"
#include "gate/junit.h"
#include "common/error.h"
#include "service/jobs/job_kind.h"
#include "service/jobs/job_work.h"
#include "service/jobs/learnability_axis.h"
#include "service/jobs/reward_check.h"

namespace ra::service {
namespace {

// The gate's own keys: the request without the generic ones and "learnability".
nlohmann::json GateKeys(const nlohmann::json& request) {
  nlohmann::json j = WithoutGenericKeys(request);
  j.erase("learnability");
  return j;
}

class GateKind final : public JobKind {
 public:
  std::string_view Name() const override { return "gate"; }
  int MinRewards() const override { return 2; }
  int MaxRewards() const override { return 2; }
  std::vector<std::string> RewardRoles() const override { return {"candidate", "baseline"}; }

  Result<nlohmann::json> Normalize(const nlohmann::json& request, const JobLimits&) const override {
    RA_ASSIGN_OR_RETURN(const bool learn, ReadLearnabilityFlag(request));
    RA_ASSIGN_OR_RETURN(auto config, gate::GateConfigFromJson(GateKeys(request)));
    // The shared caps (fields, total work, the environment's sense) are AdmitWork's, on
    // DeclareWork below. The MPC bound solves one NLP per track: the mpc kind's cap applies.
    if (config.rules.min_mpc_fraction) {
      RA_TRY(CapAt(config.rank.tracks, kMaxMpcGateTracks, "tracks.count"));
    }
    nlohmann::json normalised = gate::ToJson(config);
    // Only when true, so the configs (and cache keys) of existing gate jobs are unchanged.
    if (learn) normalised["learnability"] = true;
    return normalised;
  }

  // The candidate and the baseline ranked together under the gate's rank config (and
  // their learnability measured when asked).
  Status DeclareWork(const nlohmann::json& config, JobWork& work) const override {
    RA_ASSIGN_OR_RETURN(auto gate, gate::GateConfigFromJson(GateKeys(config)));
    RA_ASSIGN_OR_RETURN(const bool learn, ReadLearnabilityFlag(config));
    work.rankings.push_back({gate.rank, 2, 1, "", learn});
    return {};
  }

  Result<JobOutput> Run(const JobContext& ctx) const override {
    RA_ASSIGN_OR_RETURN(auto config, gate::GateConfigFromJson(GateKeys(ctx.config)));
    config.rank.threads = ctx.threads;
    const auto& rewards = ctx.config.at("rewards");
    gate::GateSide sides[2];
    for (std::size_t i = 0; i < 2; ++i) {
      RA_ASSIGN_OR_RETURN(auto compiled, CompileEntry(rewards.at(i)));
      sides[i] = {rewards.at(i).at("name").get<std::string>(), compiled};
    }
    RA_ASSIGN_OR_RETURN(auto report, gate::RunGate(sides[0], sides[1], config, ctx.control));
    JobOutput out;
    out.result = gate::ToJson(report);
    out.sim_steps = report.sim_steps;
    RA_ASSIGN_OR_RETURN(const bool learn, ReadLearnabilityFlag(ctx.config));
    if (learn && report.ranked != nullptr && !ctx.control.Cancelled()) {
      // The ranking's rows are named by role; so are the candidates measured.
      RA_ASSIGN_OR_RETURN(auto axis, LearnabilityAxis(*report.ranked, {{"candidate", sides[0].reward},
                                                                       {"baseline", sides[1].reward}},
                                                      ctx.control.cancel));
      for (const char* key : {"ranking", "predicted_learner_order", "learner_order_rule", "learnability_config"}) {
        out.result[key] = axis.at(key);
      }
      out.sim_steps += axis.at("sim_steps").get<std::int64_t>();
    }
    out.artifacts.push_back({"junit.xml", "report", "application/xml",
                             gate::JUnitXml(report.verdict, {report.candidate, report.baseline, report.wall_s}),
                             ""});
    return out;
  }

 private:
  static constexpr int kMaxMpcGateTracks = 100;
};

}  // namespace

void RegisterGateKind(JobKindRegistry& registry) { registry.Add(std::make_shared<GateKind>()); }

}  // namespace ra::service
