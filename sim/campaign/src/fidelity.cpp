// The convergence study and the friction-law ramp (fidelity.hpp).
#include "gripsim/campaign/fidelity.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <ctime>
#include <map>
#include <thread>
#include <array>

#include "gripsim/io/shape_source.hpp"
#include "gripsim/proportion.hpp"
#include "gripsim/ranking.hpp"

namespace gripsim::campaign {
namespace {

struct ShapeCase {
  Contour contour;
  Ranking ranking;
};

// Filled before any thread starts: built-in shapes on first use, files by probabilitySample.
std::map<std::string, ShapeCase>& shapeCache() {
  static std::map<std::string, ShapeCase> cache;
  return cache;
}

const ShapeCase& addShape(const std::string& name, Contour contour) {
  ShapeCase c;
  c.contour = std::move(contour);
  c.ranking = rankContour(c.contour);
  return shapeCache().insert_or_assign(name, std::move(c)).first->second;
}

const ShapeCase& shapeCase(const std::string& name) {
  auto it = shapeCache().find(name);
  return it != shapeCache().end() ? it->second : addShape(name, io::builtinShape(name));
}

// Cohen's kappa of the 2 x 2 counts (gripsim::cohenKappa), 1 where it is undefined: chance
// agreement already perfect (every label alike on both sides), or no trials.
double kappaOrOne(long n11, long n10, long n01, long n00) {
  const double k = cohenKappa(n11, n10, n01, n00);
  return std::isnan(k) ? 1.0 : k;
}

double threadCpuS() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

}  // namespace

double largestSlideMm(const physics::TrialResult& r) {
  double m = 0;
  for (double s : r.finger_slide_mm)
    if (std::isfinite(s)) m = std::max(m, s);
  return m;
}

std::vector<FidelityCase> fidelitySample(int min_trials) {
  std::vector<FidelityCase> strata;
  std::uint64_t seed = 1;
  for (const std::string& shape : io::builtinShapeNames()) {
    const Ranking& rk = shapeCase(shape).ranking;
    std::vector<int> ranks = {1, 2, static_cast<int>(rk.config_order.size())};
    ranks.erase(std::unique(ranks.begin(), ranks.end()), ranks.end());
    for (int rank : ranks)
      for (double weight : {1.0, 3.0})
        for (double mu : {0.3, 0.8, 1.5}) {
          FidelityCase c;
          c.shape = shape;
          c.rank = rank;
          c.config_id = rk.config_order[static_cast<std::size_t>(rank - 1)];
          c.conditions.mu = mu;
          c.conditions.weight = weight;
          c.conditions.pos_error_mm = 2.0;
          c.conditions.seed = seed++;
          strata.push_back(c);
        }
  }
  // Fewer than the strata: every k-th, so that each shape, rank and condition still appears.
  std::vector<FidelityCase> out;
  if (min_trials >= static_cast<int>(strata.size())) {
    out = strata;
  } else {
    const double step = double(strata.size()) / double(std::max(1, min_trials));
    for (int i = 0; i < min_trials; ++i) out.push_back(strata[static_cast<std::size_t>(i * step)]);
  }
  return out;
}

physics::PhysicsSettings referenceOf(const physics::PhysicsSettings& s) {
  physics::PhysicsSettings r = s;
  r.time_step_s = s.time_step_s / 2;
  r.solver_iterations = 4 * s.solver_iterations;
  return r;
}

namespace {

// Every case at `at` and at `ref`; the reference's palm positioning error scaled by ref_error_scale.
std::vector<FidelityPair> runPairs(const std::vector<FidelityCase>& cases, const physics::PhysicsSettings& at,
                                   const physics::PhysicsSettings& ref, double ref_error_scale, int jobs) {
  for (const auto& c : cases) shapeCase(c.shape);
  std::vector<FidelityPair> out(cases.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i; (i = next++) < cases.size();) {
      const ShapeCase& sc = shapeCase(cases[i].shape);
      const Configuration& cfg = sc.ranking.configs[static_cast<std::size_t>(cases[i].config_id)].config;
      out[i].c = cases[i];
      const double t0 = threadCpuS();
      out[i].at = physics::runTrial(sc.contour, cfg, cases[i].conditions, at);
      out[i].core_s = threadCpuS() - t0;
      physics::TrialConditions ref_conditions = cases[i].conditions;
      ref_conditions.pos_error_mm *= ref_error_scale;
      out[i].ref = physics::runTrial(sc.contour, cfg, ref_conditions, ref);
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::max(1, jobs); ++j) pool.emplace_back(work);
  for (auto& t : pool) t.join();
  return out;
}

physics::PhysicsSettings withoutDisturbance(physics::PhysicsSettings s) {
  s.disturbance = false;  // it never changes the outcome, and it costs
  return s;
}

}  // namespace

std::vector<FidelityPair> runConvergence(const std::vector<FidelityCase>& cases, const physics::PhysicsSettings& s,
                                         int jobs) {
  const physics::PhysicsSettings at = withoutDisturbance(s);
  return runPairs(cases, at, referenceOf(at), 1.0, jobs);
}

std::vector<FidelityPair> runDisturbanceConvergence(const std::vector<FidelityCase>& cases,
                                                    const physics::PhysicsSettings& s, int jobs) {
  physics::PhysicsSettings at = s;
  at.disturbance = true;
  return runPairs(cases, at, referenceOf(at), 1.0, jobs);
}

std::vector<FidelityPair> runSensitivity(const std::vector<FidelityCase>& cases, const physics::PhysicsSettings& s,
                                         int jobs, double relative) {
  const physics::PhysicsSettings at = withoutDisturbance(s);
  return runPairs(cases, at, at, 1.0 + relative, jobs);
}

ConvergenceRow summarise(const std::vector<FidelityPair>& pairs, const physics::PhysicsSettings& s) {
  ConvergenceRow row;
  row.time_step_ms = s.time_step_s * 1e3;
  row.solver_iterations = s.solver_iterations;
  long same = 0, same_outcome = 0, both_held = 0, n11 = 0, n10 = 0, n01 = 0, n00 = 0;
  double core_s = 0;
  for (const auto& p : pairs) {
    core_s += p.core_s;
    if (p.at.status == physics::TrialStatus::Unstable || p.ref.status == physics::TrialStatus::Unstable) continue;
    ++row.trials;
    const bool a = p.at.success, b = p.ref.success;
    same += a == b;
    same_outcome += p.at.outcome == p.ref.outcome;
    (a ? (b ? n11 : n10) : (b ? n01 : n00)) += 1;
    if (physics::heldOrClean(p.at.outcome) && physics::heldOrClean(p.ref.outcome)) {
      ++both_held;
      row.tilt_deg += std::abs(p.at.rotation_out_of_plane_deg - p.ref.rotation_out_of_plane_deg);
      row.slide_mm += std::abs(largestSlideMm(p.at) - largestSlideMm(p.ref));
      row.shift_mm += std::abs(p.at.in_hand_shift_mm - p.ref.in_hand_shift_mm);
    }
  }
  if (row.trials == 0) return row;
  const double n = double(row.trials);
  row.agreement = double(same) / n;
  row.outcome_agreement = double(same_outcome) / n;
  row.kappa = kappaOrOne(n11, n10, n01, n00);
  if (both_held > 0) {
    row.tilt_deg /= double(both_held);
    row.slide_mm /= double(both_held);
    row.shift_mm /= double(both_held);
  }
  row.core_s_per_trial = core_s / double(pairs.size());
  row.converged = row.agreement >= 0.97 && row.kappa >= 0.9 && row.tilt_deg <= 2 && row.slide_mm <= 2 &&
                  row.shift_mm <= 2;
  return row;
}

std::vector<ProbabilityPair> runProbability(const std::vector<FidelityCase>& cases, const physics::PhysicsSettings& at,
                                            const physics::PhysicsSettings& ref, int samples, int jobs,
                                            const physics::SamplePerturbation& perturbation,
                                            std::uint64_t ref_seed_offset) {
  for (const auto& c : cases) shapeCase(c.shape);
  std::vector<ProbabilityPair> out(cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    out[i].c = cases[i];
    physics::TrialConditions other = cases[i].conditions;
    other.seed ^= ref_seed_offset;
    for (auto* v : {&out[i].at, &out[i].ref}) {
      v->trials.resize(static_cast<std::size_t>(samples));
      for (int k = 0; k < samples; ++k)
        v->trials[static_cast<std::size_t>(k)].conditions =
            physics::sampleConditions(v == &out[i].ref ? other : cases[i].conditions, perturbation, k);
    }
  }
  // One task per trial (the reference's are the costly ones), so every thread stays busy.
  const std::size_t per_case = 2 * static_cast<std::size_t>(samples), tasks = cases.size() * per_case;
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t t; (t = next++) < tasks;) {
      ProbabilityPair& p = out[t / per_case];
      const std::size_t k = t % per_case;
      physics::SampledVerdict& v = k % 2 ? p.ref : p.at;
      physics::SampledTrial& trial = v.trials[k / 2];
      const ShapeCase& sc = shapeCase(p.c.shape);
      const Configuration& cfg = sc.ranking.configs[static_cast<std::size_t>(p.c.config_id)].config;
      trial.result = physics::runTrial(sc.contour, cfg, trial.conditions, k % 2 ? ref : at);
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::max(1, jobs); ++j) pool.emplace_back(work);
  for (auto& t : pool) t.join();
  for (auto& p : out)
    for (auto* v : {&p.at, &p.ref}) physics::tallyVerdict(*v);
  return out;
}

