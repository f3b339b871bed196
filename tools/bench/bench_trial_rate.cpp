// Whole-trial rate for the side-by-side run with the physics anchor
// (tools/bench_physics_speed.sh): each built-in shape's rank-1 configuration under the default
// TrialConditions and PhysicsSettings, ROUNDS rounds on one thread. Prints Markdown: trials per
// core-second (process CPU time; median, min, max over rounds), the median share of each
// phase in a round's wall time, steps and simulated seconds per trial, and the settings.
// Usage: bench_trial_rate [ROUNDS=5] [ENGINE=bullet|mujoco]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <sstream>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "gripsim/io/shape_source.hpp"
#include "gripsim/physics/trial.hpp"
#include "gripsim/physics/trial_fields.hpp"
#include "gripsim/ranking.hpp"

using namespace gripsim;
using namespace gripsim::physics;

namespace {

struct Case {
  std::string shape;
  Contour contour;
  Configuration config;
};

// The defaults, as `gripsim simulate` without physics flags, but for the in-plane disturbance
// phase: the issue measures speed without it.
PhysicsSettings benchSettings(EngineKind engine) {
  PhysicsSettings p;
  p.disturbance = false;
  p.engine = engine;
  return p;
}

double clockSeconds(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Round {
  double cpu_s = 0, wall_s = 0;
  std::vector<double> phase_s;  // summed over the round's trials, one per trialPhaseNames()
  long steps = 0, successes = 0;
  double simulated_s = 0;
};

Round runRound(const std::vector<Case>& cases, const TrialConditions& cond, const PhysicsSettings& physics) {
  Round r;
  r.phase_s.assign(trialPhaseNames().size(), 0.0);
  const double cpu0 = clockSeconds(CLOCK_PROCESS_CPUTIME_ID), wall0 = clockSeconds(CLOCK_MONOTONIC);
  for (const auto& c : cases) {
    const TrialResult t = runTrial(c.contour, c.config, cond, physics);
    for (std::size_t i = 0; i < r.phase_s.size(); ++i) r.phase_s[i] += t.phase_wall_s[i];
    r.steps += t.steps;
    r.simulated_s += t.simulated_s;
    r.successes += t.success ? 1 : 0;
  }
  r.cpu_s = clockSeconds(CLOCK_PROCESS_CPUTIME_ID) - cpu0;
  r.wall_s = clockSeconds(CLOCK_MONOTONIC) - wall0;
  return r;
}

std::string text(const FieldValue& v) {
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  if (const auto* n = std::get_if<long long>(&v)) return std::to_string(*n);
  std::ostringstream o;
  o << std::get<double>(v);
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 5;
  const auto engine = parseEngine(argc > 2 ? argv[2] : "bullet");
  if (argc > 3 || rounds < 1 || !engine) {
    std::fprintf(stderr, "usage: %s [ROUNDS >= 1] [ENGINE = bullet | mujoco]\n", argv[0]);
    return 2;
  }
  const TrialConditions cond;
  const PhysicsSettings physics = benchSettings(*engine);
  std::vector<Case> cases;
  for (const auto& s : io::builtinShapeNames()) {
    Case c{s, io::builtinShape(s), {}};
    c.config = rankContour(c.contour).best().config;
    cases.push_back(std::move(c));
  }
  // One untimed trial loads and caches the hand description.
  runTrial(cases[0].contour, cases[0].config, cond, physics);
  std::vector<Round> rs;
  for (int i = 0; i < rounds; ++i) rs.push_back(runRound(cases, cond, physics));

  const double n = static_cast<double>(cases.size());
  std::vector<double> cpu_rate, wall_rate;
  for (const auto& r : rs) {
    cpu_rate.push_back(n / r.cpu_s);
    wall_rate.push_back(n / r.wall_s);
  }
  std::printf("gripsim trial (%s): %zu built-in shapes, rank-1 configuration each, %d rounds (+1 warm-up trial), "
              "one thread\n\n",
              engineName(*engine), cases.size(), rounds);
  std::printf("| measure | median | min | max |\n|---|---|---|---|\n");
  const auto row = [](const char* name, const std::vector<double>& v) {
    std::printf("| %s | %.2f | %.2f | %.2f |\n", name, median(v), *std::min_element(v.begin(), v.end()),
                *std::max_element(v.begin(), v.end()));
  };
  row("trials per core-second", cpu_rate);
  row("trials per wall-second", wall_rate);
  // The trials are deterministic: steps, simulated time and successes are the same every round.
  const Round& first = rs.front();
  std::printf("| steps per trial | %.0f | | |\n", static_cast<double>(first.steps) / n);
  std::printf("| simulated s per trial | %.3f | | |\n", first.simulated_s / n);
  std::printf("| successes per round | %ld / %zu | | |\n\n", first.successes, cases.size());

  std::printf("| phase | share of wall time (median) | ms per trial (median) |\n|---|---|---|\n");
  for (std::size_t i = 0; i < trialPhaseNames().size(); ++i) {
    std::vector<double> share, ms;
    for (const auto& r : rs) {
      double total = 0;
      for (double s : r.phase_s) total += s;
      share.push_back(r.phase_s[i] / total);
      ms.push_back(1e3 * r.phase_s[i] / n);
    }
    std::printf("| %s | %.1f %% | %.1f |\n", trialPhaseNames()[i], 100 * median(share), median(ms));
  }

  std::printf("\n| setting | value |\n|---|---|\n");
  for (const auto& f : physicsFields()) {
    std::ostringstream v;
    v << std::boolalpha;
    std::visit([&](auto member) {
      if constexpr (std::is_same_v<decltype(physics.*member), const EngineKind&>) v << engineName(physics.*member);
      else v << physics.*member;
    }, f.member);
    std::printf("| %s | %s |\n", f.name, v.str().empty() ? "(default)" : v.str().c_str());
  }
  for (const auto& f : conditionFields()) std::printf("| %s | %s |\n", f.name.c_str(), text(f.get(cond)).c_str());
  return 0;
}
