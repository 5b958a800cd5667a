#include "reward/compiled_reward.h"

#include <cmath>

#include "reward/checker.h"
#include "reward/codegen.h"
#include "reward/lexer.h"
#include "reward/parser.h"

namespace ra::reward {

Result<CompiledReward> Compile(std::string_view source, const ParamOverrides& overrides,
                               const CompileOptions& options) {
  if (!(options.smooth_epsilon > 0) || !std::isfinite(options.smooth_epsilon)) {
    return MakeError(ErrorKind::kInvalidArgument, "invalid_option",
                     "expected a positive finite smoothing epsilon");
  }
  auto tokens = Lex(source);
  if (!tokens) return std::unexpected(tokens.error());
  auto spec = Parse(*tokens);
  if (!spec) return std::unexpected(spec.error());
  const int node_count = static_cast<int>(spec->nodes.size());
  auto checked = Check(std::move(*spec), overrides);
  if (!checked) return std::unexpected(checked.error());

  LowerOptions exact_opts;
  exact_opts.smooth_eps = options.smooth_epsilon;
  auto exact = Lower(*checked, exact_opts);
  if (!exact) return std::unexpected(exact.error());
  LowerOptions lane_opts = exact_opts;
  lane_opts.smooth = true;
  lane_opts.fixed[static_cast<std::size_t>(Var::kOffTrack)] = 0.0;
  lane_opts.fixed[static_cast<std::size_t>(Var::kTruncated)] = 0.0;
  auto in_lane = Lower(*checked, lane_opts);
  if (!in_lane) return std::unexpected(in_lane.error());

  CompiledReward r;
  r.source_ = std::string(source);
  r.params_ = checked->params;
  r.node_count_ = node_count;
  r.exact_ = std::move(*exact);
  r.in_lane_ = std::move(*in_lane);
  r.checked_ = std::make_shared<const CheckedSpec>(std::move(*checked));
  return r;
}

}  // namespace ra::reward
