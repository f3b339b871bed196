// The OSMesa renderer: a fixed scene against a committed reference image, failures that are
// reported rather than thrown, PNG output of the asked size, all with no DISPLAY set.
#include "gripsim/render/renderer.hpp"
#include "gripsim/error.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace fs = std::filesystem;
using namespace gripsim::render;
using gripsim::io::Image;

namespace {

const std::string kReference = std::string(GRIPSIM_TEST_DATA) + "/render/box_on_table.png";

class RendererTest : public ::testing::Test {
protected:
  void SetUp() override {
    ::unsetenv("DISPLAY");  // the renderer must not need an X server
    dir_ = gripsim::testing::processTempDir() / "renderer";
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// A red 60 x 40 x 30 mm box standing on the table, seen obliquely by a fixed camera.
RenderScene boxScene() {
  RenderScene scene;
  SceneItem box;
  box.mesh = makeBoxMesh({60, 40, 30});
  box.world_from_mesh[12] = 0;
  box.world_from_mesh[13] = 0;
  box.world_from_mesh[14] = 15;  // bottom face on z = 0
  box.colour = {0.85f, 0.25f, 0.2f};
  scene.items.push_back(box);
  return scene;
}
Camera fixedCamera() {
  Camera cam;
  cam.eye_mm = {150, -220, 170};
  cam.target_mm = {0, 0, 12};
  cam.up = {0, 0, 1};
  cam.fov_y_deg = 35;
  return cam;
}

const std::uint8_t* pixel(const Image& im, int x, int y) { return &im.rgb[(std::size_t(y) * im.width + x) * 3]; }

// Fraction of pixels whose largest channel difference exceeds `levels`.
double differingFraction(const Image& a, const Image& b, int levels) {
  long n = 0;
  for (std::size_t i = 0; i < a.rgb.size(); i += 3) {
    int d = 0;
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a.rgb[i + c]) - int(b.rgb[i + c])));
    n += d > levels;
  }
  return double(n) / (a.width * a.height);
}

bool reddish(const std::uint8_t* p) { return p[0] > 1.5 * p[1] && p[0] > 1.5 * p[2] && p[0] > 60; }

}  // namespace

TEST_F(RendererTest, FixedSceneMatchesCommittedReference) {
  ASSERT_EQ(std::getenv("DISPLAY"), nullptr);
  Renderer renderer(320, 240, 4);  // multisampled
  ASSERT_TRUE(renderer.ok()) << renderer.failure();
  const RenderResult r = renderer.render(boxScene(), fixedCamera());
  ASSERT_TRUE(r.ok) << r.failure;
  ASSERT_EQ(r.image.width, 320);
  ASSERT_EQ(r.image.height, 240);

  // Regenerate with GRIPSIM_UPDATE_REFERENCE=1 after a deliberate change of the look.
  if (std::getenv("GRIPSIM_UPDATE_REFERENCE")) {
    gripsim::io::writePng(r.image, kReference, gripsim::io::PngCompression::FastRle);
  }
  const Image ref = gripsim::io::readImage(kReference);
  ASSERT_EQ(ref.width, 320);
  ASSERT_EQ(ref.height, 240);
  EXPECT_LE(differingFraction(r.image, ref, 16), 0.03);
  // Without multisampling only the edges change.
  Renderer plain(320, 240, 1);
  const RenderResult p = plain.render(boxScene(), fixedCamera());
  ASSERT_TRUE(p.ok) << p.failure;
  EXPECT_LE(differingFraction(p.image, ref, 16), 0.03);
  EXPECT_GT(differingFraction(p.image, ref, 0), 0.0);  // but they do change: MSAA is on above

  // The comparison can fail: the same table without the box differs in many pixels.
  RenderScene empty = boxScene();
  empty.items.clear();
  empty.markers.push_back({Marker::Kind::Point, {0, 0, 15}, {0, 0, 0}, {0, 0, 0}, 0.5});  // same framing bounds
  const RenderResult e = renderer.render(empty, fixedCamera());
  ASSERT_TRUE(e.ok) << e.failure;
  EXPECT_GT(differingFraction(e.image, ref, 16), 0.05);
}

TEST_F(RendererTest, BoxAppearsWhereTheCameraLooks) {
  Renderer renderer(320, 240);
  const RenderResult r = renderer.render(boxScene(), fixedCamera());
  ASSERT_TRUE(r.ok) << r.failure;
  // The camera's target is on the box: the image centre is box-coloured; the corners are not.
  EXPECT_TRUE(reddish(pixel(r.image, 160, 120)));
  EXPECT_FALSE(reddish(pixel(r.image, 2, 2)));
  EXPECT_FALSE(reddish(pixel(r.image, 317, 237)));
  // Shading: the box's faces differ in brightness (two lights, not a flat silhouette).
  int lo = 255, hi = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x)
      if (reddish(pixel(r.image, x, y))) lo = std::min(lo, int(pixel(r.image, x, y)[0])), hi = std::max(hi, int(pixel(r.image, x, y)[0]));
  EXPECT_GT(hi - lo, 30);
}

