ra_add_library(ra_common
  SOURCES error.cc json_reader.cc parallel.cc stats.cc
  DEPS nlohmann_json::nlohmann_json Threads::Threads)
