// Reading request bodies and query parameters with errors as values.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "service/http/http_message.h"

namespace ra::service {

// The body as JSON; kParse "invalid_json" (400) with the byte offset otherwise.
Result<nlohmann::json> ParseJsonBody(const HttpRequest& request);

// An integer query parameter in [lo, hi]; `fallback` when absent; kParse "invalid_query".
Result<int> QueryInt(const HttpRequest& request, std::string_view key, int fallback, int lo, int hi);

// Opaque page tokens ("p" + sequence number in hex).
std::string EncodePageToken(std::int64_t seq);
Result<std::int64_t> DecodePageToken(std::string_view token);

}  // namespace ra::service
