// gripsim shapes: the built-in shapes, one name first on each line (docs/design.md §Contract).
#include <cstdio>

#include "commands.hpp"
#include "gripsim/io/shape_source.hpp"

namespace gripsim::cli {

void addShapesCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("shapes", "List the built-in shapes (name, vertices, size, description)");
  cmd->callback([] {
    for (const std::string& name : io::builtinShapeNames()) {
      const Contour c = io::builtinShape(name);
      double min_x = c.vertices[0].x(), max_x = min_x, min_y = c.vertices[0].y(), max_y = min_y;
      for (const Vec2& p : c.vertices) {
        min_x = std::min(min_x, p.x()), max_x = std::max(max_x, p.x());
        min_y = std::min(min_y, p.y()), max_y = std::max(max_y, p.y());
      }
      std::printf("%-10s %4zu vertices  %4.0f x %-4.0f mm  %s\n", name.c_str(), c.vertices.size(),
                  max_x - min_x, max_y - min_y, io::builtinShapeDescription(name).c_str());
    }
  });
}

}  // namespace gripsim::cli
