// `gripsim draw`: 2D figures of the top configurations (one PNG per grip, a contact sheet),
// of the top grasps, of the grasping regions, and the region-space plot of the clustering
// (thesis figures 2.1(d), 4.1-4.3, 5.1, 5.7).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "gripsim/analysis.hpp"
#include "gripsim/error.hpp"
#include "gripsim/io/draw.hpp"
#include "options.hpp"
#include "output.hpp"

namespace gripsim::cli {

namespace {

struct DrawOptions {
  ShapeOptions shape;
  std::string out_dir;
  int top = 6;
  int size_px = 640;
  int columns = 3;
  std::vector<int> configs;  // --config: only these configurations, as config<ID>.png
};

void run(const DrawOptions& o) {
  if (o.top < 1 || o.top > 1000) throw InputError("--top", "must be in [1, 1000]");
  if (o.size_px < 160 || o.size_px > 4000) throw InputError("--size-px", "must be in [160, 4000]");
  if (o.columns < 1 || o.columns > 20) throw InputError("--columns", "must be in [1, 20]");
  const Ranking r = loadAndRank(o.shape);
  if (r.configs.empty()) {  // an answer, not bad input (output.hpp): nothing to draw, exit 0
    std::cout << r.contour.name << ": " << kNoFeasibleConfiguration << "\n";
    return;
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec || !std::filesystem::is_directory(o.out_dir))
    throw InputError(o.out_dir, "cannot create the output directory");
  const std::filesystem::path dir(o.out_dir);
  io::DrawStyle style;
  style.width_px = style.height_px = o.size_px;
  if (!o.configs.empty()) {
    for (const int id : o.configs) {
      if (id < 0 || id >= static_cast<int>(r.configs.size()))
        throw InputError("--config", "no configuration " + std::to_string(id) + " (ids 0.." +
                                         std::to_string(r.configs.size() - 1) + ")");
      const auto path = (dir / ("config" + std::to_string(id) + ".png")).string();
      io::writePng(io::drawConfiguration(r, id, style), path);
      std::cout << path << "\n";
    }
    return;
  }

  const int n = std::min<int>(o.top, int(r.config_order.size()));
  std::vector<int> ids(r.config_order.begin(), r.config_order.begin() + n);
  for (int i = 0; i < n; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "config_rank%02d.png", i + 1);
    const auto path = (dir / name).string();
    io::writePng(io::drawConfiguration(r, ids[i], style), path);
    std::cout << path << "\n";
  }
  // The best grasps (figures 4.1, 4.2) and the regions alone (figure 2.1(d)).
  for (int i = 0; i < std::min<int>(o.top, int(r.grasp_order.size())); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "grasp_rank%02d.png", i + 1);
    const auto path = (dir / name).string();
    io::writePng(io::drawGrasp(r, r.grasp_order[i], style), path);
    std::cout << path << "\n";
  }
  const auto regions = (dir / "regions.png").string();
  io::writePng(io::drawRegions(r, style), regions);
  std::cout << regions << "\n";
  const auto sheet = (dir / "contact_sheet.png").string();
  io::writePng(io::drawContactSheet(r, ids, o.columns, o.size_px / 2 + 80), sheet);
  std::cout << sheet << "\n";
  const auto space = (dir / "region_space.png").string();
  io::writePng(io::drawRegionSpace(r, clusterConfigurations(r), o.size_px * 2 / 3), space);
  std::cout << space << "\n";
}

}  // namespace

void addDrawCommand(CLI::App& app) {
  auto opts = std::make_shared<DrawOptions>();
  CLI::App* cmd = app.add_subcommand("draw", "2D grip figures (PNG) of the top configurations and the region space");
  addShapeOptions(*cmd, opts->shape);
  cmd->add_option("--out", opts->out_dir, "output directory")->required();
  cmd->add_option("--top", opts->top, "number of best configurations to draw")->capture_default_str();
  cmd->add_option("--size-px", opts->size_px, "width and height of each grip figure, px")->capture_default_str();
  cmd->add_option("--columns", opts->columns, "columns of the contact sheet")->capture_default_str();
  cmd->add_option("--config", opts->configs,
                  "configuration ids (config_id of configurations.csv) to draw instead of the top ones, as "
                  "DIR/config<ID>.png; repeatable");
  cmd->callback([opts] { run(*opts); });
}

}  // namespace gripsim::cli
