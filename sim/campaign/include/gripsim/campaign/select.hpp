// gripsim select: the grip that holds, chosen in physics. The ranking's best N candidates are
// tried under the user's variation model and the one with the highest estimated probability of
// a clean grip is returned with its Wilson interval.
//
// The scheme (successive halving, Karnin, Koren and Somekh 2013, with a Wilson elimination and
// an early stop). R = ceil(log2 N) rounds (one when N = 1). In round r every surviving candidate
// runs the same number of new trials, floor(budget / (survivors x R)) (at least 1); the last
// round shares out whatever the budget has left. After each round:
//   1. the leader is the survivor with the most clean trials (ties: the most held-or-clean, then
//      the better rank: the ranking is the prior);
//   2. every survivor whose Wilson 95 % interval of p_clean lies wholly below the leader's
//      (its upper bound under the leader's lower bound) is dropped;
//   3. if one survivor is left, it is separated: the selection stops;
//   4. otherwise, but for the last round, only the better half (ceil(survivors at the start of
//      the round / 2)) by the leader's order goes on.
// The chosen grip is the last leader. Trials never exceed the budget.
//
// Trial k of every candidate runs under the same conditions (common random numbers): its mu,
// weight, palm error spreads and seed are drawn from (seed, k) alone, so a candidate's lead is
// not the luck of its own draws, and the choice is the same whatever the thread count.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gripsim/campaign/campaign.hpp"
#include "gripsim/physics/trial.hpp"
#include "gripsim/physics/trial_samples.hpp"
#include "gripsim/proportion.hpp"
#include "gripsim/ranking.hpp"

namespace gripsim::campaign {

// The conditions a grip must hold under: each axis as a campaign file describes it (a value or a
// distribution), plus the small perturbations of trial_samples.hpp on top of every draw.
struct VariationModel {
  VariationModel();  // every condition at its TrialConditions default
  // One per row of physics::conditionFields, in its order.
  std::vector<ConditionDistribution> conditions;
  physics::SamplePerturbation perturbation;
  ConditionDistribution& operator[](const std::string& name);  // the axis of that condition; throws if none
  const ConditionDistribution& operator[](const std::string& name) const;
};

// Trial k's conditions under `seed`: axis draws (in physics::conditionFields' order) and the
// trial's seed from (seed, k), then sampleConditions' perturbation.
physics::TrialConditions selectTrialConditions(const VariationModel& model, std::uint64_t seed, int k);
// The first draw out of the trial's range within the first `trials` trials, named by its axis
// ("mu: drew -0.1, which is not > 0"); empty when every draw is valid.
std::string variationProblem(const VariationModel& model, std::uint64_t seed, int trials);

struct SelectOptions {
  int candidates = 10;   // the best N of the ranking
  int budget = 100;      // trials at most
  int jobs = 0;          // threads; 0: every core
  std::uint64_t seed = 1;
  // > 0: no selection, every candidate runs this many trials in one round (the benchmark's
  // independent evaluation, with another seed); the budget is then ignored.
  int evaluate = 0;
};

struct SelectCandidate {
  int config_id = 0, rank = 0;
  double quality = 0;
  double learned_score = std::numeric_limits<double>::quiet_NaN();  // with learned weights
  std::vector<physics::TrialOutcome> outcomes;  // trial k's outcome, in trial order
  std::array<int, 4> counts{};                  // clean, held, dropped, unstable
  Proportion clean, held_or_clean;              // Wilson 95 %
  int dropped_round = 0;                        // the round it was dropped after; 0: never dropped
  std::string dropped_why;                      // empty when never dropped
};

struct SelectRound {
  int round = 0;          // 1-based
  int survivors = 0;      // at its start
  int trials_each = 0;
  int leader_config = -1; // after it
};

struct SelectResult {
  std::vector<SelectCandidate> candidates;  // by rank
  std::vector<SelectRound> rounds;
  int planned_rounds = 0;
  int chosen = -1, runner_up = -1;   // indices into candidates (runner_up -1: one candidate)
  bool holds = false;                // the chosen grip had a clean trial
  bool separated = false;            // the Wilson elimination left it alone (above every survivor's interval)
  std::string stop;                  // "separated", "rounds done", "budget spent"
  std::string runner_up_why;         // why the runner-up lost
  int total_trials = 0;
  int budget = 0;                    // the trials allowed (evaluate x candidates when evaluating)
  double wall_s = 0;
};

struct SelectProgress {
  int round = 0, rounds = 0;      // 1-based current round, planned rounds
  int trials_done = 0, budget = 0;
  int survivors = 0;
};

// One trial of a candidate under given conditions; the default runs physics::runTrial.
using SelectTrialFn = std::function<physics::TrialOutcome(const RankedConfiguration&, const physics::TrialConditions&)>;

// Throws InputError(contour name, "no feasible configuration to select from") on an empty
// ranking and InputError("--candidates" / "--budget", ...) on bad options; trials throw as
// runTrial does. `progress` is called after every trial (from one thread at a time).
SelectResult selectGrip(const Ranking& ranking, const VariationModel& model, const physics::PhysicsSettings& physics,
                        const SelectOptions& options, const std::function<void(const SelectProgress&)>& progress = {},
                        const SelectTrialFn& trial = {});

// The answer as one JSON object (gripsim select --json): shape, status ("selected" or
// "no_candidate_holds"), config_id, rank, quality, p_clean (_lo, _hi), trials, runner_up,
// candidates, rounds, the variation model, pose and joints of the chosen grip.
nlohmann::json selectJson(const std::string& shape, const Ranking& ranking, const SelectResult& result,
                          const VariationModel& model, const SelectOptions& options,
                          const physics::PhysicsSettings& physics, const physics::GraspPose& pose);

// The frames a pose is given in: object_frame (with the prism's height) and palm_frame, as text.
nlohmann::json graspPoseFramesJson(const physics::PhysicsSettings& physics);
// The pose as JSON: object_from_palm (4x4 rows, m), palm position (mm), yaw and spread, and
// joints {preshape: {name: rad}, closing: {name: rad}}; select's `pose` adds the frames to it.
nlohmann::json graspPoseJson(const physics::GraspPose& pose);

}  // namespace gripsim::campaign
