#include "service/http/request_json.h"

#include <charconv>
#include <cstdio>

#include "service/http/json_guard.h"

namespace ra::service {

Result<nlohmann::json> ParseJsonBody(const HttpRequest& request) {
  if (request.body.empty()) {
    return MakeError(ErrorKind::kParse, "invalid_json", "the request body is empty; expected a JSON object");
  }
  RA_TRY(GuardJson(request.body));
  auto value = nlohmann::json::parse(request.body, nullptr, false);
  if (value.is_discarded()) {
    return MakeError(ErrorKind::kParse, "invalid_json", "the body is not valid JSON");
  }
  return value;
}

Result<int> QueryInt(const HttpRequest& request, std::string_view key, int fallback, int lo, int hi) {
  const auto v = request.Query(key);
  if (!v) return fallback;
  int out = 0;
  const auto [ptr, ec] = std::from_chars(v->data(), v->data() + v->size(), out);
  if (ec != std::errc() || ptr != v->data() + v->size() || out < lo || out > hi) {
    Error e{ErrorKind::kParse, "invalid_query",
            std::string(key) + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                "], found '" + std::string(*v) + "'",
            {}, std::string(key)};
    return std::unexpected(std::move(e));
  }
  return out;
}

std::string EncodePageToken(std::int64_t seq) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "p%llx", static_cast<unsigned long long>(seq));
  return buf;
}

Result<std::int64_t> DecodePageToken(std::string_view token) {
  std::uint64_t seq = 0;
  if (token.size() >= 2 && token.front() == 'p') {
    const auto [ptr, ec] = std::from_chars(token.data() + 1, token.data() + token.size(), seq, 16);
    if (ec == std::errc() && ptr == token.data() + token.size() && seq > 0 && seq < (1ull << 62)) {
      return static_cast<std::int64_t>(seq);
    }
  }
  Error e{ErrorKind::kParse, "invalid_query", "page_token: not a token this server issued", {}, "page_token"};
  return std::unexpected(std::move(e));
}

}  // namespace ra::service
