// Webhook signatures: `X-Rewardaudit-Signature: sha256=<hex>`, the HMAC-SHA256 of the exact
// request body under the server's secret (--webhook-secret), so a receiver can check that
// the POST came from its server and was not altered. OpenSSL's libcrypto appears only here.
#pragma once

#include <string>
#include <string_view>

namespace ra::service {

inline constexpr const char* kSignatureHeader = "X-Rewardaudit-Signature";

// "sha256=" + 64 lower-case hex digits.
std::string SignWebhookBody(std::string_view secret, std::string_view body);

}  // namespace ra::service
