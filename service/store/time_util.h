// RFC 3339 UTC timestamps with millisecond precision ("2024-05-01T12:00:00.123Z").
#pragma once

#include <chrono>
#include <string>

namespace ra::service {

std::string FormatRfc3339(std::chrono::system_clock::time_point t);
inline std::string NowRfc3339() { return FormatRfc3339(std::chrono::system_clock::now()); }

}  // namespace ra::service
