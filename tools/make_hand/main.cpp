// gripsim-make-hand: writes models/barrett (URDF and link meshes) from gripsim::BarrettGeometry.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "hand_description.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Generate the Barrett BH8 URDF and link meshes from gripsim::BarrettGeometry"};
  std::string out = GRIPSIM_MODELS_DIR "/barrett";
  app.add_option("--out", out, "directory to write barrett.urdf and meshes/ into")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    for (const auto& path : gripsim::hand::writeBarrettHand(out, gripsim::BarrettGeometry{}))
      std::printf("%s\n", path.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gripsim-make-hand: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
