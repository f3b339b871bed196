// The physics oracle's own checks (docs/design.md §Fidelity: the verdict must be physics,
// not solver artefact): the convergence study, which runs a stratified sample of trials at
// candidate solver settings and at a reference with half the time step and four times the
// solver iterations, and the friction-law ramp through the hand. `gripsim fidelity`
// writes both under results/fidelity/; a 30-trial study is a test.
#pragma once

#include <string>
#include <vector>

#include "gripsim/physics/physics_settings.hpp"
#include "gripsim/physics/trial.hpp"
#include "gripsim/physics/trial_samples.hpp"
#include "gripsim/io/shape_source.hpp"

namespace gripsim::campaign {

// One trial of the sample: a shape (a built-in name or a file, loaded at FidelityShapes'
// scale), a configuration of its rank, conditions.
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

// The probability study: the verdict of a grip as its success rate over `samples` perturbed
// trials (physics::sampleConditions), at two settings or engines on the same perturbed
// conditions. Each case's conditions are the grip's; its seed seeds the perturbations.
struct ProbabilityPair {
  FidelityCase c;
  physics::SampledVerdict at, ref;
};
// Every case's samples at `at` and at `ref`, on `jobs` threads over all trials. With a
// ref_seed_offset other than 0 the reference's perturbations are other draws (the case's seed
// xor it): two independent estimates of each grip's rate.
std::vector<ProbabilityPair> runProbability(const std::vector<FidelityCase>& cases, const physics::PhysicsSettings& at,
                                            const physics::PhysicsSettings& ref, int samples, int jobs,
                                            const physics::SamplePerturbation& perturbation = {},
                                            std::uint64_t ref_seed_offset = 0);

// How two runs of the probability study agree: single labels (every sample) and per-grip
// probabilities of the success label.
struct ProbabilityRow {
  long grips = 0;            // both runs stable in every sample
  int samples = 0;           // per grip
  long trials = 0;           // labels compared
  double agreement = 0, kappa = 0;  // of the single labels, sample by sample
  double p_mad = 0;          // mean over grips of |p_at - p_ref|
  double brier = 0;          // mean over every sample of (label_at - p_ref)^2
  double p_at_mean = 0, p_ref_mean = 0;
  long uncertain = 0;        // grips whose reference p is strictly between 0.1 and 0.9
};
ProbabilityRow summariseProbability(const std::vector<ProbabilityPair>& pairs, bool success_is_clean = true);

// Grips for the probability study: every shape's two best configurations and its worst, one
// condition each (mu 0.3, 0.8 or 1.5 and weight 1 or 3 in turn, palm error 2 mm), each case
// its own seed. Shapes: the built-in ones and then `files` (contours, images at `scale`,
// meshes); a shape with no feasible configuration is left out. Deterministic.
std::vector<FidelityCase> probabilitySample(const std::vector<std::string>& files, const io::ImageScale& scale);

// The friction-law ramp (physics::runSlipRamp) in the brick's best grip, weight 0.2, each mu
// in each of the four directions.
struct FrictionRampRow {
  double mu = 0;
  physics::SlipDirection direction = physics::SlipDirection::Down;
  physics::SlipRampResult r;
};
std::vector<FrictionRampRow> frictionRamp(const std::vector<double>& mus, const physics::PhysicsSettings& s);

}  // namespace gripsim::campaign
