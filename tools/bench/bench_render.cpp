// Frames per second of the OSMesa renderer at 640x480 for a typical snapshot scene (a hand
// and an object, about 20k triangles), with and without PNG encoding, on one core; and the
// real duck snapshot (URDF hand meshes) including PNG encoding.
// Results: results/bench/bench_render.json (see results/bench/README.md).
#include <benchmark/benchmark.h>

#include <cmath>

#include "gripsim/io/raster.hpp"
#include "gripsim/io/shape_source.hpp"
#include "gripsim/ranking.hpp"
#include "gripsim/render/renderer.hpp"
#include "gripsim/render/snapshot.hpp"

using namespace gripsim::physics;
using namespace gripsim::render;

namespace {

// A prism of a wavy 240-vertex outline, 50 mm high (the object), fan caps.
std::shared_ptr<const RenderMesh> objectMesh() {
  const int n = 240;
  std::vector<Vec3f> v;
  std::vector<std::array<unsigned, 3>> t;
  for (int z = 0; z < 2; ++z)
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * i / n, r = 45 + 8 * std::sin(3 * a);
      v.push_back({float(r * std::cos(a)), float(r * std::sin(a)), float(50 * z)});
    }
  v.push_back({0, 0, 0});
  v.push_back({0, 0, 50});
  for (unsigned i = 0; i < unsigned(n); ++i) {
    const unsigned j = (i + 1) % n;
    t.push_back({i, j, n + j});
    t.push_back({i, n + j, n + i});
    t.push_back({2u * n, j, i});
    t.push_back({2u * n + 1, n + i, n + j});
  }
  return makeRenderMesh(v, t);
}

Mat4d scaledAt(double sx, double sy, double sz, double x, double y, double z) {
  return {sx, 0, 0, 0, 0, sy, 0, 0, 0, 0, sz, 0, x, y, z, 1};
}

// The hand stand-in: a palm and six finger links (ellipsoids), about the Barrett's size and
// triangle count (the URDF meshes are about 2-3k triangles a link).
RenderScene typicalScene() {
  RenderScene s;
  s.items.push_back({objectMesh(), identityMat4(), {0.93f, 0.58f, 0.22f}});
  const auto link = makeSphereMesh(1.0, 56);  // about 3k triangles
  const Rgb hand{0.55f, 0.60f, 0.70f};
  s.items.push_back({link, scaledAt(45, 45, 40, 0, 0, 150), hand});
  for (int f = 0; f < 3; ++f) {
    const double a = 2 * M_PI * f / 3, c = std::cos(a), si = std::sin(a);
    s.items.push_back({link, scaledAt(12, 12, 35, 58 * c, 58 * si, 95), hand});
    s.items.push_back({link, scaledAt(10, 10, 28, 52 * c, 52 * si, 40), hand});
  }
  s.markers.push_back({Marker::Kind::Arrow, {-80, 0, 25}, {-47, 0, 25}, {0.95f, 0.85f, 0.1f}, 2.0});
  return s;
}

long triangles(const RenderScene& s) {
  long n = 0;
  for (const auto& i : s.items) n += long(i.mesh->triangleCount());
  return n;
}

Camera cameraFor(const RenderScene& s, CameraPreset p, int w, int h) {
  Vec3d lo, hi;
  s.bounds(&lo, &hi);
  return Camera::framing(p, lo, hi, double(w) / h);
}

void BM_Render(benchmark::State& state) {
  const int w = int(state.range(0)), h = int(state.range(1));
  Renderer r(w, h, int(state.range(2)));  // samples per pixel
  const RenderScene s = typicalScene();
  const Camera cam = cameraFor(s, CameraPreset::Oblique, w, h);
  for (auto _ : state) {
    RenderResult res = r.render(s, cam);
    if (!res.ok) state.SkipWithError(res.failure.c_str());
    benchmark::DoNotOptimize(res.image.rgb.data());
  }
  state.counters["triangles"] = double(triangles(s));
  state.counters["fps"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_RenderAndPng(benchmark::State& state) {
  const int w = int(state.range(0)), h = int(state.range(1));
  Renderer r(w, h);
  const RenderScene s = typicalScene();
  const Camera cam = cameraFor(s, CameraPreset::Oblique, w, h);
  double bytes = 0;
  for (auto _ : state) {
    RenderResult res = r.render(s, cam);
    const auto png = gripsim::io::encodePng(res.image, gripsim::io::PngCompression::FastRle);
    bytes = double(png.size());
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["png_bytes"] = bytes;
  state.counters["fps"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_PngOnly(benchmark::State& state) {
  Renderer r(int(state.range(0)), int(state.range(1)));
  const RenderScene s = typicalScene();
  const RenderResult res = r.render(s, cameraFor(s, CameraPreset::Oblique, r.width(), r.height()));
  for (auto _ : state) benchmark::DoNotOptimize(gripsim::io::encodePng(res.image, gripsim::io::PngCompression::FastRle).data());
}

// The real thing: the duck's best grip at the "closed" moment of its trial, with the URDF
// hand's meshes and the contact overlays, as `gripsim snapshot` renders it.
void BM_DuckSnapshot(benchmark::State& state) {
  const gripsim::Ranking ranking = gripsim::rankContour(gripsim::io::builtinShape("duck"));
  const PhysicsSettings physics;
  const HandModel hand = loadHandModel(defaultHandUrdf());
  const SnapshotModels models = makeSnapshotModels(hand, ranking.contour, physics.object_height_mm);
  SnapshotOptions opts;
  opts.overlay_contacts = opts.overlay_planned = true;
  TrialSnapshotter snap(models, opts, ranking.best().config);
  runTrial(ranking.contour, ranking.best().config, TrialConditions{}, physics, snap.observer());
  const RenderScene scene = sceneOfMoment(models, snap.moments().at(1), &ranking.best().config, opts);
  Renderer r(640, 480, int(state.range(0)));
  const Camera cam = cameraFor(scene, CameraPreset::Oblique, 640, 480);
  for (auto _ : state) {
    RenderResult res = r.render(scene, cam);
    benchmark::DoNotOptimize(gripsim::io::encodePng(res.image, gripsim::io::PngCompression::FastRle).data());
  }
  state.counters["triangles"] = double(triangles(scene));
  state.counters["fps"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_DuckSnapshot)->Arg(4)->Arg(1)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_Render)->Args({640, 480, 4})->Args({640, 480, 2})->Args({640, 480, 1})->Args({1280, 960, 4})->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_RenderAndPng)->Args({640, 480})->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_PngOnly)->Args({640, 480})->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK_MAIN();
