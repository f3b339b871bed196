#include "gripsim/physics/trial_samples.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <random>
#include <thread>

namespace gripsim::physics {

TrialConditions sampleConditions(const TrialConditions& c, const SamplePerturbation& p, int k) {
  // The sample's own seed (the trial's palm draws) and, from another stream of it, its factors.
  std::mt19937_64 seeds(c.seed);
  std::uint64_t seed = 0;
  for (int i = 0; i <= k; ++i) seed = seeds();
  std::mt19937_64 rng(seed ^ 0x70657274757262ULL);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  TrialConditions out = c;
  out.seed = seed;
  out.pos_error_mm = std::hypot(c.pos_error_mm, p.palm_mm);
  out.yaw_error_deg = std::hypot(c.yaw_error_deg, p.yaw_deg);
  out.mu = c.mu * (1 + p.mu_rel * unit(rng));
  out.weight = c.weight * (1 + p.mass_rel * unit(rng));
  return out;
}

SampledVerdict runSampled(const Contour& contour, const Configuration& config, const TrialConditions& conditions,
                          const PhysicsSettings& physics, int samples, const SamplePerturbation& perturbation,
                          int jobs) {
  SampledVerdict v;
  v.trials.resize(static_cast<std::size_t>(std::max(0, samples)));
  for (int k = 0; k < samples; ++k) v.trials[static_cast<std::size_t>(k)].conditions = sampleConditions(conditions, perturbation, k);
  const int threads = std::clamp(jobs > 0 ? jobs : int(std::thread::hardware_concurrency()), 1, std::max(1, samples));
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
    for (std::size_t i; (i = next++) < v.trials.size();) {
      try {
        v.trials[i].result = runTrial(contour, config, v.trials[i].conditions, physics);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = v.trials.size();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(work);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  tallyVerdict(v);
  return v;
}

void tallyVerdict(SampledVerdict& v) {
  v.outcomes = {};
  int clean = 0, held_or_clean = 0;
  for (const auto& t : v.trials) {
    ++v.outcomes[static_cast<std::size_t>(t.result.outcome)];
    clean += t.result.outcome == TrialOutcome::Clean;
    held_or_clean += heldOrClean(t.result.outcome);
  }
  const int n = static_cast<int>(v.trials.size());
  v.clean = wilsonInterval(clean, n);
  v.held_or_clean = wilsonInterval(held_or_clean, n);
}

}  // namespace gripsim::physics
