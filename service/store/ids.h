// Opaque resource ids: a prefix and 16 random hex digits ("job_3f9c0a…").
#pragma once

#include <string>
#include <string_view>

namespace ra::service {

std::string NewId(std::string_view prefix);

}  // namespace ra::service
