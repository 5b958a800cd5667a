#include "common/config_fields.h"

#include <fmt/format.h>

namespace ra::config {
namespace {

std::string Num(double v, bool integer) {
  if (integer && std::abs(v) < 9.0e15) return std::to_string(static_cast<std::int64_t>(v));
  return fmt::format("{:g}", v);
}

}  // namespace

std::string AllowedMessage(std::span<const std::string> names) {
  std::string out = "must be ";
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += "\"" + names[i] + "\"";
  }
  return out;
}

bool InBounds(const Bounds& b, double v) {
  if (!std::isfinite(v)) return false;
  if (b.min && (b.min_exclusive ? v <= *b.min : v < *b.min)) return false;
  if (b.max && (b.max_exclusive ? v >= *b.max : v > *b.max)) return false;
  return true;
}

std::string BoundsText(const Bounds& b, bool integer) {
  if (b.min && b.max) {
    return std::string(b.min_exclusive ? "(" : "[") + Num(*b.min, integer) + ", " + Num(*b.max, integer) +
           (b.max_exclusive ? ")" : "]");
  }
  if (b.min) return std::string(b.min_exclusive ? "> " : ">= ") + Num(*b.min, integer);
  if (b.max) return std::string(b.max_exclusive ? "< " : "<= ") + Num(*b.max, integer);
  return "";
}

std::string BoundsMessage(const Bounds& b, double v, bool integer) {
  const std::string range = BoundsText(b, integer);
  return (b.min && b.max ? "must be in " : "must be ") + range + ", got " + Num(v, integer);
}

std::string_view TypeName(FieldType type) {
  // In the order of FieldType; the names are JSON Schema's.
  constexpr std::string_view kNames[] = {"number", "integer", "boolean", "string", "array", "object"};
  return kNames[static_cast<std::size_t>(type)];
}

}  // namespace ra::config
