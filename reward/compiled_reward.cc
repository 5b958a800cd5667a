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
  RA_ASSIGN_OR_RETURN(auto tokens, Lex(source));
  RA_ASSIGN_OR_RETURN(auto spec, Parse(tokens));
  const int node_count = static_cast<int>(spec.nodes.size());
  RA_ASSIGN_OR_RETURN(auto checked, Check(std::move(spec), overrides));

  LowerOptions exact_opts;
  exact_opts.smooth_eps = options.smooth_epsilon;
  RA_ASSIGN_OR_RETURN(auto exact, Lower(checked, exact_opts));
  LowerOptions lane_opts = exact_opts;
  lane_opts.smooth = true;
  lane_opts.fixed[static_cast<std::size_t>(Var::kOffTrack)] = 0.0;
  lane_opts.fixed[static_cast<std::size_t>(Var::kTruncated)] = 0.0;
  RA_ASSIGN_OR_RETURN(auto in_lane, Lower(checked, lane_opts));

  CompiledReward r;
  r.source_ = std::string(source);
  r.params_ = checked.params;
  r.node_count_ = node_count;
  r.exact_ = std::move(exact);
  r.in_lane_ = std::move(in_lane);
  r.checked_ = std::make_shared<const CheckedSpec>(std::move(checked));
  return r;
}

}  // namespace ra::reward