TEST_F(RendererTest, PresetCamerasFrameTheScene) {
  const RenderScene scene = boxScene();
  Vec3d lo, hi;
  scene.bounds(&lo, &hi);
  EXPECT_NEAR(lo[2], 0, 1e-4);
  EXPECT_NEAR(hi[0], 30, 1e-4);
  Renderer renderer(320, 240);
  for (const char* name : {"top", "oblique", "side"}) {
    CameraPreset preset;
    ASSERT_TRUE(parseCameraPreset(name, &preset));
    const RenderResult r = renderer.render(scene, Camera::framing(preset, lo, hi, 320.0 / 240));
    ASSERT_TRUE(r.ok) << name << ": " << r.failure;
    // The box is visible, large, and entirely inside the frame (no box pixel on the border).
    long box = 0, border = 0;
    for (int y = 0; y < 240; ++y)
      for (int x = 0; x < 320; ++x) {
        const bool red = reddish(pixel(r.image, x, y));
        box += red;
        border += red && (x == 0 || y == 0 || x == 319 || y == 239);
      }
    EXPECT_GT(box, 320 * 240 / 10) << name;
    EXPECT_EQ(border, 0) << name;
  }
  CameraPreset p;
  EXPECT_FALSE(parseCameraPreset("front", &p));
}

TEST_F(RendererTest, BadSizeIsAMarkedFailureNotACrash) {
  for (auto [w, h] : {std::pair{0, 480}, std::pair{640, -3}, std::pair{100000, 10}}) {
    Renderer renderer(w, h);
    EXPECT_FALSE(renderer.ok());
    EXPECT_NE(renderer.failure().find("size"), std::string::npos) << renderer.failure();
    const RenderResult r = renderer.render(boxScene(), fixedCamera());
    EXPECT_FALSE(r.ok);
    EXPECT_FALSE(r.failure.empty());
    EXPECT_TRUE(r.image.empty());
  }
  // A degenerate camera fails that render only; the renderer stays usable.
  Renderer renderer(64, 48);
  Camera bad = fixedCamera();
  bad.eye_mm = bad.target_mm;
  EXPECT_FALSE(renderer.render(boxScene(), bad).ok);
  EXPECT_TRUE(renderer.render(boxScene(), fixedCamera()).ok);
}

TEST_F(RendererTest, PngIsWrittenAtomicallyAndDecodesAtTheAskedSize) {
  Renderer renderer(200, 150);
  const RenderResult r = renderer.render(boxScene(), fixedCamera());
  ASSERT_TRUE(r.ok) << r.failure;
  const std::string path = (dir_ / "box.png").string();
  gripsim::io::writePng(r.image, path, gripsim::io::PngCompression::FastRle);  // the renders' compression
  const Image back = gripsim::io::readImage(path);
  EXPECT_EQ(back.width, 200);
  EXPECT_EQ(back.height, 150);
  EXPECT_EQ(back.rgb, r.image.rgb);  // PNG is lossless
  // Nothing but the PNG is left in the directory (the temporary file was renamed).
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    files += 1;
    EXPECT_EQ(entry.path().filename(), "box.png");
  }
  EXPECT_EQ(files, 1);

  // An unwritable destination, or no image, is an InputError naming the file (a folder under
  // /proc: even for root).
  const auto why = [&](const std::string& p, const Image& im) -> std::string {
    try {
      gripsim::io::writePng(im, p, gripsim::io::PngCompression::FastRle);
    } catch (const gripsim::InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(why("/proc/gripsim_missing/x.png", r.image).find("gripsim_missing"), std::string::npos);
  EXPECT_NE(why(path, Image{}).find("no image to write"), std::string::npos);
}

TEST(RenderMesh, NormalsAreSharpOnABoxAndSmoothOnASphere) {
  const auto box = makeBoxMesh({2, 4, 6});
  ASSERT_EQ(box->triangleCount(), 12u);
  for (std::size_t i = 0; i < box->normals.size(); ++i) {
    const auto& n = box->normals[i];
    // Each corner's normal is its face's axis: one component +-1, the others 0.
    EXPECT_NEAR(std::abs(n[0]) + std::abs(n[1]) + std::abs(n[2]), 1.0, 1e-6);
    const auto& p = box->positions_mm[i];
    EXPECT_GT(n[0] * p[0] + n[1] * p[1] + n[2] * p[2], 0);  // outward
  }
  EXPECT_FLOAT_EQ(box->max_mm[2], 3.f);
  const auto sphere = makeSphereMesh(10.0, 24);
  for (std::size_t i = 0; i < sphere->normals.size(); ++i) {
    const auto& n = sphere->normals[i];
    const auto& p = sphere->positions_mm[i];
    EXPECT_GT((n[0] * p[0] + n[1] * p[1] + n[2] * p[2]) / 10.0, 0.97);  // nearly radial
  }
  // Out-of-range indices and degenerate triangles are dropped; metres scale to mm.
  const auto m = makeRenderMesh({{0, 0, 0}, {0.001f, 0, 0}, {0, 0.001f, 0}}, {{0, 1, 2}, {0, 1, 7}, {0, 0, 1}}, 1000.0);
  ASSERT_EQ(m->triangleCount(), 1u);
  EXPECT_NEAR(m->max_mm[0], 1.0, 1e-5);
}
