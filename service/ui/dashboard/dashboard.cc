#include "service/ui/dashboard/dashboard.h"

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "service/ui/dashboard/embedded_files.h"

namespace ra::dashboard {
namespace {

std::string_view ContentType(std::string_view name) {
  if (name.ends_with(".html")) return "text/html; charset=utf-8";
  if (name.ends_with(".js")) return "text/javascript; charset=utf-8";
  if (name.ends_with(".css")) return "text/css; charset=utf-8";
  if (name.ends_with(".svg")) return "image/svg+xml";
  return "application/octet-stream";
}

// FNV-1a 64 of the bytes, as a quoted ETag.
std::string Etag(std::string_view bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[24];
  std::snprintf(buf, sizeof buf, "\"%016llx\"", static_cast<unsigned long long>(h));
  return buf;
}

struct Entry {
  std::string_view name;
  std::string_view body;
  std::string etag;
};

// Built once (thread-safe static initialisation).
const std::vector<Entry>& Table() {
  static const std::vector<Entry> table = [] {
    std::vector<Entry> t;
    for (int i = 0; i < kEmbeddedFileCount; ++i) {
      const EmbeddedFile& f = kEmbeddedFiles[i];
      const std::string_view body(reinterpret_cast<const char*>(f.data), f.size);
      t.push_back({f.name, body, Etag(body)});
    }
    return t;
  }();
  return table;
}

}  // namespace

std::optional<Asset> DashboardAsset(std::string_view path) {
  std::string_view name;
  if (path == "/" || path == "/index.html") {
    name = "index.html";
  } else if (path.starts_with("/assets/")) {
    name = path.substr(8);
    if (name == "index.html") return std::nullopt;  // the page lives at /
  } else {
    return std::nullopt;
  }
  for (const Entry& e : Table()) {
    if (e.name == name) return Asset{e.body, ContentType(e.name), e.etag};
  }
  return std::nullopt;
}

}  // namespace ra::dashboard
