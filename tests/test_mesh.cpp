// Mesh silhouettes: meshes written by the test itself (STL, OBJ, PLY) with known top views,
// and bad meshes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "contour_measures.hpp"
#include "gripsim/error.hpp"
#include "gripsim/io/shape_source.hpp"
#include "gripsim/ranking.hpp"
#include "scratch_dir.hpp"

namespace fs = std::filesystem;
using gripsim::Contour;
using gripsim::InputError;
using gripsim::Vec2;
using gripsim::io::LoadNotes;
using gripsim::io::MeshUnits;
using gripsim::io::readMeshSilhouette;

using gripsim::testing::longestSide;
namespace {

struct V3 {
  double x, y, z;
};

// The 12 triangles of an axis-aligned box, as an ASCII STL solid.
std::string stlBox(V3 lo, V3 hi, const std::string& name) {
  const V3 c[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                   {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
  const int quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                           {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  std::ostringstream s;
  s << "solid " << name << "\n";
  for (const auto& q : quads)
    for (const auto& t : {std::array<int, 3>{q[0], q[1], q[2]}, std::array<int, 3>{q[0], q[2], q[3]}}) {
      s << " facet normal 0 0 0\n  outer loop\n";
      for (int k : t) s << "   vertex " << c[k].x << " " << c[k].y << " " << c[k].z << "\n";
      s << "  endloop\n endfacet\n";
    }
  s << "endsolid " << name << "\n";
  return s.str();
}

// A polygon (counter-clockwise, xy) extruded from z = 0 to height, as OBJ: the caps are
// single n-gons that the loader must triangulate, the walls quads.
std::string objExtrusion(const std::vector<Vec2>& poly, double height) {
  std::ostringstream s;
  const size_t n = poly.size();
  for (double z : {0.0, height})
    for (const Vec2& p : poly) s << "v " << p.x() << " " << p.y() << " " << z << "\n";
  s << "f";
  for (size_t i = n; i-- > 0;) s << " " << i + 1;  // bottom, facing down
  s << "\nf";
  for (size_t i = 0; i < n; ++i) s << " " << n + i + 1;
  s << "\n";
  for (size_t i = 0; i < n; ++i) {
    const size_t j = (i + 1) % n;
    s << "f " << i + 1 << " " << j + 1 << " " << n + j + 1 << " " << n + i + 1 << "\n";
  }
  return s.str();
}

// The OBJ with every vertex scaled by s; y_up also turns (x, y, z) into (x, z, -y): the same
// object written Y-up (its top view looks down y).
std::string rewritten(const std::string& obj, double s, bool y_up) {
  std::istringstream in(obj);
  std::ostringstream out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) == 0) {
      std::istringstream v(line.substr(2));
      double x, y, z;
      v >> x >> y >> z;
      out << "v " << s * x << " " << s * (y_up ? z : y) << " " << s * (y_up ? -y : z) << "\n";
    } else {
      out << line << "\n";
    }
  }
  return out.str();
}

class Mesh : public gripsim::testing::ScratchDirTest {
protected:
  static std::string problemOf(const std::string& path, const MeshUnits& units = {}) {
    try {
      readMeshSilhouette(path, units, nullptr);
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), path);
      return e.problem();
    }
    return "";
  }
};

TEST_F(Mesh, BoxStlTopView) {
  LoadNotes notes;
  const Contour c = readMeshSilhouette(write("box.stl", stlBox({10, 20, 0}, {110, 70, 30}, "box")), &notes);
  EXPECT_NEAR(c.area_mm2, 5000, 0.01 * 5000);
  EXPECT_NEAR(longestSide(c), 100, 1.0);
  EXPECT_NEAR(c.centroid_mm.x(), 60, 0.2) << "mesh coordinates are kept";
  EXPECT_NEAR(c.centroid_mm.y(), 45, 0.2);
  EXPECT_LE(c.vertices.size(), 8u) << "the sides are straight";
  EXPECT_TRUE(notes.lines.empty());
}

