// Contour -> ranked configurations for every built-in shape and every MPEG-7 silhouette in
// tests/data (image decoding excluded: contours are loaded before timing). Counters show where
// the time goes: regions, triplets tried, grasps, configurations.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "gripsim/io/shape_source.hpp"
#include "gripsim/ranking.hpp"

namespace {

void rankShape(benchmark::State& state, gripsim::Contour contour) {
  gripsim::Ranking r;
  for (auto _ : state) {
    r = gripsim::rankContour(contour);
    benchmark::DoNotOptimize(r.configs.data());
  }
  state.counters["vertices"] = static_cast<double>(contour.vertices.size());
  state.counters["regions"] = static_cast<double>(r.regions.size());
  state.counters["triplets"] = static_cast<double>(r.grasp_counts.triplets_tried);
  state.counters["grasps"] = static_cast<double>(r.grasps.size());
  state.counters["configs"] = static_cast<double>(r.configs.size());
}

void registerShapes() {
  for (const std::string& name : gripsim::io::builtinShapeNames())
    benchmark::RegisterBenchmark(("rank/builtin/" + name).c_str(), rankShape, gripsim::io::builtinShape(name))
        ->Unit(benchmark::kMicrosecond);
  namespace fs = std::filesystem;
  std::vector<fs::path> images;
  for (const auto& e : fs::directory_iterator(fs::path(GRIPSIM_TEST_DATA) / "mpeg7"))
    if (e.path().extension() == ".png") images.push_back(e.path());
  std::sort(images.begin(), images.end());
  for (const fs::path& p : images) {
    gripsim::io::ImageScale scale;
    scale.size_mm = 150;  // a graspable size; MPEG-7 has no physical scale
    const gripsim::Contour c = gripsim::io::readSilhouetteImage(p.string(), scale, nullptr);
    benchmark::RegisterBenchmark(("rank/mpeg7/" + p.stem().string()).c_str(), rankShape, c)
        ->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  registerShapes();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
