// The physics oracle's own checks (issue 13, DESIGN 5 "The verdict must be physics, not
// solver artefact"): the convergence study, which runs a stratified sample of trials at
// candidate solver settings and at a reference with half the time step and four times the
// solver iterations, and the friction-law ramp through the hand. `gripsim fidelity`
// writes both under results/fidelity/; a 30-trial study is a test.
#pragma once

#include <string>
#include <vector>

#include "gripsim/physics/physics_settings.hpp"
#include "gripsim/physics/trial.hpp"

namespace gripsim::campaign {

// One trial of the sample: a built-in shape, a configuration of its rank, conditions.
struct FidelityCase {
  std::string shape;
  int config_id = 0;
  int rank = 0;  // 1 = best
  physics::TrialConditions conditions;
};

// At least `min_trials` cases: every built-in shape, its two best configurations and its
// worst, at mu 0.3, 0.8 and 1.5 and weight 1 and 3 (cycled until there are enough; the
// positioning error is 2 mm, each case its own seed). Deterministic.
std::vector<FidelityCase> fidelitySample(int min_trials);

// The reference of a setting: half the time step, four times the iterations.
physics::PhysicsSettings referenceOf(const physics::PhysicsSettings& s);

// The largest finger slide of a trial (mm; 0 when no finger touched after closing).
double largestSlideMm(const physics::TrialResult& r);

// One case at a setting and at its reference.
struct FidelityPair {
  FidelityCase c;
  physics::TrialResult at, ref;
  double core_s = 0;  // CPU time of the trial at the setting
};

// How one setting agrees with its reference over the sample.
struct ConvergenceRow {
  double time_step_ms = 0;
  int solver_iterations = 0;
  long trials = 0;            // both runs stable
  double agreement = 0;       // fraction with the same success label (clean by default)
  double kappa = 0;           // Cohen's kappa of that label
  double outcome_agreement = 0;  // fraction with the same graded outcome
  double tilt_deg = 0, slide_mm = 0, shift_mm = 0;  // mean absolute differences, held in both
  double core_s_per_trial = 0;  // CPU time of the setting's trial (not the reference's)
  bool converged = false;       // agreement >= 0.97, kappa >= 0.9, means within 2 deg / 2 mm
};

// Runs every case at `s` and at referenceOf(s) on `jobs` threads.
std::vector<FidelityPair> runConvergence(const std::vector<FidelityCase>& cases, const physics::PhysicsSettings& s,
                                         int jobs);
// The noise floor of any such comparison: every case at `s`, and again at `s` with its palm
// positioning error scaled by (1 + relative), which moves the drawn palm offset by `relative`
// times it (about 0.2 um for 1e-4 at the sample's 2 mm). A label that flips under that is
// decided by the trial's sensitivity to its initial state (a grip on the edge of holding, which
// finger touches first), not by the solver: no reference can agree better than this.
std::vector<FidelityPair> runSensitivity(const std::vector<FidelityCase>& cases, const physics::PhysicsSettings& s,
                                         int jobs, double relative = 1e-4);
// The disturbance phase's convergence: every case at `s` and at referenceOf(s), the phase on
// (resisted_force_n and resisted_torque_nmm are measured only then).
std::vector<FidelityPair> runDisturbanceConvergence(const std::vector<FidelityCase>& cases,
                                                    const physics::PhysicsSettings& s, int jobs);
ConvergenceRow summarise(const std::vector<FidelityPair>& pairs, const physics::PhysicsSettings& s);

// The friction-law ramp (physics::runSlipRamp) in the brick's best grip, weight 0.2.
struct FrictionRampRow {
  double mu = 0;
  physics::SlipRampResult r;
};
std::vector<FrictionRampRow> frictionRamp(const std::vector<double>& mus, const physics::PhysicsSettings& s);

}  // namespace gripsim::campaign