TEST_F(Mesh, ExtrudedLObj) {
  const std::vector<Vec2> l = {{0, 0}, {80, 0}, {80, 20}, {20, 20}, {20, 60}, {0, 60}};
  const Contour c = readMeshSilhouette(write("l.obj", objExtrusion(l, 10)), nullptr);
  EXPECT_NEAR(c.area_mm2, 2400, 0.01 * 2400);
  EXPECT_NEAR(longestSide(c), 80, 0.8);
  // Area-weighted centroid of the two rectangles: (1600 (40, 10) + 800 (10, 40)) / 2400.
  EXPECT_NEAR(c.centroid_mm.x(), 30, 0.3);
  EXPECT_NEAR(c.centroid_mm.y(), 20, 0.3);
  EXPECT_LE(c.vertices.size(), 12u);
}

TEST_F(Mesh, FrameHasAHoleAndTwoBodiesTakeTheLarger) {
  // A square frame: outer 100 mm, inner 50 mm, as four boxes.
  std::string frame = stlBox({0, 0, 0}, {100, 25, 5}, "a") + stlBox({0, 75, 0}, {100, 100, 5}, "b") +
                      stlBox({0, 25, 0}, {25, 75, 5}, "c") + stlBox({75, 25, 0}, {100, 75, 5}, "d");
  LoadNotes notes;
  const Contour c = readMeshSilhouette(write("frame.stl", frame), &notes);
  EXPECT_NEAR(c.area_mm2, 10000, 0.01 * 10000) << "the outer contour, hole not subtracted";
  ASSERT_EQ(notes.lines.size(), 1u);
  EXPECT_EQ(notes.lines[0], "1 hole ignored: the outer contour is the grasping contour");

  LoadNotes two;
  const Contour big = readMeshSilhouette(
      write("two.stl", stlBox({0, 0, 0}, {60, 40, 5}, "big") + stlBox({100, 0, 0}, {120, 20, 5}, "small")),
      &two);
  EXPECT_NEAR(big.area_mm2, 2400, 0.01 * 2400);
  ASSERT_EQ(two.lines.size(), 1u);
  EXPECT_EQ(two.lines[0].rfind("took the largest of 2 objects", 0), 0u) << two.lines[0];
}

TEST_F(Mesh, AsciiPly) {
  // A triangle 0..100 x 0..60 as a thin prism's top face only: one face is enough to have a
  // silhouette.
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n100 0 0\n0 60 0\n3 0 1 2\n";
  const Contour c = readMeshSilhouette(write("tri.ply", ply), nullptr);
  EXPECT_NEAR(c.area_mm2, 3000, 0.01 * 3000);
  EXPECT_EQ(c.vertices.size(), 3u);
}

TEST_F(Mesh, BadMeshes) {
  EXPECT_EQ(problemOf((dir_ / "missing.stl").string()), "no such file");
  EXPECT_EQ(problemOf(dir_.string()), "is a directory, not a file");
  EXPECT_EQ(problemOf(write("empty.stl", "")).rfind("cannot read the mesh: ", 0), 0u);
  std::string junk;
  for (int i = 0; i < 3000; ++i) junk += static_cast<char>((i * 131 + 7) & 0xff);
  EXPECT_EQ(problemOf(write("junk.obj", junk)).rfind("cannot read the mesh", 0), 0u)
      << problemOf(write("junk2.obj", junk));
  EXPECT_EQ(problemOf(write("lines.obj", "v 0 0 0\nv 10 0 0\nv 0 10 0\nl 1 2\nl 2 3\n")),
            "the mesh contains no triangles");
  // A wall standing on the x axis: seen from above it is a line.
  EXPECT_EQ(problemOf(write("wall.obj", "v 0 0 0\nv 50 0 0\nv 50 0 30\nv 0 0 30\nf 1 2 3 4\n")),
            "the mesh is degenerate: it covers no area seen from above (zero xy extent)");
  // A box in metres, read as mm, is 0.1 mm across: the error says which unit it likely is.
  const std::string metres = write("metres.stl", stlBox({0, 0, 0}, {0.1, 0.05, 0.03}, "m"));
  EXPECT_EQ(problemOf(metres), "the object would be 0.1 mm across: absurd scale (expected 1 to 5000 mm); "
                               "pass --mesh-unit m");
  // A unit that makes it absurd stays a plain error.
  EXPECT_EQ(problemOf(metres, MeshUnits{0.001, 'z'}),
            "the object would be 0.0001 mm across: absurd scale (expected 1 to 5000 mm)");
  EXPECT_EQ(problemOf(write("huge.stl", stlBox({0, 0, 0}, {100, 50, 30}, "m")), MeshUnits{1000, 'z'}),
            "the object would be 100000 mm across: absurd scale (expected 1 to 5000 mm)");
}