ProbabilityRow summariseProbability(const std::vector<ProbabilityPair>& pairs, bool success_is_clean) {
  ProbabilityRow row;
  long same = 0, n11 = 0, n10 = 0, n01 = 0, n00 = 0;
  auto success = [&](const physics::TrialResult& r) {
    return success_is_clean ? r.outcome == physics::TrialOutcome::Clean : physics::heldOrClean(r.outcome);
  };
  for (const auto& p : pairs) {
    const std::size_t k = p.at.trials.size();
    if (k == 0 || p.at.outcomes[3] > 0 || p.ref.outcomes[3] > 0) continue;  // an unstable sample
    row.samples = static_cast<int>(k);
    ++row.grips;
    const double p_at = (success_is_clean ? p.at.clean : p.at.held_or_clean).p;
    const double p_ref = (success_is_clean ? p.ref.clean : p.ref.held_or_clean).p;
    row.p_mad += std::abs(p_at - p_ref);
    row.p_at_mean += p_at;
    row.p_ref_mean += p_ref;
    row.uncertain += p_ref > 0.1 && p_ref < 0.9;
    for (std::size_t i = 0; i < k; ++i) {
      const bool a = success(p.at.trials[i].result), b = success(p.ref.trials[i].result);
      ++row.trials;
      same += a == b;
      (a ? (b ? n11 : n10) : (b ? n01 : n00)) += 1;
      row.brier += (double(a) - p_ref) * (double(a) - p_ref);
    }
  }
  if (row.grips == 0) return row;
  const double g = double(row.grips), n = double(row.trials);
  row.p_mad /= g;
  row.p_at_mean /= g;
  row.p_ref_mean /= g;
  row.brier /= n;
  row.agreement = double(same) / n;
  row.kappa = kappaOrOne(n11, n10, n01, n00);
  return row;
}

