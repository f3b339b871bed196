#include "gripsim/grasp.hpp"

#include <gtest/gtest.h>

using namespace gripsim;

namespace {
Contour equilateral(double side) {
  std::vector<Vec2> v;
  for (int i = 0; i < 3; ++i) v.push_back(side / std::sqrt(3.0) * unitFromAngle(kPi / 2 + 2 * kPi * i / 3));
  return makeContour(v, "triangle");
}
double distanceToSegment(const Vec2& p, const Region& r) {
  const Vec2 d = r.b_mm - r.a_mm;
  const double t = std::clamp((p - r.a_mm).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (r.a_mm + t * d - p).norm();
}
}  // namespace

TEST(Grasp, EquilateralTriangleHasOneCentredGrasp) {
  const Contour c = equilateral(120);
  const auto regions = extractRegions(c);
  ASSERT_EQ(regions.size(), 3u);
  GraspCounts counts;
  const auto grasps = generateGrasps(c, regions, GraspParams{}, &counts);
  ASSERT_EQ(counts.three_finger, 1);
  const Grasp& g = grasps[0];
  EXPECT_FALSE(g.two_finger);
  EXPECT_NEAR((g.focus_mm - c.centroid_mm).norm(), 0, 1e-6);
  // The contacts are the feet of the perpendiculars from the focus: the sides' middles.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(distanceToSegment(g.contacts_mm[i], regions[g.regions[i]]), 0, 1e-9);
    EXPECT_NEAR(cross(g.normals[i], g.focus_mm - g.contacts_mm[i]), 0, 1e-9);
    EXPECT_NEAR((g.contacts_mm[i] - c.centroid_mm).norm(), 120 / (2 * std::sqrt(3.0)), 1e-6);
  }
}

TEST(Grasp, ForceClosureNeedsSpanningNormals) {
  // A square's sides: any three normals leave a half-plane empty, so no three-finger grasp;
  // opposite sides give two-finger grasps.
  const Contour c = makeContour({{0, 0}, {80, 0}, {80, 80}, {0, 80}}, "square");
  GraspCounts counts;
  const auto grasps = generateGrasps(c, extractRegions(c), GraspParams{}, &counts);
  EXPECT_EQ(counts.three_finger, 0);
  EXPECT_EQ(counts.not_spanning, 4);
  EXPECT_EQ(counts.two_finger, 4);
  for (const Grasp& g : grasps) {
    EXPECT_TRUE(g.two_finger);
    EXPECT_EQ(g.regions[0], g.regions[1]);
    EXPECT_NEAR((g.contacts_mm[0] - g.contacts_mm[1]).norm(), 50, 1e-9);  // F1, F2 side by side
  }
}

TEST(Grasp, DiskGraspsAreForceClosureWithFeetOnTheirRegions) {
  std::vector<Vec2> v;
  for (int i = 0; i < 360; ++i) v.push_back(40 * unitFromAngle(2 * kPi * i / 360));
  const Contour c = makeContour(v, "disk");
  const auto regions = extractRegions(c);
  const auto grasps = generateGrasps(c, regions, GraspParams{});
  ASSERT_FALSE(grasps.empty());
  for (const Grasp& g : grasps) {
    if (g.two_finger) continue;
    for (int i = 0; i < 3; ++i) {
      EXPECT_LT(distanceToSegment(g.contacts_mm[i], regions[g.regions[i]]), 1e-9);
      EXPECT_NEAR(cross(g.normals[i], g.focus_mm - g.contacts_mm[i]), 0, 1e-9);
    }
    // The focus of a disk's grasp stays near its centre (within the cones' intersection).
    EXPECT_LT(g.focus_mm.norm(), 40 * 0.2 + 1);
  }
}

TEST(Grasp, FocusOffTheSegmentsIsRejected) {
  const Contour c = equilateral(120);
  const auto regions = extractRegions(c);
  EXPECT_TRUE(graspFromFocus(regions, {0, 1, 2}, c.centroid_mm).has_value());
  EXPECT_FALSE(graspFromFocus(regions, {0, 1, 2}, c.centroid_mm + Vec2(500, 0)).has_value());
}

TEST(Grasp, ZeroDisplacementReproducesTheGrasp) {
  const Contour c = makeContour({{0, 0}, {120, 0}, {120, 60}, {0, 60}}, "brick");
  const auto regions = extractRegions(c);
  for (const Grasp& g : generateGrasps(c, regions, GraspParams{})) {
    const auto same = displaceGrasp(g, regions, Vec2(0, 0), GraspParams{});
    ASSERT_TRUE(same.has_value());
    for (int i = 0; i < 3; ++i) EXPECT_LT((same->contacts_mm[i] - g.contacts_mm[i]).norm(), 1e-9);
    if (regions[g.regions[0]].length_mm() < 80) continue;  // no slack on the short sides
    const auto moved = displaceGrasp(g, regions, Vec2(1, 1), GraspParams{});
    ASSERT_TRUE(moved.has_value());
    EXPECT_GT((moved->contacts_mm[2] - g.contacts_mm[2]).norm(), 0.5);
  }
}
