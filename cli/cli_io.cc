#include "cli/cli_io.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <utility>

#include "cli/command_registry.h"

namespace ra::cli {

Result<std::string> ReadInput(const std::string& path) {
  if (path == "-") {
    std::ostringstream ss;
    ss << std::cin.rdbuf();
    return ss.str();
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return MakeError(ErrorKind::kNotFound, "file_not_found", "cannot open '" + path + "'");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

Status WriteFile(const std::string& path, const std::string& contents) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return MakeError(ErrorKind::kIo, "write_failed", "cannot write '" + path + "'");
  out << contents;
  if (!out) return MakeError(ErrorKind::kIo, "write_failed", "error writing '" + path + "'");
  return {};
}

bool StderrIsTerminal() { return isatty(STDERR_FILENO) == 1; }

void DrawProgress(const std::string& label, double fraction, double eta_s) {
  constexpr int kWidth = 30;
  const double f = std::clamp(fraction, 0.0, 1.0);
  const int filled = static_cast<int>(std::lround(f * kWidth));
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(kWidth - filled), ' ');
  std::fprintf(stderr, "\r%s [%s] %5.1f%%", label.c_str(), bar.c_str(), 100.0 * f);
  if (std::isfinite(eta_s) && eta_s >= 0) std::fprintf(stderr, "  ETA %.0fs   ", eta_s);
  std::fflush(stderr);
}

void EndProgress() { std::fprintf(stderr, "\n"); }

}  // namespace ra::cli

namespace ra::cli {

int WriteExperimentResults(const std::string& dir, const nlohmann::json& results, const std::string& markdown) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"results.json", results.dump(2) + "\n"},
                                   std::pair<std::string, std::string>{"results.md", markdown}}) {
    if (auto w = WriteFile(dir + "/" + name, text); !w) {
      std::fprintf(stderr, "error: %s\n", w.error().message.c_str());
      return kExitFailure;
    }
  }
  std::printf("%s", markdown.c_str());
  return kExitOk;
}

}  // namespace ra::cli
