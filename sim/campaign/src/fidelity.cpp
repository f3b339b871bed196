// The convergence study and the friction-law ramp (fidelity.hpp).
#include "gripsim/campaign/fidelity.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <ctime>
#include <map>
#include <thread>

#include "gripsim/io/shape_source.hpp"
#include "gripsim/ranking.hpp"

namespace gripsim::campaign {
namespace {

struct ShapeCase {
  Contour contour;
  Ranking ranking;
};

const ShapeCase& shapeCase(const std::string& name) {
  static std::map<std::string, ShapeCase> cache;  // filled before any thread starts
  auto it = cache.find(name);
  if (it == cache.end()) {
    ShapeCase c;
    c.contour = io::builtinShape(name);
    c.ranking = rankContour(c.contour);
    it = cache.emplace(name, std::move(c)).first;
  }
  return it->second;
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
  const double pe = (double(n11 + n10) * double(n11 + n01) + double(n00 + n01) * double(n00 + n10)) / (n * n);
  row.kappa = pe < 1 ? (row.agreement - pe) / (1 - pe) : 1.0;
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

std::vector<FrictionRampRow> frictionRamp(const std::vector<double>& mus, const physics::PhysicsSettings& s) {
  const ShapeCase& sc = shapeCase("brick");
  physics::PhysicsSettings p = s;
  p.shake_accel_mps2 = 0;
  std::vector<FrictionRampRow> out;
  for (double mu : mus) {
    physics::TrialConditions c;
    c.mu = mu;
    c.weight = 0.2;  // light: the grip holds before the ramp even at a low mu
    out.push_back({mu, physics::runSlipRamp(sc.contour, sc.ranking.best().config, c, p)});
  }
  return out;
}

}  // namespace gripsim::campaign
