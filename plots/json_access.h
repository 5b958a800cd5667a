// Lenient reads of the JSON the engines produce (a renderer draws what is there and
// skips what is missing; NaN marks "absent").
#pragma once

#include <limits>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace ra::plots {

inline constexpr double kAbsent = std::numeric_limits<double>::quiet_NaN();

// j[key] as a number; `fallback` when j is not an object, the key is missing or not a number.
double NumberOr(const nlohmann::json& j, std::string_view key, double fallback = kAbsent);
// j[index] of an array as a number.
double NumberAt(const nlohmann::json& j, std::size_t index, double fallback = kAbsent);
std::string StringOr(const nlohmann::json& j, std::string_view key, std::string fallback = "");
bool BoolOr(const nlohmann::json& j, std::string_view key, bool fallback = false);
// j[key] when it is an array, else an empty array.
const nlohmann::json& ArrayOr(const nlohmann::json& j, std::string_view key);
// j[key] when it is an object, else an empty object.
const nlohmann::json& ObjectOr(const nlohmann::json& j, std::string_view key);

}  // namespace ra::plots

namespace ra::plots {
// j[key] as display text: strings as they are, other scalars as JSON ("42", "true"),
// `fallback` when missing (keeps 64-bit seeds exact, unlike a double).
std::string ScalarText(const nlohmann::json& j, std::string_view key, std::string fallback = "?");
}  // namespace ra::plots