std::vector<FidelityCase> probabilitySample(const std::vector<std::string>& files, const io::ImageScale& scale) {
  std::vector<std::string> shapes = io::builtinShapeNames();
  for (const auto& f : files) {
    io::LoadNotes notes;
    addShape(f, io::loadShape(f, scale, &notes));
    shapes.push_back(f);
  }
  std::vector<FidelityCase> out;
  std::uint64_t seed = 1001;
  int turn = 0;
  for (const std::string& shape : shapes) {
    const Ranking& rk = shapeCase(shape).ranking;
    if (rk.config_order.empty()) continue;
    std::vector<int> ranks = {1, 2, static_cast<int>(rk.config_order.size())};
    ranks.erase(std::unique(ranks.begin(), ranks.end()), ranks.end());
    for (int rank : ranks) {
      FidelityCase c;
      c.shape = shape;
      c.rank = rank;
      c.config_id = rk.config_order[static_cast<std::size_t>(rank - 1)];
      c.conditions.mu = std::array<double, 3>{0.3, 0.8, 1.5}[static_cast<std::size_t>(turn % 3)];
      c.conditions.weight = (turn / 3) % 2 ? 3.0 : 1.0;
      c.conditions.pos_error_mm = 2.0;
      c.conditions.seed = seed++;
      ++turn;
      out.push_back(c);
    }
  }
  return out;
}

std::vector<FrictionRampRow> frictionRamp(const std::vector<double>& mus, const physics::PhysicsSettings& s) {
  const ShapeCase& sc = shapeCase("brick");
  physics::PhysicsSettings p = s;
  p.shake_accel_mps2 = 0;
  std::vector<FrictionRampRow> out;
  for (auto d : {physics::SlipDirection::Down, physics::SlipDirection::Up, physics::SlipDirection::PalmPlusX,
                 physics::SlipDirection::PalmMinusX})
    for (double mu : mus) {
      physics::TrialConditions c;
      c.mu = mu;
      c.weight = 0.2;  // light: the grip holds before the ramp even at a low mu
      out.push_back({mu, d, physics::runSlipRamp(sc.contour, sc.ranking.best().config, c, p, d)});
    }
  return out;
}

}  // namespace gripsim::campaign
