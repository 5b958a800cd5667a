// Strict reading of config objects from JSON: every key must be known, every value of
// the right type and finite; errors name the field ("env.speed: must be > 0").
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "common/error.h"

namespace ra {

class JsonReader {
 public:
  // `prefix` is the dotted path of this object in the request ("env", "mcts").
  JsonReader(const nlohmann::json& object, std::string prefix);

  // Reads an optional field into `out` (left unchanged when absent).
  Status Number(std::string_view key, double& out);
  Status Integer(std::string_view key, std::int64_t& out);
  Status Integer(std::string_view key, int& out);
  Status Unsigned(std::string_view key, std::uint64_t& out);
  Status Bool(std::string_view key, bool& out);
  Status String(std::string_view key, std::string& out);
  // The value of `key` (marked as read), or null when absent; the caller reads it.
  const nlohmann::json* Child(std::string_view key) { return Find(key); }

  // Fails with the first key of the object not among those read so far.
  Status RejectUnknown() const;

  bool Has(std::string_view key) const;
  std::string Path(std::string_view key) const;

 private:
  const nlohmann::json* Find(std::string_view key);
  const nlohmann::json& object_;
  std::string prefix_;
  std::vector<std::string> seen_;
  bool not_object_ = false;
};

}  // namespace ra
