#include "service/http/json_guard.h"

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ra::service {
namespace {

using Json = nlohmann::json;

class Guard final : public nlohmann::json_sax<Json> {
 public:
  bool null() override { return Value(); }
  bool boolean(bool) override { return Value(); }
  bool number_integer(number_integer_t) override { return Value(); }
  bool number_unsigned(number_unsigned_t v) override {
    if (v > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
      return Fail(FieldError(Path(), "the integer " + std::to_string(v) +
                                         " is outside the 64-bit signed range (at most 9223372036854775807)"));
    }
    return Value();
  }
  bool number_float(number_float_t, const string_t&) override { return Value(); }
  bool string(string_t&) override { return Value(); }
  bool binary(binary_t&) override { return Value(); }
  bool start_object(std::size_t) override { return Open(false); }
  bool key(string_t& k) override {
    frames_.back().key = k;
    return true;
  }
  bool end_object() override { return Close(); }
  bool start_array(std::size_t) override { return Open(true); }
  bool end_array() override { return Close(); }
  bool parse_error(std::size_t position, const std::string& token, const nlohmann::detail::exception& ex) override {
    if (error_) return false;
    if (ex.id == 406) {  // out_of_range: number overflow
      error_ = FieldError(Path(), "the number " + token + " is outside the range of a double");
    } else {
      error_ = MakeError(ErrorKind::kParse, "invalid_json",
                         "the body is not valid JSON (at byte " + std::to_string(position) + ")");
    }
    return false;
  }

  Status Outcome() const {
    if (error_) return *error_;
    return {};
  }

 private:
  struct Frame {
    bool array = false;
    std::size_t index = 0;
    std::string key;
  };

  bool Value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }
  bool Open(bool array) {
    if (frames_.size() >= static_cast<std::size_t>(kMaxJsonDepth)) {
      return Fail(MakeError(ErrorKind::kParse, "invalid_json",
                            "the body nests objects and arrays deeper than " + std::to_string(kMaxJsonDepth) +
                                " levels (at " + Path() + ")"));
    }
    frames_.push_back({array, 0, ""});
    return true;
  }
  bool Close() {
    frames_.pop_back();
    return Value();
  }
  bool Fail(std::unexpected<Error> e) {
    error_ = std::move(e);
    return false;
  }
  // "env.speed", "rewards[2].source", "(body)" at the top.
  std::string Path() const {
    std::string out;
    for (const Frame& f : frames_) {
      if (f.array) {
        out += "[" + std::to_string(f.index) + "]";
      } else if (!f.key.empty()) {
        if (!out.empty()) out += '.';
        out += f.key;
      }
    }
    return out.empty() ? "(body)" : out;
  }

  std::vector<Frame> frames_;
  std::optional<std::unexpected<Error>> error_;
};

}  // namespace

Status GuardJson(std::string_view text) {
  Guard guard;
  Json::sax_parse(text, &guard, nlohmann::json::input_format_t::json, true, false);
  return guard.Outcome();
}

}  // namespace ra::service
