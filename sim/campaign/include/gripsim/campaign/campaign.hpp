// A batch campaign (docs/design.md §Campaigns): which shapes, which of their ranked
// configurations, under which conditions, with which selection and physics settings, from one
// seed. Read from a YAML file; expanded into a deterministic list of trials, each with its own
// key and seed, so that results do not depend on the thread count, the shard or the order trials
// run in.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gripsim/io/shape_source.hpp"
#include "gripsim/learned_weights.hpp"
#include "gripsim/ranking.hpp"
#include "gripsim/physics/object_model.hpp"
#include "gripsim/physics/trial.hpp"

namespace gripsim::campaign {

// Which configurations of a shape's rank are tried.
struct ConfigSelection {
  bool all = false;  // every configuration
  int top = 5;       // the best `top` by configuration rank
  int sample = 0;    // plus one from each of `sample` equal strata of the rest of the rank
};

struct CampaignShape {
  std::string name;     // the trial key's shape: built-in name, or path as written (glob matched)
  std::string source;   // what io::loadShape receives: built-in name or resolved path
  io::ImageScale scale; // for silhouette images
  io::MeshUnits mesh;   // for meshes: unit and up axis
  physics::ObjectSize object;  // height_mm, mass_kg, density_kg_m3 (physics::applyObjectSize)
  ConfigSelection configs;
};

// A condition axis of a campaign file (conditions: a row of physics::conditionFields each):
// a number, a list (a grid axis), or a seeded distribution, uniform [a, b], normal (mean a,
// sd b, clamped to [lo, hi]) or a choice among `values`. gripsim select takes the same as its
// variation model.
struct ConditionDistribution {
  std::vector<double> values{};  // list (or the single number); a choice's values
  enum Kind { List, Uniform, Normal, Choice } kind = List;
  double a = 0, b = 0;           // uniform bounds or normal mean and sd
  double lo = -INFINITY, hi = INFINITY;  // clamp of normal draws
  // Draw number `index` of axis `axis_index` (its row in physics::conditionFields) under `seed`:
  // a function of these alone.
  // A list draws its first value.
  double draw(std::uint64_t seed, std::uint64_t index, int axis_index) const;
  // "0.5", "0.5 (uniform 0.3..0.8)" ...
  std::string text() const;
};
// The command-line form: VALUE, LO:HI (uniform), normal:MEAN,SD[,MIN,MAX] or choice:V1,V2,...;
// throws InputError(what, ...) on anything else.
ConditionDistribution parseConditionDistribution(const std::string& text, const std::string& what);

// One point of the condition list: a value of every condition (physics::conditionFields), with
// TrialConditions' defaults. Its seed is not used: each trial has its own (trialSeed).
using ConditionSet = physics::TrialConditions;

struct Campaign {
  std::string file;               // the campaign file as given (error messages)
  std::string name;               // optional 'name', else the file's stem
  std::uint64_t seed = 1;
  std::vector<CampaignShape> shapes;
  SelectionParams selection;      // parameters of the ranking (mu, pos_error_mm, weight ...)
  // selection: {weights: FILE}: the configurations ranked (top K, strata) by learned weights
  // instead of the sum; the path as written (relative to the campaign file's folder).
  std::optional<LearnedWeights> weights;
  std::string weights_as_written;
  // "quality", or "learned_score weights=FILE campaign=NAME fnv1a64=HASH" (the hash of the
  // weights' canonical JSON): stored in the database, compared on resume and merge.
  std::string ranking() const;
  physics::PhysicsSettings physics;        // hand_urdf resolved against the campaign file's folder
  std::string hand_urdf_as_written;
  // The engines every trial runs on (`engines: [...]`, or `physics: engine:`), in enum order,
  // without repeats; physics.engine is the first. Each trial runs once per engine with the
  // same conditions and seed.
  std::vector<physics::EngineKind> engines{physics::EngineKind::Bullet};
  std::vector<ConditionSet> conditions;  // grid of the list axes x samples of the distributions
  int repeats = 1;                       // trials per (configuration, condition), distinct seeds

