#include "service/store/ids.h"

#include <cstdint>
#include <random>

namespace ra::service {

std::string NewId(std::string_view prefix) {
  // Ids need uniqueness, not reproducibility: a per-thread generator seeded from the OS.
  thread_local std::mt19937_64 gen([] {
    std::random_device rd;
    return (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  }());
  static constexpr char kHex[] = "0123456789abcdef";
  std::uint64_t x = gen();
  std::string out(prefix);
  out += '_';
  for (int i = 0; i < 16; ++i) {
    out += kHex[x & 0xf];
    x >>= 4;
  }
  return out;
}

}  // namespace ra::service
