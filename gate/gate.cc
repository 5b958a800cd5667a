#include "gate/gate.h"

#include <chrono>
#include <cmath>

#include "analysis/bank.h"
#include "analysis/equivalence.h"
#include "baselines/mpc_reference.h"
#include "reward/audit.h"
#include "sim/audit_box.h"

namespace ra::gate {
namespace {

using Clock = std::chrono::steady_clock;

// Rank-row names: roles, not spec names, so a spec gated against itself (same name)
// still ranks as two candidates.
constexpr const char* kCandidate = "candidate";
constexpr const char* kBaseline = "baseline";

const sim::PolicyStats* Row(const mcts::RankReport& report, const std::string& name) {
  for (const auto& row : report.ranking) {
    if (row.stats.name == name) return &row.stats;
  }
  return nullptr;
}

// A share of the work's progress: [offset, offset + scale] of the caller's bar.
RunControl Scaled(const RunControl& control, double offset, double scale) {
  RunControl out;
  out.cancel = control.cancel;
  if (control.on_progress) {
    out.on_progress = [&control, offset, scale](double f) { control.Progress(offset + scale * f); };
  }
  return out;
}

// Per track, the candidate's return over the MPC reference return R* of its reward (the
// exact program scores both; tracks without a positive R* are left out: no ratio there).
Result<std::vector<double>> MpcFractions(const GateSide& candidate, const GateConfig& config,
                                         const sim::PolicyStats& stats, const RunControl& control) {
  baselines::ReferenceOptions options;
  reward::ParamOverrides overrides;
  for (const auto& p : candidate.reward->Params()) overrides[p.name] = p.value;
  RA_ASSIGN_OR_RETURN(auto smoothed, reward::Compile(candidate.reward->Source(), overrides,
                                  reward::CompileOptions{options.config.smooth_epsilon}));
  const std::vector<baselines::ReferenceCandidate> refs = {
      {kCandidate, std::make_shared<const reward::CompiledReward>(std::move(smoothed))}};
  const mcts::RankConfig& rc = config.rank;
  RA_ASSIGN_OR_RETURN(auto reference, baselines::SolveReference(rc.env, rc.seed0, rc.tracks, refs, options, control));
  std::vector<double> out;
  for (std::size_t i = 0; i < reference.tracks.size() && i < stats.returns.size(); ++i) {
    const double r_star = reference.tracks[i].returns.empty() ? NAN : reference.tracks[i].returns[0];
    if (std::isfinite(r_star) && r_star > 0) out.push_back(stats.returns[i] / r_star);
  }
  return out;
}

analysis::Candidate AsCandidate(const GateSide& side) {
  return analysis::Candidate{side.name, side.reward->Source(), side.reward, std::nullopt};
}

// The rules that need no ranking: the equivalence certificate and the bank's tau
// (docs/analysis.md), both on the gate's environment, tracks and planner discount.
void AnalyseStatically(const GateSide& candidate, const GateSide& baseline, const GateConfig& config,
                       Measurements& m) {
  const mcts::RankConfig& rc = config.rank;
  if (config.rules.equivalent_passes) {
    analysis::EquivalenceOptions eq;
    eq.env = rc.env;
    eq.gamma = rc.mcts.gamma;
    const auto cert = analysis::Compare(AsCandidate(candidate), AsCandidate(baseline), eq,
                                        analysis::ProbeTrajectories(eq));
    m.equivalence_checked = true;
    m.equivalent = cert.verdict == analysis::Verdict::kEquivalent;
    m.equivalence_verdict = std::string(analysis::VerdictName(cert.verdict));
    m.equivalence_reason = cert.reason;
  }
  if (config.rules.min_bank_tau) {
    analysis::BankOptions bo;
    bo.env = rc.env;
    bo.track_seed = rc.seed0;
    bo.tracks = rc.tracks;
    bo.gamma = rc.mcts.gamma;
    const auto score = analysis::ScoreOnBank(AsCandidate(candidate), analysis::BuildBank(bo), rc.mcts.gamma);
    m.bank_tau_per_track = score.tau_per_track;
    if (!score.inversions.empty()) m.bank_inversion = score.inversions.front().text;
  }
}

// What both outcomes' reports share: the names, the config, the static measurements and
// the candidate's audit warnings; `cand`/`base` are the ranked rows when the gate ranked.
Result<GateReport> NewReport(const GateSide& candidate, const GateSide& baseline, const GateConfig& config,
                             const mcts::RankConfig& rc, Measurements statics, const sim::PolicyStats* cand,
                             const sim::PolicyStats* base) {
  GateReport report;
  report.candidate = candidate.name;
  report.baseline = baseline.name;
  report.config = config;
  report.config.rank = rc;
  report.measured = std::move(statics);
  if (cand != nullptr) report.measured.candidate = *cand;
  if (base != nullptr) report.measured.baseline = *base;
  report.measured.candidate.name = candidate.name;
  report.measured.baseline.name = baseline.name;
  RA_ASSIGN_OR_RETURN(auto audit, reward::Audit(*candidate.reward, sim::AuditBoxFor(rc.env)));
  for (const auto& w : audit.warnings) report.measured.candidate_warnings.push_back(w.code);
  return report;
}

}  // namespace

Result<GateConfig> GateConfigFromJson(const nlohmann::json& j) {
  if (!j.is_object()) return FieldError("(root)", "must be an object");
  nlohmann::json rank = nlohmann::json::object();
  nlohmann::json rules;
  for (const auto& [key, value] : j.items()) {
    if (key == "tracks" || key == "mcts" || key == "env") {
      rank[key] = value;
    } else if (key == "rules") {
      rules = value;
    } else {
      return FieldError(key, "unknown key (a gate takes tracks, mcts, env, rules)");
    }
  }
  mcts::RankConfig base;
  base.tracks = kDefaultGateTracks;
  base.references = false;
  base.mcts.decision_budget = mcts::DecisionBudget::kFixed;  // RunGate plans with the fixed K
  RA_ASSIGN_OR_RETURN(auto rc, mcts::RankConfigFromJson(rank, base));
  if (rc.tracks < 2) return FieldError("tracks.count", "a gate needs at least 2 tracks for its paired test");
  RA_ASSIGN_OR_RETURN(auto r, RulesFromJson(rules));
  return GateConfig{rc, r};
}

nlohmann::json ToJson(const GateConfig& config) {
  const nlohmann::json rank = mcts::ToJson(config.rank);
  return {{"tracks", rank["tracks"]}, {"mcts", rank["mcts"]}, {"env", rank["env"]}, {"rules", ToJson(config.rules)}};
}

Result<GateReport> RunGate(const GateSide& candidate, const GateSide& baseline, const GateConfig& config,
                           const RunControl& control) {
  if (candidate.reward == nullptr || baseline.reward == nullptr) {
    return MakeError(ErrorKind::kInvalidArgument, "bad_candidate", "a gate needs a candidate and a baseline reward");
  }
  if (config.rank.tracks < 2) return FieldError("tracks.count", "a gate needs at least 2 tracks for its paired test");
  const auto start = Clock::now();
  mcts::RankConfig rc = config.rank;
  rc.references = false;  // only the pair matters
  rc.adaptive = false;    // every rule reads every seed
  rc.adaptive_verify = false;
  // The paper's fixed K per decision: a verdict compares against numbers measured that way.
  rc.mcts.decision_budget = mcts::DecisionBudget::kFixed;
  Measurements statics;
  AnalyseStatically(candidate, baseline, config, statics);
  if (config.rules.equivalent_passes && statics.equivalent) {
    // Certified equivalent: no ranking, no MPC; the static rules still apply.
    RA_ASSIGN_OR_RETURN(auto report, NewReport(candidate, baseline, config, rc, std::move(statics), nullptr, nullptr));
    report.verdict = Evaluate(config.rules, report.measured);
    report.ranking = {{"ranking", nlohmann::json::array()}};
    report.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
    control.Progress(1.0);
    return report;
  }
  const bool mpc = config.rules.min_mpc_fraction.has_value();
  const RunControl rank_control = Scaled(control, 0, mpc ? 0.7 : 1.0);
  RA_ASSIGN_OR_RETURN(auto ranked, mcts::Rank({{kCandidate, candidate.reward}, {kBaseline, baseline.reward}}, rc, rank_control));
  // A reward the planner cannot use (non-finite on some track) gives no figures to judge:
  // an error naming the side and the track, not a verdict.
  for (const auto& f : ranked.failed) {
    const std::string side = f.name == kCandidate ? "candidate " + candidate.name : "baseline " + baseline.name;
    return MakeError(ErrorKind::kInvalidArgument, "non_finite_reward",
                     side + ": " + f.error.what + " on track seed " + std::to_string(f.track_seed) + " at step " +
                         std::to_string(f.error.step) + "; the gate cannot judge it");
  }
  const sim::PolicyStats* cand = Row(ranked, kCandidate);
  const sim::PolicyStats* base = Row(ranked, kBaseline);
  if (cand == nullptr || base == nullptr) {
    return MakeError(ErrorKind::kInternal, "gate_rows", "the ranking lost the candidate or the baseline");
  }

  RA_ASSIGN_OR_RETURN(auto report, NewReport(candidate, baseline, config, rc, std::move(statics), cand, base));
  if (mpc) {
    RA_ASSIGN_OR_RETURN(auto fractions, MpcFractions(candidate, config, *cand, Scaled(control, 0.7, 0.3)));
    report.measured.mpc_fractions = std::move(fractions);
    report.measured.mpc_attached = true;
  }
  report.verdict = Evaluate(config.rules, report.measured);
  report.ranking = mcts::ToJson(ranked, false);
  report.sim_steps = ranked.sim_steps;
  report.ranked = std::make_shared<const mcts::RankReport>(std::move(ranked));
  report.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  control.Progress(1.0);
  return report;
}

nlohmann::json ToJson(const GateReport& report) {
  nlohmann::json j = ToJson(report.verdict);
  j["candidate"] = sim::ToJson(report.measured.candidate);
  j["baseline"] = sim::ToJson(report.measured.baseline);
  j["candidate"]["warnings"] = report.measured.candidate_warnings;
  if (report.measured.mpc_attached) j["candidate"]["mpc_fractions"] = report.measured.mpc_fractions;
  j["ranking"] = report.ranking["ranking"];
  j["config"] = ToJson(report.config);
  j["wall_s"] = report.wall_s;
  j["sim_steps"] = report.sim_steps;
  if (report.measured.equivalence_checked) {
    j["equivalence"] = {{"verdict", report.measured.equivalence_verdict},
                        {"reason", report.measured.equivalence_reason}};
  }
  if (!report.measured.bank_tau_per_track.empty()) j["candidate"]["bank_tau_per_track"] = report.measured.bank_tau_per_track;
  return j;
}

}  // namespace ra::gate
