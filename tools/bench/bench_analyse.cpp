// The full `gripsim analyse` computation of one built-in shape (the goal: well under a second
// on one core): ranking, correlation, grasp-vs-configuration summary, parameter changes,
// twenty stability trials, clustering and the epsilon of every configuration.
// Results: results/bench/bench_analyse.csv (see tools/bench.sh or the README).
#include <benchmark/benchmark.h>

#include "gripsim/analysis.hpp"
#include "gripsim/epsilon.hpp"
#include "gripsim/io/shape_source.hpp"

using namespace gripsim;

namespace {

void fullAnalysis(benchmark::State& state, const std::string& shape) {
  const Contour c = io::builtinShape(shape);
  std::size_t configs = 0;
  for (auto _ : state) {
    const Ranking r = rankContour(c);
    benchmark::DoNotOptimize(criteriaCorrelation(r));
    benchmark::DoNotOptimize(graspConfigSummary(r));
    benchmark::DoNotOptimize(parameterChanges(r, thesisParameterVariants(r.params), 10));
    StabilityParams sp;  // 20 trials
    benchmark::DoNotOptimize(stabilityAnalysis(r, sp));
    benchmark::DoNotOptimize(clusterGrasps(r));
    benchmark::DoNotOptimize(clusterConfigurations(r));
    for (const auto& rc : r.configs) benchmark::DoNotOptimize(configurationEpsilon(rc.config, c, 0.4));
    configs = r.configs.size();
  }
  state.counters["configs"] = double(configs);
}

void stabilityOnly(benchmark::State& state, const std::string& shape) {
  const Ranking r = rankContour(io::builtinShape(shape));
  StabilityParams sp;
  for (auto _ : state) benchmark::DoNotOptimize(stabilityAnalysis(r, sp));
}

void epsilonOnly(benchmark::State& state, const std::string& shape) {
  const Ranking r = rankContour(io::builtinShape(shape));
  for (auto _ : state)
    for (const auto& rc : r.configs) benchmark::DoNotOptimize(configurationEpsilon(rc.config, r.contour, 0.4));
  state.counters["configs"] = double(r.configs.size());
}

}  // namespace

BENCHMARK_CAPTURE(fullAnalysis, duck, std::string("duck"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(fullAnalysis, shazia, std::string("shazia"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(fullAnalysis, bridge, std::string("bridge"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(fullAnalysis, rabbit, std::string("rabbit"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(stabilityOnly, duck, std::string("duck"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(epsilonOnly, duck, std::string("duck"))->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
