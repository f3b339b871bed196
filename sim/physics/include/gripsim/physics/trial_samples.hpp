// A grip's verdict as a probability: K trials of one configuration under one set of conditions,
// each under a small perturbation of the things a real execution never repeats exactly (where
// the palm lands, the friction, the object's mass). A grip near its limit holds in some of them;
// its success rate with a Wilson interval is the verdict, the one trial's bit only a draw of it.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "gripsim/physics/trial.hpp"
#include "gripsim/proportion.hpp"

namespace gripsim::physics {

// The perturbations of one sample, on top of the conditions: the palm's xy and yaw errors are
// drawn with spreads hypot(condition, these) (the condition's own error plus an independent
// one), mu and the object's mass are scaled by a factor uniform in 1 +- these.
struct SamplePerturbation {
  double palm_mm = 0.5;   // std dev, the order of a robot's repeatability and a camera's pixel
  double yaw_deg = 0.5;   // std dev
  double mu_rel = 0.05;   // half-width, relative: friction is never known better
  double mass_rel = 0.05; // half-width, relative
};

struct SampledTrial {
  TrialConditions conditions;  // as run (perturbed)
  TrialResult result;
};

struct SampledVerdict {
  std::vector<SampledTrial> trials;  // in sample order
  std::array<int, 4> outcomes{};     // counts of clean, held, dropped, unstable (TrialOutcome order)
  Proportion clean;                  // clean over trials
  Proportion held_or_clean;
};

// The conditions of sample k (0-based) of `samples` under `perturbation`: a function of
// conditions.seed and k alone, so a verdict is the same whatever the thread count.
TrialConditions sampleConditions(const TrialConditions& conditions, const SamplePerturbation& perturbation, int k);

// Fills outcomes, clean and held_or_clean from the trials' results.
void tallyVerdict(SampledVerdict& verdict);

// `samples` trials on up to `jobs` threads (0: every core). Throws as runTrial does.
SampledVerdict runSampled(const Contour& contour, const Configuration& config, const TrialConditions& conditions,
                          const PhysicsSettings& physics, int samples,
                          const SamplePerturbation& perturbation = {}, int jobs = 0);

}  // namespace gripsim::physics
