// Shape sources: the embedded built-in shapes and the dispatch of SHAPE by name and extension.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "contour_measures.hpp"
#include "gripsim/error.hpp"
#include "gripsim/io/shape_source.hpp"
#include "scratch_dir.hpp"

namespace fs = std::filesystem;
using gripsim::Contour;
using gripsim::InputError;
using namespace gripsim::io;

using gripsim::testing::longestSide;
namespace {

const fs::path kObjects = fs::path(GRIPSIM_TEST_DATA) / ".." / ".." / "models" / "objects";
const std::string kApple = std::string(GRIPSIM_TEST_DATA) + "/mpeg7/apple-1.png";

std::string problemOf(const std::string& shape, const ImageScale& scale = {}) {
  try {
    loadShape(shape, scale, nullptr);
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), shape);
    return e.problem();
  }
  return "";
}

using ShapeSource = gripsim::testing::ScratchDirTest;

TEST_F(ShapeSource, BuiltinNamesAreTheEmbeddedModelFiles) {
  const std::vector<std::string> names = builtinShapeNames();
  ASSERT_FALSE(names.empty()) << "no built-in shapes were embedded from models/objects";
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(kObjects))
    if (e.path().extension() == ".txt") files.insert(e.path().stem().string());
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()), files);
}

TEST_F(ShapeSource, EveryBuiltinShapeLoadsAtAGraspableSize) {
  for (const std::string& name : builtinShapeNames()) {
    EXPECT_TRUE(isBuiltinShape(name));
    EXPECT_FALSE(builtinShapeDescription(name).empty()) << name << " has no description line";
    EXPECT_EQ(builtinShapeDescription(name).front() == ' ', false) << name;
    const Contour c = builtinShape(name);
    EXPECT_EQ(c.name, name);
    EXPECT_GT(c.area_mm2, 0) << name;
    EXPECT_GE(longestSide(c), 40) << name;
    EXPECT_LE(longestSide(c), 200) << name;
    const Contour via_load = loadShape(name, {}, nullptr);
    EXPECT_EQ(via_load.vertices, c.vertices) << name;
  }
}

TEST_F(ShapeSource, DescriptionIsTheFirstCommentLine) {
  const std::string name = builtinShapeNames().at(0);
  std::ifstream in(kObjects / (name + ".txt"));
  std::string first;
  std::getline(in, first);
  ASSERT_EQ(first.rfind("# ", 0), 0u) << "models/objects/" << name << ".txt starts with a comment";
  EXPECT_EQ(builtinShapeDescription(name), first.substr(2));
}

TEST_F(ShapeSource, UnknownBuiltinName) {
  EXPECT_FALSE(isBuiltinShape("no-such-shape"));
  try {
    builtinShape("no-such-shape");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "no-such-shape: not a built-in shape (gripsim shapes lists them)");
  }
  EXPECT_THROW(builtinShapeDescription("no-such-shape"), InputError);
}

TEST_F(ShapeSource, DispatchesByExtensionIgnoringCase) {
  const std::string square = "0 0\n40 0\n40 40\n0 40\n";
  for (const char* name : {"a.txt", "b.CSV", "c.contour", "d.Txt"})
    EXPECT_NEAR(loadShape(write(name, square), {}, nullptr).area_mm2, 1600, 1e-9) << name;

  std::ifstream in(kApple, std::ios::binary);
  const std::string png((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const Contour img = loadShape(write("apple.PNG", png), ImageScale{0, 120}, nullptr);
  EXPECT_NEAR(longestSide(img), 120, 1.2);

  const std::string tri =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n100 0 0\n0 60 0\n3 0 1 2\n";
  EXPECT_NEAR(loadShape(write("tri.PLY", tri), {}, nullptr).area_mm2, 3000, 30);
}

TEST_F(ShapeSource, ScaleIsOnlyForImages) {
  LoadNotes notes;
  loadShape(builtinShapeNames().at(0), ImageScale{0, 100}, &notes);
  ASSERT_EQ(notes.lines.size(), 1u);
  EXPECT_EQ(notes.lines[0], "--mm-per-px and --size-mm ignored: only images need a scale");
  EXPECT_EQ(problemOf(kApple), "needs --mm-per-px or --size-mm (an image has no scale)");
}

TEST_F(ShapeSource, BadShapes) {
  const std::string missing = (dir_ / "nothing.txt").string();
  EXPECT_EQ(problemOf(missing), "no such file or built-in shape (gripsim shapes lists them)");
  EXPECT_EQ(problemOf("dcuk"), "no such file or built-in shape (gripsim shapes lists them)");
  EXPECT_EQ(problemOf(dir_.string()), "is a directory, not a shape file");
  const std::string accepted =
      ": contour files .txt .csv .contour, images .png .jpg .jpeg .bmp .pgm .ppm .tif .tiff, "
      "meshes .stl .obj .ply .gltf .glb .off";
  EXPECT_EQ(problemOf(write("shape.gif", "GIF89a")), "unknown file type '.gif'" + accepted);
  EXPECT_EQ(problemOf(write("shape", "0 0\n1 0\n0 1\n")), "no file extension" + accepted);
  try {
    loadShape("", {}, nullptr);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "SHAPE: empty shape name");
  }
  // Errors of the adapters come through unchanged, naming the file.
  const std::string bad = write("bad.csv", "0,0\n1,zz\n");
  EXPECT_EQ(problemOf(bad), "line 2: 'zz' is not a number");
}

}  // namespace
