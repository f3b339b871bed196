// gripsim rank: the selection pipeline on one shape (thesis chapters 2 and 4).
#include <iostream>

#include "commands.hpp"
#include "gripsim/io/files.hpp"
#include "gripsim/physics/object_model.hpp"
#include "gripsim/physics/physics_settings.hpp"
#include "options.hpp"
#include "output.hpp"

namespace gripsim::cli {

void addRankCommand(CLI::App& app) {
  struct Args {
    ShapeOptions shape;
    std::string out_dir;
    int top = 10;
    int table = 15;
    bool json = false;
    physics::ObjectSize object;  // the prism of the poses: --object-height-mm
    physics::PhysicsSettings physics;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("rank", "Rank every feasible Barrett configuration of a shape");
  addShapeOptions(*cmd, args->shape);
  addWeightsOption(*cmd, args->shape);
  cmd->add_option("--out", args->out_dir, "write configurations.csv, grasps.csv and summary.json here");
  cmd->add_option("--top", args->top, "rows of the rank and grasp tables")->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--table", args->table, "configurations in the criterion table (by id)")
      ->capture_default_str()->check(CLI::Range(0, 1000000));
  cmd->add_flag("--json", args->json,
                 "print summary.json's object with every configuration and grasp (the CSV columns) "
                 "instead of the tables, each configuration with its palm pose and joint angles (select's pose)");
  cmd->add_option("--object-height-mm", args->object.height_mm,
                  "height of the object's prism for the poses of --json, mm (default: a mesh's own height along --up, "
                  "else 50)");
  cmd->add_option("--hand", args->physics.hand_urdf, "hand URDF of the poses (default models/barrett/barrett.urdf)");
  cmd->callback([args] {
    const Ranking r = loadAndRank(args->shape);
    if (!args->out_dir.empty()) {
      io::writeFileAtomic(args->out_dir + "/configurations.csv", configurationsCsv(r));
      io::writeFileAtomic(args->out_dir + "/grasps.csv", graspsCsv(r));
      io::writeFileAtomic(args->out_dir + "/summary.json", summaryJson(r));
    }
    if (args->json) {
      applyObjectSizeOptions(r.contour, args->object, args->physics);
      std::cout << rankJson(r, args->physics);
      return;
    }
    if (!args->shape.weights.empty())
      std::cout << "ranked by the learned weights of " << args->shape.weights
                << " (Learned: P(clean), rank 1 highest; Value: the thesis's sum)\n";
    printRankTables(std::cout, r, args->top, args->table);
  });
}

}  // namespace gripsim::cli
