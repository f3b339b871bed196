// gripsim select (select.hpp): successive halving with a Wilson elimination over the ranking's
// best candidates, every round's trials on a thread pool, decisions only between rounds.
#include "gripsim/campaign/select.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <sstream>
#include <thread>
#include <utility>

#include "campaign_util.hpp"
#include "gripsim/error.hpp"
#include "gripsim/format.hpp"
#include "gripsim/physics/trial_frontend.hpp"

namespace gripsim::campaign {

namespace {

// The stream of select's draws, apart from a campaign's (whose condition index is the same kind of
// number): trial k's axis draws are ConditionDistribution::draw(seed', k, axis).
constexpr std::uint64_t kSelectStream = 0x73656c656374ULL;  // "select"

std::string fixed3(double x) { return formatFixed(x, 3); }

std::string interval(const Proportion& p) {
  return fixed3(p.p) + " [" + fixed3(p.lo) + ", " + fixed3(p.hi) + "]";
}

// The leader's order: more clean trials, then more held-or-clean, then the better rank.
// Survivors compared by it have run the same number of trials.
bool ahead(const SelectCandidate& a, const SelectCandidate& b) {
  if (a.clean.successes != b.clean.successes) return a.clean.successes > b.clean.successes;
  if (a.held_or_clean.successes != b.held_or_clean.successes)
    return a.held_or_clean.successes > b.held_or_clean.successes;
  return a.rank < b.rank;
}

void tally(SelectCandidate& c) {
  c.counts = {};
  for (const auto o : c.outcomes) ++c.counts[static_cast<std::size_t>(o)];
  const int n = static_cast<int>(c.outcomes.size());
  c.clean = wilsonInterval(c.counts[0], n);
  c.held_or_clean = wilsonInterval(c.counts[0] + c.counts[1], n);
}

}  // namespace

VariationModel::VariationModel() {
  const physics::TrialConditions defaults;
  for (const auto& f : physics::conditionFields()) conditions.push_back({{std::get<double>(f.get(defaults))}});
}

const ConditionDistribution& VariationModel::operator[](const std::string& name) const {
  const auto& fields = physics::conditionFields();
  const auto* field = physics::findField(fields, name);
  if (!field) throw InputError("variation model", "no condition named '" + name + "'");
  return conditions.at(static_cast<std::size_t>(field - fields.data()));
}

ConditionDistribution& VariationModel::operator[](const std::string& name) {
  return const_cast<ConditionDistribution&>(std::as_const(*this)[name]);
}

physics::TrialConditions selectTrialConditions(const VariationModel& m, std::uint64_t seed, int k) {
  const std::uint64_t s = splitmix64(seed ^ kSelectStream);
  const auto index = static_cast<std::uint64_t>(k);
  physics::TrialConditions c;
  const auto& fields = physics::conditionFields();
  for (std::size_t a = 0; a < fields.size(); ++a) fields[a].set(c, m.conditions[a].draw(s, index, static_cast<int>(a)));
  c.seed = splitmix64(s + splitmix64(index + 1)) >> 1;
  // The trial's own seed and its perturbation: sample 0 of that seed (trial_samples.hpp).
  return physics::sampleConditions(c, m.perturbation, 0);
}

std::string variationProblem(const VariationModel& m, std::uint64_t seed, int trials) {
  const std::uint64_t s = splitmix64(seed ^ kSelectStream);
  const auto& fields = physics::conditionFields();
  for (int k = 0; k < trials; ++k)
    for (std::size_t a = 0; a < fields.size(); ++a) {
      physics::TrialConditions c;
      const ConditionDistribution& axis = m.conditions[a];
      const double v = axis.draw(s, static_cast<std::uint64_t>(k), static_cast<int>(a));
      fields[a].set(c, v);
      if (const ParamProblem p = physics::conditionsProblem(c); !p.empty())
        return fields[a].name + ": " + (axis.kind == ConditionDistribution::List ? "" : "drew " + formatShortest(v) + ", ") +
               p.problem;
    }
  return {};
}

namespace {

// One trial of a round: (candidate, trial index), its outcome in its own slot.
struct SelectJob {
  int candidate, k;
  physics::TrialOutcome outcome = physics::TrialOutcome::Dropped;
};

// The round's trials on up to threads_max threads, in a fixed order of slots; on_done(done) after
// each, under a lock; the first exception (of a trial or of on_done) stops the round and is rethrown.
void runRound(std::vector<SelectJob>& jobs, int threads_max,
              const std::function<physics::TrialOutcome(const SelectJob&)>& trial,
              const std::function<void(int)>& on_done) {
  std::mutex progress_mutex;
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  int done = 0;
  auto work = [&] {
    for (std::size_t i; (i = next++) < jobs.size();) {
      try {
        SelectJob& j = jobs[i];
        j.outcome = trial(j);
        std::lock_guard<std::mutex> lock(progress_mutex);
        ++done;
        on_done(done);
      } catch (...) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        if (!error) error = std::current_exception();
        next = jobs.size();
      }
    }
  };
  const int threads = std::clamp(threads_max, 1, static_cast<int>(jobs.size()));
  if (threads == 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(work);
    for (auto& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
}

// After round r of the m candidates in `alive`: 1. the leader; 2. the Wilson elimination; 4. the
// better half goes on. Returns the survivors in the leader's order (the leader first);
// *wilson_left_one: the elimination alone left the leader.
std::vector<int> eliminate(SelectResult& res, std::vector<int> alive, int r, int rounds, int m,
                           const SelectOptions& options, bool* wilson_left_one) {
  std::sort(alive.begin(), alive.end(), [&](int a, int b) {
    return ahead(res.candidates[static_cast<std::size_t>(a)], res.candidates[static_cast<std::size_t>(b)]);
  });
  const int leader = alive.front();
  const SelectCandidate& lead = res.candidates[static_cast<std::size_t>(leader)];
  std::vector<int> kept{leader};
  for (std::size_t i = 1; i < alive.size(); ++i) {
    SelectCandidate& c = res.candidates[static_cast<std::size_t>(alive[i])];
    if (options.evaluate == 0 && c.clean.hi < lead.clean.lo) {  // evaluating: no drops
      c.dropped_round = r;
      c.dropped_why = "round " + std::to_string(r) + ": its interval " + interval(c.clean) +
                      " lies below the leader's (config " + std::to_string(lead.config_id) + ", " +
                      interval(lead.clean) + ")";
    } else {
      kept.push_back(alive[i]);
    }
  }
  *wilson_left_one = kept.size() == 1;
  // 4. The better half goes on (kept is in the leader's order).
  const std::size_t half = static_cast<std::size_t>((m + 1) / 2);
  if (r < rounds && kept.size() > half) {
    for (std::size_t i = half; i < kept.size(); ++i) {
      SelectCandidate& c = res.candidates[static_cast<std::size_t>(kept[i])];
      c.dropped_round = r;
      c.dropped_why = "round " + std::to_string(r) + ": in the worse half (" + std::to_string(c.clean.successes) +
                      " clean of " + std::to_string(c.clean.trials) + " against the leader's " +
                      std::to_string(lead.clean.successes) +
                      (c.clean.successes == lead.clean.successes ? "; ties go by held-or-clean, then rank)" : ")");
    }
    kept.resize(half);
  }
  return kept;
}

// The runner-up: of the others, the one that lasted longest, then by the leader's order; and why
// it was not chosen.
void chooseRunnerUp(SelectResult& res, int n, int rounds) {
  const int leader = res.chosen;
  const SelectCandidate& chosen = res.candidates[static_cast<std::size_t>(leader)];
  for (int i = 0; i < n; ++i) {
    if (i == leader) continue;
    if (res.runner_up < 0) {
      res.runner_up = i;
      continue;
    }
    const SelectCandidate &a = res.candidates[static_cast<std::size_t>(i)],
                          &b = res.candidates[static_cast<std::size_t>(res.runner_up)];
    const int ra = a.dropped_round == 0 ? rounds + 1 : a.dropped_round, rb = b.dropped_round == 0 ? rounds + 1 : b.dropped_round;
    if (ra > rb || (ra == rb && ahead(a, b))) res.runner_up = i;
  }
  if (res.runner_up >= 0) {
    const SelectCandidate& ru = res.candidates[static_cast<std::size_t>(res.runner_up)];
    if (!ru.dropped_why.empty()) {
      res.runner_up_why = "dropped after " + ru.dropped_why;
    } else if (ru.clean.successes < chosen.clean.successes) {
      res.runner_up_why = "fewer clean trials in the last round: " + interval(ru.clean) + " against " + interval(chosen.clean);
    } else if (ru.held_or_clean.successes < chosen.held_or_clean.successes) {
      res.runner_up_why = "as many clean trials, fewer held: p_held_or_clean " + fixed3(ru.held_or_clean.p) + " against " +
                          fixed3(chosen.held_or_clean.p);
    } else {
      res.runner_up_why = "tied; the ranking puts the chosen grip first (rank " + std::to_string(chosen.rank) + " against " +
                          std::to_string(ru.rank) + ")";
    }
  }
}

}  // namespace

SelectResult selectGrip(const Ranking& ranking, const VariationModel& model, const physics::PhysicsSettings& physics,
                        const SelectOptions& options, const std::function<void(const SelectProgress&)>& progress,
                        const SelectTrialFn& trial_fn) {
  const auto t0 = std::chrono::steady_clock::now();
  if (options.candidates < 1) throw InputError("--candidates", "must be at least 1");
  if (options.budget < 1) throw InputError("--budget", "must be at least 1");
  if (ranking.config_order.empty())
    throw InputError(ranking.contour.name.empty() ? "shape" : ranking.contour.name,
                     "no feasible configuration to select from");
  const int n = std::min<int>(options.candidates, static_cast<int>(ranking.config_order.size()));
  const int budget = options.evaluate > 0 ? options.evaluate * n : options.budget;
  if (budget < n)
    throw InputError("--budget", "must allow one trial per candidate (" + std::to_string(n) + ")");

  SelectResult res;
  for (int i = 0; i < n; ++i) {
    const RankedConfiguration& rc = ranking.configs[static_cast<std::size_t>(ranking.config_order[static_cast<std::size_t>(i)])];
    SelectCandidate c;
    c.config_id = rc.config.id;
    c.rank = rc.rank;
    c.quality = rc.quality;
    c.learned_score = rc.learned_score;
    res.candidates.push_back(c);
  }
  const int rounds = n == 1 || options.evaluate > 0 ? 1 : static_cast<int>(std::ceil(std::log2(double(n)) - 1e-9));
  res.planned_rounds = rounds;
  res.budget = budget;

  const SelectTrialFn run = trial_fn ? trial_fn : SelectTrialFn([&](const RankedConfiguration& rc, const physics::TrialConditions& c) {
    return physics::runTrial(ranking.contour, rc.config, c, physics).outcome;
  });
  const int threads_max = options.jobs > 0 ? options.jobs : std::max(1, int(std::thread::hardware_concurrency()));
  std::vector<int> alive(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) alive[static_cast<std::size_t>(i)] = i;
  int used = 0;
  int leader = 0;
  res.stop = "rounds done";

  for (int r = 1; r <= rounds; ++r) {
    const int m = static_cast<int>(alive.size());
    const int remaining = budget - used;
    int each = r == rounds ? remaining / m : std::max(1, budget / (m * rounds));
    each = std::min(each, remaining / m);
    if (each <= 0) {
      res.stop = "budget spent";
      break;
    }
    // The round's trials: (candidate, trial index) in a fixed order, each into its own slot.
    std::vector<SelectJob> jobs;
    for (const int c : alive) {
      const int k0 = static_cast<int>(res.candidates[static_cast<std::size_t>(c)].outcomes.size());
      for (int k = k0; k < k0 + each; ++k) jobs.push_back({c, k});
    }
    runRound(
        jobs, threads_max,
        [&](const SelectJob& j) {
          const RankedConfiguration& rc = ranking.configs[static_cast<std::size_t>(res.candidates[static_cast<std::size_t>(j.candidate)].config_id)];
          return run(rc, selectTrialConditions(model, options.seed, j.k));
        },
        [&](int done) {
          if (progress) progress({r, rounds, used + done, budget, m});
        });
    for (const SelectJob& j : jobs) res.candidates[static_cast<std::size_t>(j.candidate)].outcomes.push_back(j.outcome);
    used += static_cast<int>(jobs.size());
    for (const int c : alive) tally(res.candidates[static_cast<std::size_t>(c)]);

    bool wilson_left_one = false;
    alive = eliminate(res, alive, r, rounds, m, options, &wilson_left_one);
    leader = alive.front();
    res.rounds.push_back({r, m, each, res.candidates[static_cast<std::size_t>(leader)].config_id});
    if (alive.size() == 1 && n > 1) {
      res.stop = wilson_left_one ? "separated" : "one left";
      break;
    }
  }

  res.total_trials = used;
  res.chosen = leader;
  const SelectCandidate& chosen = res.candidates[static_cast<std::size_t>(leader)];
  res.holds = chosen.clean.successes > 0;
  res.separated = res.stop == "separated";
  chooseRunnerUp(res, n, rounds);
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

nlohmann::json graspPoseFramesJson(const physics::PhysicsSettings& physics) {
  nlohmann::json j;
  j["object_frame"] =
      "the contour's frame: x and y the input outline's axes, z up from the face the object stands on (the "
      "table top), the prism from z = 0 to " +
      formatSignificant(physics.object_height_mm, 6) + " mm; metres";
  j["palm_frame"] =
      "the URDF's palm link: origin at the palm centre on the palm face, +y towards the thumb, z out of the back "
      "of the hand; the palm faces -z, down onto the object's top; the hand approaches straight down";
  return j;
}

nlohmann::json graspPoseJson(const physics::GraspPose& pose) {
  nlohmann::json j;
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < 4; ++c) row.push_back(pose.object_from_palm_m[static_cast<std::size_t>(c * 4 + r)]);
    rows.push_back(row);
  }
  j["object_from_palm"] = rows;
  j["palm_mm"] = {pose.palm_x_mm, pose.palm_y_mm, pose.palm_z_mm};
  j["yaw_rad"] = pose.yaw_rad;
  j["spread_rad"] = pose.spread_rad;
  j["approach_m"] = 0.04;  // the trial's start, this far above the grasp pose
  nlohmann::json pre, closing;
  for (const auto& [name, q] : pose.preshape_joints) pre[name] = q;
  for (const auto& [name, q] : pose.closing_joints) closing[name] = q;
  j["joints"] = {{"preshape", pre}, {"closing", closing}};
  j["trial_planned_proximal_rad"] = pose.planned_rad;  // the trial's planar model (its guides' target)
  return j;
}

nlohmann::json selectJson(const std::string& shape, const Ranking& ranking, const SelectResult& res,
                          const VariationModel& model, const SelectOptions& options,
                          const physics::PhysicsSettings& physics, const physics::GraspPose& pose) {
  (void)ranking;
  nlohmann::json j;
  const SelectCandidate& c = res.candidates.at(static_cast<std::size_t>(res.chosen));
  j["shape"] = shape;
  j["status"] = res.holds ? "selected" : "no_candidate_holds";
  j["engine"] = physics::engineName(physics.engine);
  j["config_id"] = c.config_id;
  j["rank"] = c.rank;
  j["quality"] = c.quality;
  j["p_clean"] = c.clean.p;
  j["p_clean_lo"] = c.clean.lo;
  j["p_clean_hi"] = c.clean.hi;
  j["p_held_or_clean"] = c.held_or_clean.p;
  j["trials"] = c.clean.trials;
  j["separated"] = res.separated;
  j["stop"] = res.stop;
  j["total_trials"] = res.total_trials;
  j["wall_s"] = res.wall_s;
  j["budget"] = res.budget;
  j["evaluate"] = options.evaluate;
  j["seed"] = options.seed;
  j["rounds_planned"] = res.planned_rounds;
  if (res.runner_up >= 0) {
    const SelectCandidate& r = res.candidates[static_cast<std::size_t>(res.runner_up)];
    j["runner_up"] = {{"config_id", r.config_id}, {"rank", r.rank},        {"p_clean", r.clean.p},
                      {"p_clean_lo", r.clean.lo}, {"p_clean_hi", r.clean.hi}, {"trials", r.clean.trials},
                      {"why", res.runner_up_why}};
  } else {
    j["runner_up"] = nullptr;
  }
  nlohmann::json cands = nlohmann::json::array();
  for (const auto& k : res.candidates) {
    nlohmann::json one = {{"config_id", k.config_id},
                          {"rank", k.rank},
                          {"quality", k.quality},
                          {"trials", k.clean.trials},
                          {"clean", k.counts[0]},
                          {"held", k.counts[1]},
                          {"dropped", k.counts[2]},
                          {"unstable", k.counts[3]},
                          {"p_clean", k.clean.p},
                          {"p_clean_lo", k.clean.lo},
                          {"p_clean_hi", k.clean.hi},
                          {"p_held_or_clean", k.held_or_clean.p},
                          {"dropped_round", k.dropped_round == 0 ? nlohmann::json(nullptr) : nlohmann::json(k.dropped_round)},
                          {"dropped_why", k.dropped_why}};
    if (std::isfinite(k.learned_score)) one["learned_score"] = k.learned_score;
    nlohmann::json seq = nlohmann::json::array();
    for (const auto o : k.outcomes) seq.push_back(physics::outcomeName(o));
    one["outcomes"] = seq;  // trial k's outcome, in trial order
    cands.push_back(one);
  }
  j["candidates"] = cands;
  nlohmann::json rounds = nlohmann::json::array();
  for (const auto& r : res.rounds)
    rounds.push_back({{"round", r.round}, {"survivors", r.survivors}, {"trials_each", r.trials_each},
                      {"leader_config", r.leader_config}});
  j["rounds"] = rounds;
  for (std::size_t a = 0; a < model.conditions.size(); ++a)
    j["variation"][physics::conditionFields()[a].name] = model.conditions[a].text();
  j["variation"]["perturbation"] = {{"palm_mm", model.perturbation.palm_mm},
                                    {"yaw_deg", model.perturbation.yaw_deg},
                                    {"mu_rel", model.perturbation.mu_rel},
                                    {"mass_rel", model.perturbation.mass_rel}};
  j["pose"] = graspPoseFramesJson(physics);
  j["pose"].update(graspPoseJson(pose));
  j["joints"] = j["pose"]["joints"];  // docs/design.md §Contract: `pose` and `joints`
  return j;
}

}  // namespace gripsim::campaign
