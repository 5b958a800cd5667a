#include "common/json_reader.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ra {

JsonReader::JsonReader(const nlohmann::json& object, std::string prefix)
    : object_(object), prefix_(std::move(prefix)), not_object_(!object.is_object()) {}

std::string JsonReader::Path(std::string_view key) const {
  return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
}

bool JsonReader::Has(std::string_view key) const {
  return !not_object_ && object_.contains(std::string(key));
}

const nlohmann::json* JsonReader::Find(std::string_view key) {
  seen_.emplace_back(key);
  if (not_object_) return nullptr;
  auto it = object_.find(std::string(key));
  return it == object_.end() ? nullptr : &*it;
}

Status JsonReader::Number(std::string_view key, double& out) {
  const auto* v = Find(key);
  if (!v) return {};
  if (!v->is_number()) return FieldError(Path(key), "must be a number");
  const double d = v->get<double>();
  if (!std::isfinite(d)) return FieldError(Path(key), "must be finite");
  out = d;
  return {};
}

Status JsonReader::Integer(std::string_view key, std::int64_t& out) {
  const auto* v = Find(key);
  if (!v) return {};
  if (v->is_number_integer()) {
    out = v->get<std::int64_t>();
    return {};
  }
  if (v->is_number_float()) {
    const double d = v->get<double>();
    if (std::isfinite(d) && d == std::floor(d) && std::abs(d) < 9.0e15) {
      out = static_cast<std::int64_t>(d);
      return {};
    }
  }
  return FieldError(Path(key), "must be an integer");
}

Status JsonReader::Integer(std::string_view key, int& out) {
  std::int64_t wide = out;
  if (auto s = Integer(key, wide); !s) return s;
  if (wide < std::numeric_limits<int>::min() || wide > std::numeric_limits<int>::max()) {
    return FieldError(Path(key), "is out of range");
  }
  out = static_cast<int>(wide);
  return {};
}

Status JsonReader::Unsigned(std::string_view key, std::uint64_t& out) {
  const auto* v = Find(key);
  if (!v) return {};
  if (v->is_number_unsigned()) {
    out = v->get<std::uint64_t>();
    return {};
  }
  if (v->is_number_integer() && v->get<std::int64_t>() >= 0) {
    out = static_cast<std::uint64_t>(v->get<std::int64_t>());
    return {};
  }
  return FieldError(Path(key), "must be a non-negative integer");
}

Status JsonReader::Bool(std::string_view key, bool& out) {
  const auto* v = Find(key);
  if (!v) return {};
  if (!v->is_boolean()) return FieldError(Path(key), "must be true or false");
  out = v->get<bool>();
  return {};
}

Status JsonReader::String(std::string_view key, std::string& out) {
  const auto* v = Find(key);
  if (!v) return {};
  if (!v->is_string()) return FieldError(Path(key), "must be a string");
  out = v->get<std::string>();
  return {};
}

Status JsonReader::RejectUnknown() const {
  if (not_object_) return FieldError(prefix_.empty() ? "(root)" : prefix_, "must be an object");
  for (auto it = object_.begin(); it != object_.end(); ++it) {
    if (std::find(seen_.begin(), seen_.end(), it.key()) == seen_.end()) {
      return FieldError(Path(it.key()), "unknown key");
    }
  }
  return {};
}

}  // namespace ra
