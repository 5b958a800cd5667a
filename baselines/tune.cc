#include "baselines/tune.h"

#include <algorithm>
#include <chrono>
#include <optional>
#include <cmath>
#include <memory>

#include <fmt/format.h>

#include "reward/audit.h"
#include "reward/compiled_reward.h"
#include "sim/audit_box.h"

namespace ra::baselines {
namespace {

bool Better(const TunePoint& a, const TunePoint& b) {
  if (a.mean_steps != b.mean_steps) return a.mean_steps > b.mean_steps;
  return a.mean_return > b.mean_return;
}

std::size_t OffsetOf(std::string_view source, Span span) {
  std::size_t pos = 0;
  for (int line = 1; line < span.line && pos < source.size(); ++line) {
    const std::size_t nl = source.find('\n', pos);
    if (nl == std::string_view::npos) return source.size();
    pos = nl + 1;
  }
  return std::min(source.size(), pos + static_cast<std::size_t>(std::max(span.col - 1, 0)));
}

// Length of the JSON-style number at `p` (0 if none).
std::size_t NumberLength(std::string_view s, std::size_t p) {
  std::size_t i = p;
  auto digit = [&](std::size_t k) { return k < s.size() && s[k] >= '0' && s[k] <= '9'; };
  if (i < s.size() && s[i] == '-') ++i;
  if (!digit(i)) return 0;
  while (digit(i)) ++i;
  if (i < s.size() && s[i] == '.' && digit(i + 1)) {
    ++i;
    while (digit(i)) ++i;
  }
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
    if (digit(j)) {
      i = j;
      while (digit(i)) ++i;
    }
  }
  return i - p;
}

// B: a bound on |episode return| from the static audit's reward range (interval
// arithmetic over the environment's state box) at the declared values and at both
// corners of the parameter box; 0 when the range is unbounded.
double ReturnBound(std::string_view source, const TuneResult& r, const std::vector<double>& x0,
                   const sim::EnvConfig& env) {
  const reward::AuditBox box = sim::AuditBoxFor(env);
  double bound = 0;
  for (const std::vector<double>* x : {&x0, &r.lo, &r.hi}) {
    reward::ParamOverrides ov;
    for (std::size_t i = 0; i < x->size(); ++i) ov[r.names[i]] = (*x)[i];
    auto compiled = reward::Compile(source, ov);
    if (!compiled) continue;
    auto audit = reward::Audit(*compiled, box);
    if (!audit) return 0;
    const double m = std::max(std::abs(audit->range.lo), std::abs(audit->range.hi));
    if (!std::isfinite(m)) return 0;
    bound = std::max(bound, m);
  }
  return bound * env.max_steps;
}

}  // namespace

Status TuneConfig::Validate() const {
  if (budget < 1 || budget > kMaxTuneBudget) {
    return FieldError("tune.budget", "must be in [1, " + std::to_string(kMaxTuneBudget) + "]");
  }
  return rank.Validate();
}

Result<std::string> RewriteParams(std::string_view source, const reward::ParamOverrides& values) {
  RA_ASSIGN_OR_RETURN(auto compiled, reward::Compile(source));
  // Replace from the end so earlier offsets stay valid.
  std::vector<std::pair<std::size_t, std::pair<std::size_t, std::string>>> edits;
  for (const reward::ParamInfo& p : compiled.Params()) {
    auto it = values.find(p.name);
    if (it == values.end()) continue;
    std::size_t pos = OffsetOf(source, p.span) + p.name.size();
    while (pos < source.size() && (source[pos] == ' ' || source[pos] == '\t')) ++pos;
    if (pos >= source.size() || source[pos] != '=') {
      return MakeError(ErrorKind::kInternal, "rewrite_failed", "no '=' after parameter " + p.name);
    }
    ++pos;
    while (pos < source.size() && (source[pos] == ' ' || source[pos] == '\t')) ++pos;
    const std::size_t len = NumberLength(source, pos);
    if (len == 0) {
      return MakeError(ErrorKind::kInternal, "rewrite_failed", "no number after " + p.name + " =");
    }
    edits.push_back({pos, {len, fmt::format("{:.6g}", it->second)}});
  }
  std::string out(source);
  std::sort(edits.begin(), edits.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& [pos, e] : edits) out.replace(pos, e.first, e.second);
  return out;
}

