#include <gtest/gtest.h>

#include <cmath>

#include "gripsim/proportion.hpp"

using gripsim::cohenKappa;
using gripsim::wilsonInterval;

// Values of Wilson's score interval from its closed form, computed by hand (z = 1.96).
TEST(Proportion, WilsonIntervalMatchesItsClosedForm) {
  const auto a = wilsonInterval(8, 10);
  EXPECT_DOUBLE_EQ(a.p, 0.8);
  EXPECT_NEAR(a.lo, 0.4902, 1e-4);
  EXPECT_NEAR(a.hi, 0.9433, 1e-4);
  const auto b = wilsonInterval(50, 100);
  EXPECT_NEAR(b.lo, 0.4038, 1e-4);
  EXPECT_NEAR(b.hi, 0.5962, 1e-4);
}

// At 0 or n successes the interval is not empty (the normal approximation's is) and stays in [0, 1].
TEST(Proportion, WilsonIntervalIsNeverEmptyAtTheEnds) {
  const auto none = wilsonInterval(0, 8), all = wilsonInterval(8, 8);
  EXPECT_DOUBLE_EQ(none.lo, 0);
  EXPECT_NEAR(none.hi, 0.3244, 1e-4);
  EXPECT_NEAR(all.lo, 0.6756, 1e-4);
  EXPECT_DOUBLE_EQ(all.hi, 1);
  const auto empty = wilsonInterval(0, 0);
  EXPECT_EQ(empty.trials, 0);
  EXPECT_DOUBLE_EQ(empty.lo, 0);
  EXPECT_DOUBLE_EQ(empty.hi, 1);
}

TEST(Proportion, WilsonIntervalNarrowsWithTrials) {
  EXPECT_LT(wilsonInterval(80, 100).hi - wilsonInterval(80, 100).lo, wilsonInterval(8, 10).hi - wilsonInterval(8, 10).lo);
}

// Cohen's kappa from the 2 x 2 counts (both, first only, second only, neither), by hand.
TEST(Proportion, CohenKappaByHand) {
  // 8 of 10 alike, each labelling half positive: p_e 0.5, kappa (0.8 - 0.5) / 0.5.
  EXPECT_NEAR(cohenKappa(4, 1, 1, 4), 0.6, 1e-12);
  // 7 of 10 alike, positive shares 0.7 and 0.6: p_e 0.7 0.6 + 0.3 0.4 = 0.54.
  EXPECT_NEAR(cohenKappa(5, 2, 1, 2), (0.7 - 0.54) / 0.46, 1e-12);
  EXPECT_DOUBLE_EQ(cohenKappa(2, 0, 0, 2), 1.0);
  EXPECT_DOUBLE_EQ(cohenKappa(0, 1, 1, 0), -1.0);
  EXPECT_NEAR(cohenKappa(1, 1, 1, 1), 0.0, 1e-12);  // agreement by chance alone
  EXPECT_TRUE(std::isnan(cohenKappa(3, 0, 0, 0)));  // p_e 1: every label alike
  EXPECT_TRUE(std::isnan(cohenKappa(0, 0, 0, 0)));  // no items
}
