// Verdicts as probabilities (trial_samples.hpp; gripsim simulate --samples).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "file_util.hpp"

#include "gripsim/io/shape_source.hpp"
#include "gripsim/physics/trial_samples.hpp"
#include "gripsim/ranking.hpp"

using namespace gripsim::physics;

namespace {

std::string runGripsim(const std::string& args, int* exit_code) {
  const CommandOutput r = capture(std::string(GRIPSIM_EXE) + " " + args + " 2>&1");
  *exit_code = r.exit_code;
  return r.out;
}

}  // namespace

// Each sample's conditions come from the grip's seed and its index alone, stay within the
// documented perturbation, and differ from sample to sample.
TEST(TrialSamples, SampleConditionsArePerturbedWithinTheirBoundsAndReproducible) {
  TrialConditions c;
  c.mu = 0.8;
  c.weight = 2;
  c.pos_error_mm = 2;
  c.seed = 42;
  const SamplePerturbation p;
  std::set<std::uint64_t> seeds;
  for (int k = 0; k < 50; ++k) {
    const TrialConditions s = sampleConditions(c, p, k);
    EXPECT_EQ(s.seed, sampleConditions(c, p, k).seed);
    seeds.insert(s.seed);
    EXPECT_NEAR(s.mu, c.mu, c.mu * p.mu_rel + 1e-12);
    EXPECT_NEAR(s.weight, c.weight, c.weight * p.mass_rel + 1e-12);
    EXPECT_DOUBLE_EQ(s.pos_error_mm, std::hypot(2.0, p.palm_mm));
    EXPECT_DOUBLE_EQ(s.yaw_error_deg, p.yaw_deg);
  }
  EXPECT_EQ(seeds.size(), 50u);
  EXPECT_NE(sampleConditions(c, p, 0).mu, sampleConditions(c, p, 1).mu);
}

// The counts add up, the rates are the Wilson intervals of the counts, and the verdict is the
// same on one thread and on three.
TEST(TrialSamples, VerdictIsTheSameWhateverTheThreadCount) {
  const gripsim::Contour brick = gripsim::io::builtinShape("brick");
  const auto config = gripsim::rankContour(brick).best().config;
  PhysicsSettings p;
  p.disturbance = false;
  TrialConditions c;
  c.mu = 0.3;
  c.weight = 3;  // at the limit of the grip: some samples hold, some do not
  c.seed = 7;
  const SampledVerdict one = runSampled(brick, config, c, p, 6, {}, 1), three = runSampled(brick, config, c, p, 6, {}, 3);
  ASSERT_EQ(one.trials.size(), 6u);
  EXPECT_EQ(one.outcomes[0] + one.outcomes[1] + one.outcomes[2] + one.outcomes[3], 6);
  EXPECT_EQ(one.clean.successes, one.outcomes[0]);
  EXPECT_EQ(one.held_or_clean.successes, one.outcomes[0] + one.outcomes[1]);
  EXPECT_LE(one.clean.lo, one.clean.p);
  EXPECT_GE(one.clean.hi, one.clean.p);
  EXPECT_EQ(one.outcomes, three.outcomes);
  for (std::size_t k = 0; k < 6; ++k)
    EXPECT_EQ(one.trials[k].result.rotation_out_of_plane_deg, three.trials[k].result.rotation_out_of_plane_deg);
}

TEST(TrialSamples, SimulateSamplesPrintsTheRatesWithTheirIntervals) {
  int code = -1;
  const std::string out = runGripsim("simulate brick --mu 1 --samples 4 --no-disturbance --json", &code);
  ASSERT_EQ(code, 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j.at("samples"), 4);
  EXPECT_EQ(j.at("trials").size(), 4u);
  EXPECT_DOUBLE_EQ(j.at("p_clean").get<double>(), 1.0);  // the brick's best grip at mu 1 holds
  EXPECT_GT(j.at("p_clean_lo").get<double>(), 0.4);
  EXPECT_DOUBLE_EQ(j.at("p_clean_hi").get<double>(), 1.0);
  EXPECT_EQ(j.at("outcomes").at("clean"), 4);
  EXPECT_TRUE(j.contains("perturbation"));
  const std::string table = runGripsim("simulate brick --mu 1 --samples 2 --no-disturbance", &code);
  ASSERT_EQ(code, 0) << table;
  EXPECT_NE(table.find("p_clean"), std::string::npos);
  EXPECT_NE(table.find("Wilson 95 %"), std::string::npos);
  runGripsim("simulate brick --samples 0", &code);
  EXPECT_EQ(code, 2);
}
