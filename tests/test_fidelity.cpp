// The physics oracle's convergence study (docs/design.md §Fidelity): the sample's strata, the
// agreement statistics on pairs worked out by hand, and a small study of the default settings
// against their reference (half the time step, four times the iterations): the full one, over 252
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

// The probability study's summary by hand: two grips of four samples each. Grip A: labels at
// the setting 1 1 0 0, at the reference 1 1 1 0 (p 0.5 against 0.75); grip B: 0 0 0 0 against
// 0 0 0 0. Single labels agree in 7 of 8; p MAD (0.25 + 0) / 2; Brier over the 8 samples
// against the reference's rate: A (0.0625 * 2 + 0.5625 * 2) + B 0 = 1.25, / 8.
TEST(Fidelity, ProbabilitySummaryByHand) {
  auto verdict = [](std::vector<bool> clean) {
    physics::SampledVerdict v;
    int n = 0;
    for (bool c : clean) {
      physics::SampledTrial t;
      t.result.outcome = c ? physics::TrialOutcome::Clean : physics::TrialOutcome::Dropped;
      ++v.outcomes[static_cast<std::size_t>(t.result.outcome)];
      n += c;
      v.trials.push_back(t);
    }
    v.clean = wilsonInterval(n, static_cast<int>(clean.size()));
    v.held_or_clean = v.clean;
    return v;
  };
  campaign::ProbabilityPair a, b;
  a.at = verdict({true, true, false, false});
  a.ref = verdict({true, true, true, false});
  b.at = verdict({false, false, false, false});
  b.ref = verdict({false, false, false, false});
  const auto row = campaign::summariseProbability({a, b});
  EXPECT_EQ(row.grips, 2);
  EXPECT_EQ(row.trials, 8);
  EXPECT_DOUBLE_EQ(row.agreement, 7.0 / 8.0);
  EXPECT_DOUBLE_EQ(row.p_mad, 0.125);
  EXPECT_DOUBLE_EQ(row.brier, 1.25 / 8.0);
  EXPECT_EQ(row.uncertain, 1);  // A's reference rate 0.75
}

// The probability study's grips: every built-in shape and every shape file given, three
// configurations each (fewer where a shape has fewer), each its own seed.
TEST(Fidelity, ProbabilitySampleTakesTheShapeFilesToo) {
  io::ImageScale scale;
  scale.size_mm = 110;
  const std::string bone = std::string(GRIPSIM_TEST_DATA) + "/mpeg7/bone-1.png";
  const auto grips = campaign::probabilitySample({bone}, scale);
  std::set<std::string> shapes;
  std::set<std::uint64_t> seeds;
  for (const auto& g : grips) {
    shapes.insert(g.shape);
    seeds.insert(g.conditions.seed);
  }
  EXPECT_EQ(shapes.size(), io::builtinShapeNames().size() + 1);
  EXPECT_TRUE(shapes.count(bone));
  EXPECT_EQ(seeds.size(), grips.size());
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

// MuJoCo at its defaults meets the convergence bar on the same 30 trials: at least 29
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
