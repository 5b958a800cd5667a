// api_spec/openapi.yaml read as JSON, for the tests that hold the server and the config
// field tables to the spec.
#pragma once

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <string>

#include <nlohmann/json.hpp>

namespace ra::service::testing {

// YAML → JSON: quoted scalars stay strings; plain ones become null, bools or numbers
// when they read as such (YAML 1.2 core schema).
inline nlohmann::json YamlScalar(const YAML::Node& n) {
  const std::string s = n.Scalar();
  if (n.Tag() == "!") return s;
  if (s == "null" || s == "~" || s.empty()) return nullptr;
  if (s == "true") return true;
  if (s == "false") return false;
  long long i = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), i);
  if (ec == std::errc() && p == s.data() + s.size()) return i;
  double d = 0;
  auto [q, ec2] = std::from_chars(s.data(), s.data() + s.size(), d);
  if (ec2 == std::errc() && q == s.data() + s.size()) return d;
  return s;
}

inline nlohmann::json YamlToJson(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      nlohmann::json o = nlohmann::json::object();
      for (const auto& kv : n) o[kv.first.Scalar()] = YamlToJson(kv.second);
      return o;
    }
    case YAML::NodeType::Sequence: {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& v : n) a.push_back(YamlToJson(v));
      return a;
    }
    case YAML::NodeType::Scalar: return YamlScalar(n);
    default: return nullptr;
  }
}

inline const nlohmann::json& Spec() {
  static const nlohmann::json spec =
      YamlToJson(YAML::LoadFile(std::string(RA_SOURCE_DIR) + "/api_spec/openapi.yaml"));
  return spec;
}

}  // namespace ra::service::testing