TEST_F(Mesh, UnitsAndUpAxis) {
  EXPECT_EQ(gripsim::io::meshUnitMm("mm"), 1.0);
  EXPECT_EQ(gripsim::io::meshUnitMm("cm"), 10.0);
  EXPECT_EQ(gripsim::io::meshUnitMm("m"), 1000.0);
  EXPECT_EQ(gripsim::io::meshUnitMm("in"), 25.4);
  EXPECT_EQ(gripsim::io::meshUnitMm("ft"), 0.0);
  // An irregular outline so that the ranking has no ties; the same object in mm (Z-up), in
  // metres Z-up and in metres Y-up ranks alike.
  const std::vector<Vec2> poly = {{0, 0}, {90, 0}, {110, 40}, {60, 70}, {40, 45}, {10, 60}};
  const std::string mm = objExtrusion(poly, 20);
  const gripsim::Ranking ref = gripsim::rankContour(readMeshSilhouette(write("mm.obj", mm), nullptr));
  LoadNotes metres_notes;
  const Contour zm = readMeshSilhouette(write("zup_m.obj", rewritten(mm, 0.001, false)), MeshUnits{1000, 'z'},
                                        &metres_notes);
  const Contour ym = readMeshSilhouette(write("yup_m.obj", rewritten(mm, 0.001, true)), MeshUnits{1000, 'y'}, nullptr);
  EXPECT_TRUE(metres_notes.lines.empty());
  // The object's own height: the extent along the up axis, in mm, whatever the unit.
  EXPECT_NEAR(ref.contour.height_mm, 20, 1e-9);
  EXPECT_NEAR(zm.height_mm, 20, 1e-6);
  EXPECT_NEAR(ym.height_mm, 20, 1e-6);
  EXPECT_NEAR(readMeshSilhouette(write("yup_as_z.obj", rewritten(mm, 1, true)), nullptr).height_mm, 70, 1e-6)
      << "a Y-up mesh read Z-up stands on its side: 70 mm tall";
  for (const Contour* c : {&zm, &ym}) {
    const gripsim::Ranking r = gripsim::rankContour(*c);
    ASSERT_EQ(r.configs.size(), ref.configs.size());
    ASSERT_EQ(r.grasps.size(), ref.grasps.size());
    for (size_t k = 0; k < r.config_order.size(); ++k) {
      const auto &a = r.configs[r.config_order[k]], &b = ref.configs[ref.config_order[k]];
      EXPECT_NEAR(a.quality, b.quality, 1e-6 * b.quality) << "rank " << k + 1;
      for (int f = 0; f < 3; ++f)
        EXPECT_LT((a.config.contacts_mm[f] - b.config.contacts_mm[f]).norm(), 1e-6) << "rank " << k + 1;
    }
  }
  // Without the unit a small mesh gets a note; a Y-up mesh read Z-up is its side view.
  LoadNotes notes;
  readMeshSilhouette(write("small.obj", rewritten(mm, 0.02, true)), MeshUnits{0, 'y'}, &notes);
  ASSERT_EQ(notes.lines.size(), 1u);
  EXPECT_EQ(notes.lines[0], "only 2.2 mm across: if the file is in metres, pass --mesh-unit m");
  const Contour side = readMeshSilhouette(write("side.obj", rewritten(mm, 1, true)), nullptr);
  EXPECT_NEAR(side.area_mm2, 110 * 20, 0.02 * 2200);
}

}  // namespace
