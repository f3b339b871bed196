// gripsim simulate: one physics trial of one ranked configuration (docs/design.md §Contract),
// printed as a table or, with --json, as one JSON object with units in the key names.
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "gripsim/error.hpp"
#include "gripsim/format.hpp"
#include "gripsim/physics/trial.hpp"
#include "gripsim/physics/trial_fields.hpp"
#include "gripsim/physics/trial_frontend.hpp"
#include "options.hpp"

namespace gripsim::cli {
namespace {

struct SimulateOptions {
  ShapeOptions shape;
  physics::TrialConditions conditions;  // --mu, --weight, --pos-error-mm, --yaw-error-deg (conditionFields)
  std::string config = "best";
  std::uint64_t seed = 1;
  bool json = false;
  int samples = 0;  // --samples K: the verdict over K perturbed trials; 0: one trial
  int jobs = 0;
  physics::PhysicsSettings physics;
  physics::ObjectSize object;              // --object-height-mm, --mass-kg, --density-kg-m3
  std::vector<std::string> physics_items;  // --physics KEY=VALUE
};

int configId(const Ranking& ranking, const std::string& text) {
  if (ranking.config_order.empty()) throw InputError(ranking.contour.name, "no feasible configuration to simulate");
  if (text == "best") return ranking.config_order.front();
  int id = -1;
  try {
    std::size_t used = 0;
    id = std::stoi(text, &used);
    if (used != text.size()) id = -1;
  } catch (const std::exception&) {
    id = -1;
  }
  if (id < 0 || id >= static_cast<int>(ranking.configs.size()))
    throw InputError("--config", "no configuration '" + text + "' (ids 0.." +
                                     std::to_string(ranking.configs.size() - 1) + " or best)");
  return id;
}

using physics::FieldType;

// A field's printed text: NaN (a finger that never touched) as "-", a negative time as the
// field's word for never ("none").
std::string printed(const physics::FieldInfo& f, const CellValue& v) {
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  if (const auto* n = std::get_if<long long>(&v)) return f.type == FieldType::Boolean ? (*n ? "yes" : "no") : std::to_string(*n);
  const double x = std::get<double>(v);
  if (!std::isfinite(x)) return "-";
  if (x < 0 && f.negative) return f.negative;
  return formatFixed(x, f.decimals);
}

std::string rowName(const physics::FieldInfo& f) {
  return f.unit.empty() ? f.label : f.label + " (" + f.unit + ")";
}

// "conditions: mu 0.5, weight 1, pos_error_mm 0, yaw_error_deg 0, seed 1" (physics::conditionColumns).
std::string conditionsLine(const physics::TrialConditions& c) {
  std::string line = "conditions:";
  for (const auto& f : physics::conditionColumns()) {
    const CellValue v = f.get(c);
    line += (&f == &physics::conditionColumns().front() ? " " : ", ") + f.name + " " +
            (f.type == FieldType::Real ? formatSignificant(std::get<double>(v), 3)
                                       : std::to_string(static_cast<std::uint64_t>(std::get<long long>(v))));
  }
  return line;
}

// The measures as rows (physics::resultFields): scalars first, empty texts left out, then one
// row per finger group.
void printTable(const std::string& shape, const RankedConfiguration& rc, const physics::TrialConditions& c,
                const physics::TrialResult& r) {
  std::printf("%s, configuration %d (rank %d, quality %.3f, %s, spread %.1f deg)\n", shape.c_str(), rc.config.id,
              rc.rank, rc.quality, rc.config.two_finger ? "two-finger" : "three-finger", rc.config.spread_rad * 180 / kPi);
  std::printf("%s\n\n", conditionsLine(c).c_str());
  std::vector<std::string> groups;
  std::map<std::string, std::array<std::string, 3>> finger_cells;
  std::map<std::string, std::string> group_rows;
  for (const auto& f : physics::resultFields()) {
    if (f.label.empty()) continue;
    const std::string text = printed(f, f.get(r));
    if (f.group.empty()) {
      if (!(f.type == FieldType::Text && text.empty())) std::printf("%-38s %s\n", rowName(f).c_str(), text.c_str());
      continue;
    }
    if (!group_rows.count(f.group)) groups.push_back(f.group);
    group_rows[f.group] = rowName(f);
    finger_cells[f.group][static_cast<std::size_t>(f.finger)] = text;
  }
  std::printf("\n%-38s %8s %8s %8s\n", "per finger", "F1", "F2", "F3");
  for (const auto& g : groups) {
    const auto& v = finger_cells[g];
    std::printf("%-38s %8s %8s %8s\n", group_rows[g].c_str(), v[0].c_str(), v[1].c_str(), v[2].c_str());
  }
}

// The sampled verdict: outcomes, the two rates with their intervals, the perturbation.
void printSampled(const std::string& shape, const RankedConfiguration& rc, const physics::TrialConditions& c,
                  const physics::SamplePerturbation& pert, const physics::SampledVerdict& v) {
  std::printf("%s, configuration %d (rank %d, quality %.3f, %s, spread %.1f deg)\n", shape.c_str(), rc.config.id,
              rc.rank, rc.quality, rc.config.two_finger ? "two-finger" : "three-finger", rc.config.spread_rad * 180 / kPi);
  std::printf("%s\n", conditionsLine(c).c_str());
  std::printf("%zu trials, each perturbed: palm %.3g mm and yaw %.3g deg (std dev, added), mu x (1 +- %.3g), "
              "mass x (1 +- %.3g)\n\n",
              v.trials.size(), pert.palm_mm, pert.yaw_deg, pert.mu_rel, pert.mass_rel);
  std::printf("outcomes: clean %d, held %d, dropped %d, unstable %d\n", v.outcomes[0], v.outcomes[1], v.outcomes[2],
              v.outcomes[3]);
  std::printf("%-16s %.3f  [%.3f, %.3f] (Wilson 95 %%)\n", "p_clean", v.clean.p, v.clean.lo, v.clean.hi);
  std::printf("%-16s %.3f  [%.3f, %.3f]\n", "p_held_or_clean", v.held_or_clean.p, v.held_or_clean.lo,
              v.held_or_clean.hi);
}

void run(SimulateOptions& o) {
  physics::TrialConditions cond = o.conditions;
  cond.seed = o.seed;
  if (const ParamProblem p = physics::conditionsProblem(cond); !p.empty()) throw InputError(flagOf("", p.field), p.problem);
  applyPhysicsOptions(o.physics_items, o.physics);
  if (const std::string problem = o.physics.validate(); !problem.empty()) throw InputError("physics", problem);

  const Ranking ranking = loadAndRank(o.shape);
  const RankedConfiguration& rc = ranking.configs[configId(ranking, o.config)];
  applyObjectSizeOptions(ranking.contour, o.object, o.physics);
  const std::string name = ranking.contour.name.empty() ? o.shape.shape : ranking.contour.name;
  if (o.samples > 0) {
    const physics::SamplePerturbation pert;
    const physics::SampledVerdict v = physics::runSampled(ranking.contour, rc.config, cond, o.physics, o.samples, pert, o.jobs);
    if (o.json) std::cout << physics::sampledJson(name, rc, cond, o.physics, pert, v).dump() << "\n";
    else printSampled(name, rc, cond, pert, v);
    return;
  }
  const physics::TrialResult r = physics::runTrial(ranking.contour, rc.config, cond, o.physics);
  if (o.json) std::cout << physics::trialJson(name, rc, cond, o.physics, r).dump() << "\n";
  else printTable(name, rc, cond, r);
}

}  // namespace

void addSimulateCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "simulate",
      "one physics trial of a ranked configuration: the Barrett hand closes on the extruded object, lifts, holds "
      "and shakes it (--mu, --weight and --pos-error-mm are the trial's; the ranking that names the "
      "configurations uses --select-mu, --select-weight, --select-pos-error-mm, the thesis's 0.4, 1, 2 by "
      "default, so ids match gripsim rank)");
  auto o = std::make_shared<SimulateOptions>();
  addShapeOptions(*cmd, o->shape, "select-");
  addWeightsOption(*cmd, o->shape);
  addConditionOptions(*cmd, o->conditions);
  cmd->add_option("--config", o->config, "configuration id (config_id of configurations.csv) or best")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of every random draw of the trial")->capture_default_str();
  cmd->add_flag("--json", o->json, "print one JSON object instead of the table");
  cmd->add_option("--samples", o->samples,
                  "the verdict as a probability: K trials, each with the palm, yaw, mu and mass slightly perturbed "
                  "(0.5 mm, 0.5 deg, 5 %, 5 %); prints p_clean and p_held_or_clean with Wilson 95 % intervals")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--jobs", o->jobs, "threads for --samples (default: every core)")->check(CLI::Range(1, 256));
  auto& p = o->physics;
  addObjectSizeOptions(*cmd, o->object);
  cmd->add_option("--base-mass-kg", p.base_mass_kg,
                  "object mass at weight index 1 of a shape without --mass-kg or --density-kg-m3")
      ->capture_default_str();
  cmd->add_option("--lift-mm", p.lift_mm, "lift height")->capture_default_str();
  cmd->add_option("--hold-s", p.hold_s, "hold time after the lift")->capture_default_str();
  cmd->add_option("--shake-accel-mps2", p.shake_accel_mps2, "peak acceleration of the shake (0: none)")
      ->capture_default_str();
  addSolverOptions(*cmd, p);
  addEngineOption(*cmd, p);
  cmd->add_flag_callback("--no-disturbance", [&p] { p.disturbance = false; },
                         "skip the in-plane disturbance phase (resisted force and torque not measured)");
  cmd->add_option("--hand", p.hand_urdf, "hand URDF (default models/barrett/barrett.urdf)");
  addPhysicsOption(*cmd, o->physics_items);
  cmd->callback([o] { run(*o); });
}

}  // namespace gripsim::cli
