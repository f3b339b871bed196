// gripsim select: the ranking's best candidates tried in physics under the user's variation
// model; the grip with the highest estimated clean probability, its interval, and a pose a
// robot can execute (the scheme: sim/campaign/include/gripsim/campaign/select.hpp).
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "gripsim/campaign/select.hpp"
#include "gripsim/error.hpp"
#include "gripsim/format.hpp"
#include "gripsim/physics/trial.hpp"
#include "gripsim/physics/trial_fields.hpp"
#include "options.hpp"
#include "snapshot_cli.hpp"

namespace gripsim::cli {
namespace {

struct SelectCliOptions {
  ShapeOptions shape;
  std::vector<std::string> conditions;  // one distribution's text per row of physics::conditionFields
  campaign::SelectOptions select;
  bool json = false;
  std::string snapshot;  // --snapshot DIR
  physics::ObjectSize object;  // --object-height-mm, --mass-kg, --density-kg-m3
  physics::PhysicsSettings physics;
  std::vector<std::string> physics_items;
};

std::string interval(const Proportion& p) {
  char b[64];
  std::snprintf(b, sizeof b, "%.3f [%.3f, %.3f]", p.p, p.lo, p.hi);
  return b;
}

void printAnswer(const std::string& shape, const Ranking& ranking, const campaign::SelectResult& r,
                 const campaign::VariationModel& m, const physics::PhysicsSettings& physics, bool learned,
                 const physics::GraspPose& pose, int budget) {
  std::printf("%s: the %zu best of %zu configurations (ranked by %s), tried in %s\n", shape.c_str(), r.candidates.size(),
              ranking.config_order.size(), learned ? "learned_score" : "quality", physics::engineName(physics.engine));
  std::string variation;
  for (std::size_t a = 0; a < m.conditions.size(); ++a)
    variation += (a ? ", " : "") + physics::conditionFields()[a].name + " " + m.conditions[a].text();
  std::printf("variation: %s; every trial perturbed by palm %.3g mm, yaw %.3g deg, mu and mass x (1 +- %.3g / %.3g)\n\n",
              variation.c_str(), m.perturbation.palm_mm, m.perturbation.yaw_deg, m.perturbation.mu_rel,
              m.perturbation.mass_rel);
  const campaign::SelectCandidate& c = r.candidates[static_cast<std::size_t>(r.chosen)];
  if (!r.holds)
    std::printf("no candidate holds: the best p_clean %s (Wilson 95 %%) over %d trials, configuration %d (rank %d), "
                "p_held_or_clean %.3f\n",
                interval(c.clean).c_str(), c.clean.trials, c.config_id, c.rank, c.held_or_clean.p);
  else
    std::printf("chosen: configuration %d (rank %d, quality %.3f): p_clean %s (Wilson 95 %%) over %d trials%s\n",
                c.config_id, c.rank, c.quality, interval(c.clean).c_str(), c.clean.trials,
                r.separated ? ", separated from every other candidate" : "");
  if (r.runner_up >= 0) {
    const campaign::SelectCandidate& u = r.candidates[static_cast<std::size_t>(r.runner_up)];
    std::printf("runner-up: configuration %d (rank %d): p_clean %s over %d trials; lost: %s\n", u.config_id, u.rank,
                interval(u.clean).c_str(), u.clean.trials, r.runner_up_why.c_str());
  }
  std::printf("\n%4s %7s %8s %7s %6s %8s  %-16s  %s\n", "Rank", "Config", "Quality", "Trials", "Clean", "p_clean",
              "95 % interval", "Dropped");
  for (const auto& k : r.candidates) {
    char iv[40];
    std::snprintf(iv, sizeof iv, "[%.3f, %.3f]", k.clean.lo, k.clean.hi);
    std::printf("%4d %7d %8.3f %7d %6d %8.3f  %-16s  %s\n", k.rank, k.config_id, k.quality, k.clean.trials, k.counts[0],
                k.clean.p, iv, k.dropped_round == 0 ? (&k == &c ? "chosen" : "-") : k.dropped_why.c_str());
  }
  std::printf("\ntrials: %d of a budget of %d in %zu of %d rounds (stop: %s), %.1f s\n", r.total_trials,
              budget, r.rounds.size(), r.planned_rounds, r.stop.c_str(), r.wall_s);

  std::printf("\npose of configuration %d: the URDF palm link in the object frame (the contour's x and y, z up from "
              "the table; m)\n",
              c.config_id);
  for (int row = 0; row < 4; ++row) {
    std::printf("  ");
    for (int col = 0; col < 4; ++col) std::printf(" %10.6f", pose.object_from_palm_m[static_cast<std::size_t>(col * 4 + row)]);
    std::printf("\n");
  }
  std::printf("palm face %.1f mm above the table, yaw %.2f deg, spread %.4f rad; approach straight down\n",
              pose.palm_z_mm, pose.yaw_rad * 180 / kPi, pose.spread_rad);
  std::printf("%-16s %10s %10s\n", "joint (rad)", "pre-shape", "closing");
  for (std::size_t j = 0; j < pose.preshape_joints.size(); ++j)
    std::printf("%-16s %10.4f %10.4f\n", pose.preshape_joints[j].first.c_str(), pose.preshape_joints[j].second,
                pose.closing_joints[j].second);
}

void run(SelectCliOptions& o) {
  campaign::VariationModel model;
  for (std::size_t a = 0; a < model.conditions.size(); ++a)
    model.conditions[a] =
        campaign::parseConditionDistribution(o.conditions[a], flagOf("", physics::conditionFields()[a].name));
  if (const std::string p = campaign::variationProblem(model, o.select.seed, o.select.budget); !p.empty()) {
    const std::string axis = p.substr(0, p.find(':'));
    throw InputError(flagOf("", axis), p.substr(p.find(':') + 2));
  }
  applyPhysicsOptions(o.physics_items, o.physics);
  o.physics.disturbance = false;  // it never changes the outcome
  if (const std::string problem = o.physics.validate(); !problem.empty()) throw InputError("physics", problem);

  const Ranking ranking = loadAndRank(o.shape);
  if (ranking.config_order.empty()) throw InputError(o.shape.shape, "no feasible configuration to select from");
  const std::string name = ranking.contour.name.empty() ? o.shape.shape : ranking.contour.name;
  applyObjectSizeOptions(ranking.contour, o.object, o.physics);

  const bool tty = ::isatty(STDERR_FILENO) == 1;
  auto progress = [tty](const campaign::SelectProgress& p) {
    if (!tty) return;
    std::fprintf(stderr, "\rselect: round %d of %d, %d survivors, %d of %d trials ", p.round, p.rounds, p.survivors,
                 p.trials_done, p.budget);
    std::fflush(stderr);
  };
  const campaign::SelectResult r = campaign::selectGrip(ranking, model, o.physics, o.select, progress);
  if (tty) std::fprintf(stderr, "\r%60s\r", "");
  const campaign::SelectCandidate& chosen = r.candidates[static_cast<std::size_t>(r.chosen)];
  const physics::GraspPose pose =
      physics::graspPose(ranking.contour, ranking.configs[static_cast<std::size_t>(chosen.config_id)].config, o.physics);
  if (o.json) {
    std::cout << campaign::selectJson(name, ranking, r, model, o.select, o.physics, pose).dump() << "\n";
  } else {
    printAnswer(name, ranking, r, model, o.physics, !o.shape.weights.empty(), pose, r.budget);
    std::fflush(stdout);
  }
  if (!o.snapshot.empty()) {
    // The chosen grip's first trial, rendered (its conditions: trial 0 of the variation model).
    const physics::TrialResult t = writeTrialSnapshots(ranking, chosen.config_id,
                                                       campaign::selectTrialConditions(model, o.select.seed, 0),
                                                       o.physics, o.shape.shape, o.snapshot, o.json ? stderr : stdout);
    std::fprintf(o.json ? stderr : stdout, "snapshot trial: %s\n", physics::outcomeName(t.outcome));
  }
}

}  // namespace

void addSelectCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "select",
      "the grip that holds, chosen in physics: the ranking's best candidates tried under a variation model "
      "(successive halving with a Wilson elimination), the one with the highest p_clean, its interval, and its "
      "pose (the ranking itself uses --select-mu, --select-weight, --select-pos-error-mm, as simulate's)");
  auto o = std::make_shared<SelectCliOptions>();
  addShapeOptions(*cmd, o->shape, "select-");
  addWeightsOption(*cmd, o->shape);
  const std::string dist = " (VALUE, LO:HI uniform, normal:MEAN,SD[,MIN,MAX] or choice:V1,V2,...: as a campaign file's)";
  const physics::TrialConditions defaults;
  const auto& fields = physics::conditionFields();
  o->conditions.resize(fields.size());
  for (std::size_t a = 0; a < fields.size(); ++a) {
    o->conditions[a] = formatShortest(std::get<double>(fields[a].get(defaults)));
    cmd->add_option(flagOf("", fields[a].name), o->conditions[a], fields[a].help + dist)->capture_default_str();
  }
  cmd->add_option("--candidates", o->select.candidates, "the best N configurations of the ranking are tried")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--budget", o->select.budget, "trials at most")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--seed", o->select.seed, "seed of every draw: the same seed, the same choice on any thread count")
      ->capture_default_str();
  cmd->add_option("--evaluate", o->select.evaluate,
                  "no selection: every candidate runs K trials (an independent evaluation with another --seed)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--jobs", o->select.jobs, "threads (default: every core)")->check(CLI::Range(1, 256));
  cmd->add_flag("--json", o->json, "print one JSON object instead of the tables");
  cmd->add_option("--snapshot", o->snapshot, "render the chosen grip's first trial into this directory");
  auto& p = o->physics;
  addObjectSizeOptions(*cmd, o->object);
  cmd->add_option("--hand", p.hand_urdf, "hand URDF (default models/barrett/barrett.urdf)");
  addSolverOptions(*cmd, p);
  addEngineOption(*cmd, p);
  addPhysicsOption(*cmd, o->physics_items);
  cmd->callback([o] { run(*o); });
}

}  // namespace gripsim::cli
