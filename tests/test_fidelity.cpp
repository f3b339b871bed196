// The physics oracle's convergence study (issue 13): the sample's strata, the agreement
// statistics on pairs worked out by hand, and a small study of the default settings against
// their reference (half the time step, four times the iterations): the full one, over 252
// trials, is `gripsim fidelity` (results/fidelity/).
#include "gripsim/campaign/fidelity.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <set>

#include "gripsim/io/shape_source.hpp"

using namespace gripsim;
using campaign::FidelityPair;

namespace {

FidelityPair pair(bool at, bool ref, double tilt_at = 0, double tilt_ref = 0) {
  FidelityPair p;
  p.at.outcome = at ? physics::TrialOutcome::Clean : physics::TrialOutcome::Dropped;
  p.ref.outcome = ref ? physics::TrialOutcome::Clean : physics::TrialOutcome::Dropped;
  p.at.success = at;
  p.ref.success = ref;
  p.at.rotation_out_of_plane_deg = tilt_at;
  p.ref.rotation_out_of_plane_deg = tilt_ref;
  p.core_s = 0.5;
  return p;
}

}  // namespace

TEST(Fidelity, SampleCoversEveryShapeRankAndCondition) {
  const auto all = campaign::fidelitySample(100000);
  EXPECT_EQ(all.size(), io::builtinShapeNames().size() * 3 * 6);
  const auto some = campaign::fidelitySample(30);
  ASSERT_EQ(some.size(), 30u);
  std::set<std::string> shapes;
  std::set<double> mus, weights;
  std::set<int> ranks;
  for (const auto& c : some) {
    shapes.insert(c.shape);
    mus.insert(c.conditions.mu);
    weights.insert(c.conditions.weight);
    ranks.insert(c.rank);
  }
  EXPECT_EQ(shapes.size(), io::builtinShapeNames().size());
  EXPECT_EQ(mus.size(), 3u);
  EXPECT_EQ(weights.size(), 2u);
  EXPECT_GT(ranks.size(), 2u);  // the best, the second and the worst of several shapes
}

TEST(Fidelity, ReferenceHalvesTheStepAndQuadruplesTheIterations) {
  physics::PhysicsSettings s;
  s.time_step_s = 0.002;
  s.solver_iterations = 30;
  const auto r = campaign::referenceOf(s);
  EXPECT_DOUBLE_EQ(r.time_step_s, 0.001);
  EXPECT_EQ(r.solver_iterations, 120);
}

// 10 pairs: 4 held at both, 4 dropped at both, 2 disagreeing. Agreement 0.8; chance agreement
// (5/10 * 5/10 + 5/10 * 5/10 with 5 clean at each) 0.5; kappa (0.8 - 0.5) / 0.5 = 0.6.
TEST(Fidelity, SummaryAgreementAndKappaByHand) {
  std::vector<FidelityPair> pairs;
  for (int i = 0; i < 4; ++i) pairs.push_back(pair(true, true, 1.0, 2.0));
  for (int i = 0; i < 4; ++i) pairs.push_back(pair(false, false));
  pairs.push_back(pair(true, false));
  pairs.push_back(pair(false, true));
  const auto row = campaign::summarise(pairs, physics::PhysicsSettings{});
  EXPECT_EQ(row.trials, 10);
  EXPECT_DOUBLE_EQ(row.agreement, 0.8);
  EXPECT_NEAR(row.kappa, 0.6, 1e-12);
  EXPECT_DOUBLE_EQ(row.tilt_deg, 1.0);  // over the 4 held at both
  EXPECT_DOUBLE_EQ(row.core_s_per_trial, 0.5);
  EXPECT_FALSE(row.converged);
}

// The small version of the study: 30 trials of the sample at the default settings and at
// their reference. The bar (97 % label agreement, kappa 0.9, tilt, slide and shift
// within 2 deg / 2 mm) is not met by any setting in the full study (results/fidelity/: 93 %,
// kappa 0.86, slide 4 mm at the default): this guards against the oracle getting worse than
// it is, at two flips in 30 and mean differences within 2 deg / 2 mm / 3 mm of slide.
TEST(Fidelity, DefaultSettingsAgreeWithTheirReferenceOnThirtyTrials) {
  const physics::PhysicsSettings defaults;
  const auto pairs = campaign::runConvergence(campaign::fidelitySample(30), defaults, 2);
  const auto row = campaign::summarise(pairs, defaults);
  std::printf("30 trials at %g ms, %d iterations: agreement %.3f, kappa %.3f, tilt %.2f deg, slide %.2f mm, "
              "shift %.2f mm\n", row.time_step_ms, row.solver_iterations, row.agreement, row.kappa, row.tilt_deg,
              row.slide_mm, row.shift_mm);
  EXPECT_EQ(row.trials, 30);
  EXPECT_GE(row.agreement, 28.0 / 30.0 - 1e-12);
  EXPECT_LE(row.tilt_deg, 2.0);
  EXPECT_LE(row.slide_mm, 3.0);
  EXPECT_LE(row.shift_mm, 2.0);
}

// The sensitivity run compares a setting with itself, the positioning error scaled by
// 1 + relative: at 0 every trial repeats exactly, at 0.5 the drawn palm offset is 1.5 times.
TEST(Fidelity, SensitivityRunScalesOnlyThePositioningError) {
  const physics::PhysicsSettings defaults;
  const auto cases = campaign::fidelitySample(3);
  const auto same = campaign::runSensitivity(cases, defaults, 2, 0.0);
  const auto row = campaign::summarise(same, defaults);
  EXPECT_EQ(row.trials, 3);
  EXPECT_DOUBLE_EQ(row.agreement, 1.0);
  EXPECT_DOUBLE_EQ(row.tilt_deg, 0.0);
  for (const auto& p : same) EXPECT_EQ(p.at.steps, p.ref.steps);
  for (const auto& p : campaign::runSensitivity(cases, defaults, 2, 0.5))
    EXPECT_NEAR(p.ref.applied_palm_offset_mm, 1.5 * p.at.applied_palm_offset_mm, 1e-9);
}

// MuJoCo (issue 14) at its defaults meets the bar on the same 30 trials: at least 29
// labels agree, kappa 0.9, and tilt, slide and shift within 2 deg / 2 mm
// (results/fidelity/mujoco/: 99 % over the 252 of the full study).
TEST(Fidelity, MujocoDefaultsMeetTheConvergenceBarOnThirtyTrials) {
  physics::PhysicsSettings mujoco;
  mujoco.engine = physics::EngineKind::Mujoco;
  const auto row = campaign::summarise(campaign::runConvergence(campaign::fidelitySample(30), mujoco, 2), mujoco);
  std::printf("MuJoCo, 30 trials at %g ms: agreement %.3f, kappa %.3f, tilt %.2f deg, slide %.2f mm, shift %.2f mm\n",
              row.time_step_ms, row.agreement, row.kappa, row.tilt_deg, row.slide_mm, row.shift_mm);
  EXPECT_EQ(row.trials, 30);
  EXPECT_GE(row.agreement, 29.0 / 30.0 - 1e-12);
  EXPECT_GE(row.kappa, 0.9);
  EXPECT_LE(row.tilt_deg, 2.0);
  EXPECT_LE(row.slide_mm, 2.0);
  EXPECT_LE(row.shift_mm, 2.0);
}
