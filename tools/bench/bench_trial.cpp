// Whole physics trials on the built-in shapes: trials per core-second (the goal: at least 10),
// simulated steps per second and the phase breakdown of a trial's wall time. Each shape's
// best-ranked configuration at mu 0.5, weight 1, no positioning error.
// Results: results/bench/bench_trial.json (median of repetitions), see results/bench/README.md.
#include <benchmark/benchmark.h>

#include <array>
#include <map>
#include <string>
#include <vector>

#include "gripsim/io/shape_source.hpp"
#include "gripsim/ranking.hpp"
#include "gripsim/physics/trial.hpp"

namespace {

struct Case {
  gripsim::Contour contour;
  gripsim::Configuration config;
};

// Ranked once per process: the benchmark times the physics only.
const Case& caseOf(const std::string& shape) {
  static std::map<std::string, Case> cases;
  auto it = cases.find(shape);
  if (it == cases.end()) {
    Case c;
    c.contour = gripsim::io::builtinShape(shape);
    c.config = gripsim::rankContour(c.contour).best().config;
    it = cases.emplace(shape, std::move(c)).first;
  }
  return it->second;
}

void report(benchmark::State& state, long trials, long steps, double simulated_s,
            const std::array<double, 8>& phase_s, long successes) {
  state.counters["trials_per_core_s"] = benchmark::Counter(double(trials), benchmark::Counter::kIsRate);
  state.counters["steps_per_core_s"] = benchmark::Counter(double(steps), benchmark::Counter::kIsRate);
  state.counters["simulated_s_per_trial"] = simulated_s / double(trials);
  state.counters["success_rate"] = double(successes) / double(trials);
  for (std::size_t i = 0; i < phase_s.size(); ++i)
    state.counters[std::string("ms_") + gripsim::physics::trialPhaseNames()[i]] = 1e3 * phase_s[i] / double(trials);
}

void runCases(benchmark::State& state, const std::vector<std::string>& shapes) {
  const gripsim::physics::PhysicsSettings physics;
  gripsim::physics::TrialConditions cond;
  for (const auto& s : shapes) caseOf(s);
  // One untimed trial loads and caches the hand description.
  gripsim::physics::runTrial(caseOf(shapes[0]).contour, caseOf(shapes[0]).config, cond, physics);
  long trials = 0, steps = 0, successes = 0;
  double simulated_s = 0;
  std::array<double, 8> phase_s{};
  for (auto _ : state) {
    for (const auto& s : shapes) {
      const auto r = gripsim::physics::runTrial(caseOf(s).contour, caseOf(s).config, cond, physics);
      ++trials;
      steps += r.steps;
      simulated_s += r.simulated_s;
      successes += r.success ? 1 : 0;
      for (std::size_t i = 0; i < phase_s.size(); ++i) phase_s[i] += r.phase_wall_s[i];
      benchmark::DoNotOptimize(r.com_displacement_grasp_mm);
    }
  }
  report(state, trials, steps, simulated_s, phase_s, successes);
}

void BM_TrialAllShapes(benchmark::State& state) { runCases(state, gripsim::io::builtinShapeNames()); }
BENCHMARK(BM_TrialAllShapes)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_Trial(benchmark::State& state, const std::string& shape) { runCases(state, {shape}); }

}  // namespace

int main(int argc, char** argv) {
  for (const auto& s : gripsim::io::builtinShapeNames())
    benchmark::RegisterBenchmark(("BM_Trial/" + s).c_str(), BM_Trial, s)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(3);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