Result<TuneResult> Tune(std::string_view source, const TuneConfig& config,
                        const RunControl& control) {
  RA_TRY(config.Validate());
  RA_ASSIGN_OR_RETURN(auto base, reward::Compile(source));
  const auto start_time = std::chrono::steady_clock::now();
  TuneResult result;
  std::vector<double> x0;
  for (const reward::ParamInfo& p : base.Params()) {
    if (!p.has_range || !(p.hi > p.lo)) continue;
    result.names.push_back(p.name);
    result.lo.push_back(p.lo);
    result.hi.push_back(p.hi);
    x0.push_back(p.value);
  }
  if (result.names.empty()) {
    return MakeError(ErrorKind::kInvalidArgument, "nothing_to_tune",
                     "the spec declares no parameter with a range `in [lo, hi]`");
  }
  const int n_tracks = config.rank.tracks;
  // Tie-break scale: R/B with B from the audit (linear, so BOBYQA's quadratic models
  // see the return's shape); without a finite bound, tanh(R/S) with S = max(1, |R(p0)|).
  const double bound = ReturnBound(source, result, x0, config.rank.env);
  double scale = 0;
  std::optional<Error> failure;
  int done = 0;
  auto evaluate = [&](const std::vector<double>& x) -> std::optional<TunePoint> {
    reward::ParamOverrides ov;
    for (std::size_t i = 0; i < x.size(); ++i) ov[result.names[i]] = std::clamp(x[i], result.lo[i], result.hi[i]);
    auto compiled = reward::Compile(source, ov);
    if (!compiled) {
      failure = compiled.error();
      return std::nullopt;
    }
    mcts::Candidate cand{"tuned", std::make_shared<const reward::CompiledReward>(std::move(*compiled))};
    mcts::RankConfig rc = config.rank;
    rc.references = false;
    rc.adaptive = false;
    RunControl inner;
    inner.cancel = control.cancel;
    auto report = mcts::Rank({cand}, rc, inner);
    if (!report) {
      failure = report.error();
      return std::nullopt;
    }
    const sim::PolicyStats& st = report->ranking.front().stats;
    TunePoint pt{x, st.mean_steps, st.mean_return, 0};
    if (scale == 0) scale = std::max(1.0, std::abs(st.mean_return));
    const double tie = bound > 0 ? std::clamp(st.mean_return / bound, -1.0, 1.0)
                                 : std::tanh(st.mean_return / scale);
    pt.objective = st.mean_steps + tie / (2.0 * n_tracks + 2.0);
    result.trace.push_back(pt);
    if (result.trace.size() == 1 || Better(pt, result.best)) result.best = pt;
    control.Progress(static_cast<double>(++done) / config.budget);
    return pt;
  };
  // The declared values first: they fix S and are the baseline the search must beat.
  auto first = evaluate(x0);
  if (!first) return std::unexpected(*failure);
  result.start = *first;
  solvers::BoxOptions opts;
  opts.algorithm = config.algorithm;
  opts.max_evaluations = std::max(config.budget - 1, 1);
  const solvers::BoxResult box = solvers::MaximizeInBox(
      [&](const std::vector<double>& x) -> std::optional<double> {
        if (static_cast<int>(result.trace.size()) >= config.budget) return std::nullopt;
        auto pt = evaluate(x);
        if (!pt) return std::nullopt;
        return pt->objective;
      },
      result.lo, result.hi, x0, opts);
  if (failure) return std::unexpected(*failure);
  result.status = box.status;
  result.reason = box.reason;
  if (box.status == solvers::SolveStatus::kFailed &&
      static_cast<int>(result.trace.size()) >= config.budget) {
    result.status = solvers::SolveStatus::kIterationLimit;
    result.reason = "evaluation budget reached";
  }
  reward::ParamOverrides best;
  for (std::size_t i = 0; i < result.names.size(); ++i) best[result.names[i]] = result.best.x[i];
  RA_ASSIGN_OR_RETURN(auto rewritten, RewriteParams(source, best));
  result.rewritten_source = std::move(rewritten);
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return result;
}

nlohmann::json ToJson(const TuneResult& r) {
  auto point = [&r](const TunePoint& p) {
    nlohmann::json params = nlohmann::json::object();
    for (std::size_t i = 0; i < r.names.size() && i < p.x.size(); ++i) params[r.names[i]] = p.x[i];
    return nlohmann::json{{"params", params}, {"mean_steps", p.mean_steps},
                          {"mean_return", p.mean_return}, {"objective", p.objective}};
  };
  nlohmann::json trace = nlohmann::json::array();
  for (const TunePoint& p : r.trace) trace.push_back(point(p));
  nlohmann::json box = nlohmann::json::object();
  for (std::size_t i = 0; i < r.names.size(); ++i) box[r.names[i]] = {r.lo[i], r.hi[i]};
  return {{"status", solvers::SolveStatusName(r.status)},
          {"reason", r.reason},
          {"box", box},
          {"start", point(r.start)},
          {"best", point(r.best)},
          {"evaluations", r.trace.size()},
          {"trace", trace},
          {"spec", r.rewritten_source},
          {"wall_s", r.wall_s}};
}

}  // namespace ra::baselines
