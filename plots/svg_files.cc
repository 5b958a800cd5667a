#include "plots/svg_files.h"

#include <filesystem>
#include <fstream>
#include <system_error>

#include "plots/ladder_svg.h"
#include "plots/ranking_svg.h"
#include "plots/tree_svg.h"

namespace ra::plots {

Status WriteSvgFile(const std::string& path, const std::string& svg) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (out) out.write(svg.data(), static_cast<std::streamsize>(svg.size()));
  if (out) out.close();
  if (!out) return MakeError(ErrorKind::kIo, "write_failed", "cannot write " + path);
  return {};
}

Status WriteRankSvgs(const std::string& dir, const nlohmann::json& report, const RankPictures& pictures) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return MakeError(ErrorKind::kIo, "write_failed", "cannot create " + dir + ": " + ec.message());
  const std::filesystem::path base(dir);
  RA_ASSIGN_OR_RETURN(auto ranking, RankingSvg(report));
  if (auto s = WriteSvgFile((base / "ranking.svg").string(), ranking); !s) return s;
  if (report.is_object() && report.contains("ladder")) {
    RA_ASSIGN_OR_RETURN(auto ladder, LadderSvg(report));
    if (auto s = WriteSvgFile((base / "ladder.svg").string(), ladder); !s) return s;
  }
  if (pictures.track != nullptr) {
    const std::string svg = TrajectoriesSvg(*pictures.track, pictures.trajectories);
    if (auto s = WriteSvgFile((base / "trajectories.svg").string(), svg); !s) return s;
  }
  if (pictures.tree != nullptr) {
    RA_ASSIGN_OR_RETURN(auto tree, SelectTree(*pictures.tree, "", nullptr));
    RA_ASSIGN_OR_RETURN(auto svg, TreeSvg(tree, pictures.tree_caption));
    if (auto s = WriteSvgFile((base / "tree.svg").string(), svg); !s) return s;
  }
  return {};
}

}  // namespace ra::plots
