#include "gripsim/configuration.hpp"

#include <gtest/gtest.h>

#include "gripsim/criteria.hpp"

using namespace gripsim;

namespace {
// The worked check of docs/design.md §Configurations: a disk of radius 40, thumb at (0, -40),
// fingers at (+-34.64, 20).
Grasp diskGrasp() {
  Grasp g;
  g.contacts_mm = {Vec2(0, -40), Vec2(40 * std::cos(kPi / 6), 20), Vec2(-40 * std::cos(kPi / 6), 20)};
  for (int i = 0; i < 3; ++i) g.normals[i] = -g.contacts_mm[i].normalized();
  g.focus_mm = {0, 0};
  g.regions = {0, 1, 2};
  return g;
}
}  // namespace

TEST(Configuration, DesignWorkedCheck) {
  Configuration c;
  ASSERT_EQ(solveConfiguration(diskGrasp(), 0, Vec2(0, 1), ConfigurationParams{}, &c), Infeasible::None);
  EXPECT_NEAR(c.spread_rad, kPi / 3, 1e-9);
  EXPECT_NEAR(c.palm.centre_mm.x(), 0, 1e-9);
  EXPECT_NEAR(c.palm.centre_mm.y(), 25 * std::tan(kPi / 6), 1e-9);  // 14.43
  EXPECT_NEAR(c.real_focus_mm.norm(), 0, 1e-9);
  for (double d : c.deviation_rad) EXPECT_NEAR(d, 0, 1e-9);
  EXPECT_NEAR(forceLineC1(c.deviation_rad, 0.4), 0, 1e-12);
  EXPECT_NEAR(c.extension_mm[kThumb], 40 + 25 * std::tan(kPi / 6), 1e-9);
  // F1 sits at x < 0 in the palm frame.
  EXPECT_LT(c.palm.toPalm(c.contacts_mm[kF1]).x(), 0);
  EXPECT_GT(c.palm.toPalm(c.contacts_mm[kF2]).x(), 0);
}

TEST(Configuration, FingerLinesPassThroughTheContacts) {
  // Round trip of the kinematics: each finger's line in the palm frame goes through its contact.
  Grasp g = diskGrasp();
  g.contacts_mm[1] = 40 * unitFromAngle(0.3);
  g.normals[1] = -g.contacts_mm[1].normalized();
  const ConfigurationParams params;
  for (double phi_deg : {-20.0, -5.0, 0.0, 7.0, 15.0}) {
    Configuration c;
    const Vec2 push = rotate(Vec2(0, 1), phi_deg * kPi / 180);
    if (solveConfiguration(g, 0, push, params, &c) != Infeasible::None) continue;
    for (int f = 0; f < 3; ++f) {
      const FingerLine line = fingerLine(params.hand, f, c.spread_rad);
      const Vec2 p = c.palm.toPalm(c.contacts_mm[f]);
      EXPECT_NEAR(cross(line.push, p - line.base_mm), 0, 1e-7) << "finger " << f << " phi " << phi_deg;
      EXPECT_TRUE(c.palm.dirToWorld(line.push).isApprox(c.forces[f], 1e-9));
    }
  }
}

TEST(Configuration, InfeasibleCasesAreNamed) {
  Configuration c;
  const ConfigurationParams params;
  // Thumb line rotated so that both other contacts are on one side.
  EXPECT_EQ(solveConfiguration(diskGrasp(), 0, Vec2(1, 0), params, &c), Infeasible::SameSide);
  // A wide triangle of contacts on a large object needs a spread over 90 degrees.
  Grasp wide;
  wide.contacts_mm = {Vec2(0, -10), Vec2(100, 0), Vec2(-100, 0)};
  wide.normals = {Vec2(0, 1), Vec2(-1, 0.5).normalized(), Vec2(1, 0.5).normalized()};
  EXPECT_EQ(solveConfiguration(wide, 0, Vec2(0, 1), params, &c), Infeasible::SpreadTooWide);
  // A huge disk: contacts beyond the fingers' reach.
  Grasp huge = diskGrasp();
  for (auto& p : huge.contacts_mm) p *= 10;
  EXPECT_EQ(solveConfiguration(huge, 0, Vec2(0, 1), params, &c), Infeasible::OutOfReach);
}

TEST(Configuration, SearchKeepsTheBestForceLine) {
  // The disk grasp is symmetric: the best thumb direction is its normal and C1 is zero.
  const std::vector<Configuration> cs = generateConfigurations({diskGrasp()}, ConfigurationParams{}, 0.4);
  ASSERT_EQ(cs.size(), 3u);
  for (const Configuration& c : cs) EXPECT_NEAR(forceLineC1(c.deviation_rad, 0.4), 0, 1e-6);
}

TEST(Configuration, TwoFingerGraspGivesOneSideBySideConfiguration) {
  Grasp g;
  g.two_finger = true;
  g.contacts_mm = {Vec2(25, -30), Vec2(-25, -30), Vec2(0, 30)};
  g.normals = {Vec2(0, 1), Vec2(0, 1), Vec2(0, -1)};
  g.regions = {0, 0, 1};
  g.focus_mm = (g.contacts_mm[0] + g.contacts_mm[1] + g.contacts_mm[2]) / 3;
  const std::vector<Configuration> cs = generateConfigurations({g}, ConfigurationParams{}, 0.4);
  ASSERT_EQ(cs.size(), 1u);
  const Configuration& c = cs[0];
  EXPECT_TRUE(c.two_finger);
  EXPECT_NEAR(c.spread_rad, 0, 1e-12);
  for (double d : c.deviation_rad) EXPECT_NEAR(d, 0, 1e-9);
  // Extensions are balanced by sliding the palm along the thumb line.
  EXPECT_NEAR(c.extension_mm[0], c.extension_mm[2], 1e-6);
  EXPECT_NEAR(c.palm.toPalm(c.contacts_mm[kF1]).x(), -25, 1e-9);
}
