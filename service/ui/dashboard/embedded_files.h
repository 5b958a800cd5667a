// The table the build generates from the dashboard's files (embed.cmake).
#pragma once

#include <cstddef>

namespace ra::dashboard {

struct EmbeddedFile {
  const char* name;           // file name relative to service/ui/dashboard ("app.js")
  const unsigned char* data;  // contents (followed by one NUL, not counted)
  std::size_t size;           // bytes
};

extern const EmbeddedFile kEmbeddedFiles[];
extern const int kEmbeddedFileCount;

}  // namespace ra::dashboard
