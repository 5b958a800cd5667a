#include "mcts/ladder_config.h"

#include <charconv>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "mcts/mcts_config.h"

namespace ra::mcts {
namespace {

constexpr std::pair<LadderAxis, std::string_view> kAxes[] = {
    {LadderAxis::kSpeed, "speed"},
    {LadderAxis::kIterations, "iterations"},
    {LadderAxis::kLaneHalfWidth, "lane_half_width"},
};

Result<LadderAxis> AxisFromName(std::string_view name) {
  if (auto axis = config::ValueOf(kAxes, name)) return *axis;
  return FieldError("ladder.axis", config::AllowedMessage(config::NamesOf(kAxes)) + ", got \"" + std::string(name) + "\"");
}

}  // namespace

std::string_view AxisName(LadderAxis axis) { return config::NameOf(kAxes, axis); }

Status LadderConfig::Validate() const {
  const int n = static_cast<int>(levels.size());
  if (n < 2 || n > kMaxLadderLevels) {
    return FieldError("ladder.levels", fmt::format("needs 2 to {} levels, got {}", kMaxLadderLevels, n));
  }
  for (int i = 0; i < n; ++i) {
    const double v = levels[static_cast<std::size_t>(i)];
    if (!std::isfinite(v) || v <= 0) {
      return FieldError("ladder.levels", fmt::format("level {} must be a positive number, got {}", i + 1, v));
    }
    if (axis == LadderAxis::kIterations && (v != std::floor(v) || v > kMaxIterations)) {
      return FieldError("ladder.levels",
                        fmt::format("iterations levels must be whole numbers in [1, {}], got {}", kMaxIterations, v));
    }
    if (i == 0) continue;
    const double prev = levels[static_cast<std::size_t>(i - 1)];
    const bool ordered = axis == LadderAxis::kLaneHalfWidth ? v < prev : v > prev;
    if (!ordered) {
      return FieldError("ladder.levels",
                        axis == LadderAxis::kLaneHalfWidth
                            ? "lane_half_width levels must be strictly decreasing (easy to hard)"
                            : fmt::format("{} levels must be strictly increasing", AxisName(axis)));
    }
  }
  return {};
}

std::vector<int> LadderConfig::DifficultyOrder() const {
  std::vector<int> order(levels.size());
  std::iota(order.begin(), order.end(), 0);
  // More iterations make the task easier: their list runs hard → easy.
  if (axis == LadderAxis::kIterations) std::reverse(order.begin(), order.end());
  return order;
}

Result<LadderConfig> ParseLadder(std::string_view text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string_view::npos) {
    return FieldError("ladder", "expected AXIS=L1,L2,... (e.g. speed=10,20,30), got \"" + std::string(text) + "\"");
  }
  LadderConfig ladder;
  RA_ASSIGN_OR_RETURN(auto axis, AxisFromName(text.substr(0, eq)));
  ladder.axis = axis;
  std::string_view rest = text.substr(eq + 1);
  while (true) {
    const std::size_t comma = rest.find(',');
    const std::string item(rest.substr(0, comma));
    double v = 0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || end != item.data() + item.size()) {
      return FieldError("ladder.levels", "\"" + item + "\" is not a number");
    }
    ladder.levels.push_back(v);
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  RA_TRY(ladder.Validate());
  return ladder;
}

const config::Table<LadderConfig>& LadderConfigFields() {
  using C = LadderConfig;
  static const config::Table<C> table = [] {
    config::Field<C> axis = config::Enum("axis", &C::axis, kAxes, "the swept axis: `env.speed`, `mcts.iterations` or `env.lane_half_width`");
    axis.required = true;
    auto levels = config::MakeField<C>("levels", config::FieldType::kArray, "", {},
                                       "2–8 values, easy → hard for speed (increasing) and lane_half_width "
                                       "(decreasing); iterations increasing (whole numbers)");
    levels.required = true;
    levels.range_text = "2–" + std::to_string(kMaxLadderLevels) + " numbers > 0";
    levels.schema = {{"minItems", 2}, {"maxItems", kMaxLadderLevels}, {"items", {{"type", "number"}}}};
    levels.get = [](const C& ladder) {
      nlohmann::json out = nlohmann::json::array();
      for (double v : ladder.levels) {
        if (ladder.axis == LadderAxis::kIterations) {
          out.push_back(static_cast<int>(v));
        } else {
          out.push_back(v);
        }
      }
      return out;
    };
    levels.read = [](C& ladder, JsonReader& r) -> Status {
      const nlohmann::json* v = r.Child("levels");
      if (!v) return {};
      if (!v->is_array()) return FieldError("ladder.levels", "is required: an array of numbers");
      for (const auto& level : *v) {
        if (!level.is_number()) return FieldError("ladder.levels", "must hold numbers only");
        ladder.levels.push_back(level.get<double>());
        if (static_cast<int>(ladder.levels.size()) > kMaxLadderLevels) break;  // Validate names the cap
      }
      return {};
    };
    return config::Table<C>{
        std::move(axis), std::move(levels),
        config::Bool("early_stop", &C::early_stop,
                     "skip harder levels for a candidate that clearly failed one (Wilson 95 % upper bound "
                     "of its success rate < 0.5)"),
    };
  }();
  return table;
}

nlohmann::json ToJson(const LadderConfig& ladder) { return config::ToJson(LadderConfigFields(), ladder); }

Result<LadderConfig> LadderConfigFromJson(const nlohmann::json& j) {
  if (!j.is_object()) return FieldError("ladder", "must be an object {\"axis\", \"levels\"}");
  RA_ASSIGN_OR_RETURN(LadderConfig ladder, config::FromJson(LadderConfigFields(), j, "ladder", LadderConfig{}));
  RA_TRY(ladder.Validate());
  return ladder;
}

}  // namespace ra::mcts
