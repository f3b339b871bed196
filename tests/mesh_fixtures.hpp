// Test meshes shared by the tests of mesh units: one prism written twice, in mm Z-up
// (mm.obj) and in metres Y-up (m.obj: (x, y, z) written as (x, z, -y)).
#pragma once

#include <array>
#include <filesystem>
#include <fstream>

namespace gripsim::testing {

inline void writePrismInMmAndMetres(const std::filesystem::path& dir) {
  const std::array<std::array<double, 2>, 6> poly = {{{0, 0}, {90, 0}, {110, 40}, {60, 70}, {40, 45}, {10, 60}}};
  std::ofstream mm(dir / "mm.obj"), m(dir / "m.obj");
  for (double z : {0.0, 20.0})
    for (const auto& p : poly) {
      mm << "v " << p[0] << " " << p[1] << " " << z << "\n";
      m << "v " << p[0] / 1000 << " " << z / 1000 << " " << -p[1] / 1000 << "\n";
    }
  for (std::ofstream* f : {&mm, &m}) {
    *f << "f 6 5 4 3 2 1\nf 7 8 9 10 11 12\n";
    for (int i = 0; i < 6; ++i) *f << "f " << i + 1 << " " << (i + 1) % 6 + 1 << " " << (i + 1) % 6 + 7 << " " << i + 7 << "\n";
  }
}

// A box of size_mm, written in metres, Z-up, standing on z = base_mm (a mesh's prism
// takes the mesh's own height, 191 mm for a YCB mustard bottle's size).
inline void writeBoxInMetres(const std::filesystem::path& file, std::array<double, 3> size_mm, double base_mm = 0) {
  std::ofstream o(file);
  for (int i = 0; i < 8; ++i)
    o << "v " << (i & 1) * size_mm[0] / 1000 << " " << ((i >> 1) & 1) * size_mm[1] / 1000 << " "
      << (base_mm + ((i >> 2) & 1) * size_mm[2]) / 1000 << "\n";
  o << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
}

}  // namespace gripsim::testing
