#include "plots/json_access.h"

namespace ra::plots {
namespace {

const nlohmann::json* Find(const nlohmann::json& j, std::string_view key) {
  if (!j.is_object()) return nullptr;
  auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

}  // namespace

double NumberOr(const nlohmann::json& j, std::string_view key, double fallback) {
  const nlohmann::json* v = Find(j, key);
  return v != nullptr && v->is_number() ? v->get<double>() : fallback;
}

double NumberAt(const nlohmann::json& j, std::size_t index, double fallback) {
  if (!j.is_array() || index >= j.size() || !j[index].is_number()) return fallback;
  return j[index].get<double>();
}

std::string StringOr(const nlohmann::json& j, std::string_view key, std::string fallback) {
  const nlohmann::json* v = Find(j, key);
  return v != nullptr && v->is_string() ? v->get<std::string>() : fallback;
}

bool BoolOr(const nlohmann::json& j, std::string_view key, bool fallback) {
  const nlohmann::json* v = Find(j, key);
  return v != nullptr && v->is_boolean() ? v->get<bool>() : fallback;
}

const nlohmann::json& ArrayOr(const nlohmann::json& j, std::string_view key) {
  static const nlohmann::json kEmpty = nlohmann::json::array();
  const nlohmann::json* v = Find(j, key);
  return v != nullptr && v->is_array() ? *v : kEmpty;
}

const nlohmann::json& ObjectOr(const nlohmann::json& j, std::string_view key) {
  static const nlohmann::json kEmpty = nlohmann::json::object();
  const nlohmann::json* v = Find(j, key);
  return v != nullptr && v->is_object() ? *v : kEmpty;
}

}  // namespace ra::plots

namespace ra::plots {
std::string ScalarText(const nlohmann::json& j, std::string_view key, std::string fallback) {
  if (!j.is_object()) return fallback;
  auto it = j.find(key);
  if (it == j.end() || it->is_structured() || it->is_null()) return fallback;
  return it->is_string() ? it->get<std::string>() : it->dump();
}
}  // namespace ra::plots