  // The definition as canonical text (no comments, no layout, fixed number format): stored
  // in the database, compared on resume and merge.
  std::string canonical() const;
};

// Reads and validates a campaign file. Throws InputError("<file>:<line>", "key 'k': ...")
// for syntax errors, unknown keys, wrong types, bad values and missing files; relative
// paths are relative to the campaign file's folder.
Campaign loadCampaignFile(const std::string& path);
// The same from text; base_dir resolves relative paths.
Campaign parseCampaign(const std::string& yaml_text, const std::string& file,
                       const std::string& base_dir);

// ---- The trial list ----

struct TrialKey {
  std::string shape;
  int config_id = 0;
  int condition = 0;  // index into Campaign::conditions
  int repeat = 0;
  physics::EngineKind engine = physics::EngineKind::Bullet;
  // "shape|config|condition|repeat", the seed's input: without the engine, so that every
  // engine runs a trial with the same seed (and single-engine campaigns keep theirs).
  std::string text() const;
  std::string label() const;  // text() + "|engine", for messages
  // Ordered by shape, config, condition, repeat, then engine: a trial's engines are adjacent.
  bool operator<(const TrialKey& o) const;
  bool operator==(const TrialKey& o) const;
};

// splitmix64 of the campaign seed mixed with a 64-bit FNV-1a hash of the key text (no
// engine); 63 bits so that it fits SQLite's signed integers, never 0.
std::uint64_t trialSeed(std::uint64_t campaign_seed, const TrialKey& key);

// Everything a trial needs and everything stored about its inputs.
struct PlannedTrial {
  TrialKey key;
  int shape_index = 0;                 // into Plan::rankings
  int rank = 0;                        // configuration rank, 1 = best
  int grasp_id = 0;
  bool two_finger = false;
  CriteriaValues criteria{};           // the twelve normalised values
  double quality = 0;                  // sum of the ten configuration criteria
  double grasp_quality = 0;            // sum of the six grasp criteria
  std::optional<double> epsilon;       // Ferrari-Canny epsilon when the ranking has it
  physics::TrialConditions conditions;          // with the trial's seed
};

struct Plan {
  std::vector<Ranking> rankings;       // one per campaign shape, same order
  std::vector<PlannedTrial> trials;    // in trial-key order
};

// Configuration ids chosen from a ranking: the top K, then one seeded pick from each of S
// equal strata of the remaining ranks (so bad grips are tried too), or all; best first.
std::vector<int> selectConfigurations(const Ranking& r, const ConfigSelection& sel,
                                      std::uint64_t seed);

// Loads and ranks every shape of the campaign on up to `jobs` threads.
std::vector<Ranking> rankCampaignShapes(const Campaign& c, int jobs);

// The trial list from the rankings (one per campaign shape): every chosen configuration under
// every condition set and repeat, once per engine. with_epsilon: compute each chosen
// configuration's Ferrari-Canny epsilon (L1, with the selection's mu) for the store.
Plan buildPlan(const Campaign& c, std::vector<Ranking> rankings, bool with_epsilon = true);

// A fingerprint of every trial's inputs (keys, ranks, criteria, conditions, seeds): two builds
// whose rankings differ give different fingerprints, so a store refuses to mix their trials.
std::string planFingerprint(const Plan& plan);

// "K/N" with 1 <= K <= N; throws InputError("--shard", ...) otherwise.
std::pair<int, int> parseShard(const std::string& text);
// Shard K of N: every N-th trial of the plan's order, starting at K-1.
inline bool inShard(std::size_t trial_index, int k, int n) {
  return static_cast<int>(trial_index % static_cast<std::size_t>(n)) == k - 1;
}

}  // namespace gripsim::campaign
