// Whole-trial rate for the side-by-side run with the physics anchor
// (tools/bench_physics_speed.sh): each built-in shape's rank-1 configuration under the default
// TrialConditions and PhysicsSettings, ROUNDS rounds on one thread. Prints Markdown: trials per
// core-second (process CPU time; median, min, max over rounds), the median share of each
// phase in a round's wall time, steps and simulated seconds per trial, and the settings.
// With --profile it prints instead where the steps spend their time, phase by phase
// (step_profile.hpp): the engine's collision detection, constraint building and solver, the
// rest of its step, and the protocol's own code, with contacts and constraint rows per step.
// Usage: bench_trial_rate [ROUNDS=5] [ENGINE=bullet|mujoco] [--profile]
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
#include "gripsim/physics/step_profile.hpp"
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
  std::vector<StepProfile> phase_profile;  // likewise
  long steps = 0, successes = 0;
  double simulated_s = 0;
};

Round runRound(const std::vector<Case>& cases, const TrialConditions& cond, const PhysicsSettings& physics) {
  Round r;
  r.phase_s.assign(trialPhaseNames().size(), 0.0);
  r.phase_profile.assign(trialPhaseNames().size(), StepProfile{});
  const double cpu0 = clockSeconds(CLOCK_PROCESS_CPUTIME_ID), wall0 = clockSeconds(CLOCK_MONOTONIC);
  for (const auto& c : cases) {
    const TrialResult t = runTrial(c.contour, c.config, cond, physics);
    for (std::size_t i = 0; i < r.phase_s.size(); ++i) {
      r.phase_s[i] += t.phase_wall_s[i];
      r.phase_profile[i] += t.phase_profile[i];
    }
    r.steps += t.steps;
    r.simulated_s += t.simulated_s;
    r.successes += t.success ? 1 : 0;
  }
  r.cpu_s = clockSeconds(CLOCK_PROCESS_CPUTIME_ID) - cpu0;
  r.wall_s = clockSeconds(CLOCK_MONOTONIC) - wall0;
  return r;
}

std::string text(const CellValue& v) {
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  if (const auto* n = std::get_if<long long>(&v)) return std::to_string(*n);
  std::ostringstream o;
  o << std::get<double>(v);
  return o.str();
}

// The profile over every round's trials: per phase, ms per trial in the engine's stages and
// in the protocol's own code (the phase's wall time outside the engine's step), and contacts
// and rows per step.
void printProfile(const std::vector<Round>& rs, std::size_t trials, EngineKind engine) {
  const double n = static_cast<double>(trials * rs.size());
  std::printf("Profile (%s, %zu trials): ms per trial\n\n", engineName(engine), trials * rs.size());
  std::printf("| phase | wall | engine step | collision | constraint rows | solver | rest of step | protocol | "
              "steps | contacts per step | rows per step |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  StepProfile all;
  double all_wall = 0;
  const auto line = [n](const char* name, double wall_s, const StepProfile& p) {
    const double per_step = p.steps > 0 ? 1.0 / static_cast<double>(p.steps) : 0;
    std::printf("| %s | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.0f | %.1f | %.1f |\n", name, 1e3 * wall_s / n,
                1e3 * p.step_s / n, 1e3 * p.collision_s / n, 1e3 * p.constraints_s / n, 1e3 * p.solver_s / n,
                1e3 * (p.step_s - p.collision_s - p.constraints_s - p.solver_s) / n, 1e3 * (wall_s - p.step_s) / n,
                static_cast<double>(p.steps) / n, static_cast<double>(p.contacts) * per_step,
                static_cast<double>(p.rows) * per_step);
  };
  for (std::size_t i = 0; i < trialPhaseNames().size(); ++i) {
    StepProfile p;
    double wall = 0;
    for (const auto& r : rs) {
      p += r.phase_profile[i];
      wall += r.phase_s[i];
    }
    all += p;
    all_wall += wall;
    line(trialPhaseNames()[i], wall, p);
  }
  line("**trial**", all_wall, all);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  const bool profile = !args.empty() && args.back() == "--profile";
  if (profile) args.pop_back();
  const int rounds = !args.empty() ? std::atoi(args[0].c_str()) : 5;
  const auto engine = parseEngine(args.size() > 1 ? args[1] : "bullet");
  if (args.size() > 2 || rounds < 1 || !engine) {
    std::fprintf(stderr, "usage: %s [ROUNDS >= 1] [ENGINE = bullet | mujoco] [--profile]\n", argv[0]);
    return 2;
  }
  if (profile) enableStepProfiling();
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
  if (profile) {
    printProfile(rs, cases.size(), *engine);
    return 0;
  }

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
    const CellValue cell = f.get(physics);
    const std::string v = f.type == FieldType::Boolean ? (std::get<long long>(cell) ? "true" : "false") : text(cell);
    std::printf("| %s | %s |\n", f.name.c_str(), v.empty() ? "(default)" : v.c_str());
  }
  for (const auto& f : conditionColumns()) std::printf("| %s | %s |\n", f.name.c_str(), text(f.get(cond)).c_str());
  return 0;
}
