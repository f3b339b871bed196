#include "gripsim/regions.hpp"

#include <gtest/gtest.h>

using namespace gripsim;

namespace {
std::vector<Vec2> arcPolygon(double r, int n) {
  std::vector<Vec2> v;
  for (int i = 0; i < n; ++i) v.push_back(r * unitFromAngle(2 * kPi * i / n));
  return v;
}
}  // namespace

TEST(Regions, RectangleGivesOneStraightRegionPerSide) {
  const Contour c = makeContour({{0, 0}, {100, 0}, {100, 50}, {0, 50}}, "rect");
  const auto regions = extractRegions(c);
  ASSERT_EQ(regions.size(), 4u);
  for (const Region& r : regions) {
    EXPECT_NEAR(r.curvature, 0, 0.01);  // flat, to the blur of the corners
    // The straight part runs into the corners (to within a sample).
    const bool long_side = std::abs(r.inward_normal.y()) > 0.5;
    EXPECT_NEAR(r.length_mm(), long_side ? 100.0 : 50.0, 1.5);
    // The inward normal points to the centre.
    EXPECT_GT(r.inward_normal.dot(Vec2(50, 25) - 0.5 * (r.a_mm + r.b_mm)), 0);
  }
}

TEST(Regions, DiskIsSplitIntoArcsOfBoundedTurning) {
  const Contour c = makeContour(arcPolygon(40, 720), "disk");
  const RegionParams p;
  const auto regions = extractRegions(c, p);
  const int expected = static_cast<int>(std::ceil(2 * kPi / p.max_turning_rad));
  EXPECT_EQ(static_cast<int>(regions.size()), expected);
  for (const Region& r : regions) {
    EXPECT_NEAR(r.curvature, -p.curvature_window_mm / 40, 0.01);  // convex: negative
    EXPECT_LE(r.length_mm() / 40, p.max_turning_rad + 0.02);      // arc turning bounded
    EXPECT_GE(r.length_mm(), p.min_region_mm);
  }
  for (size_t i = 0; i < regions.size(); ++i) EXPECT_EQ(regions[i].index, static_cast<int>(i));
}

TEST(Regions, ConcaveArcHasPositiveCurvature) {
  // A 120 x 60 block whose top is a concave arc of radius 100.
  std::vector<Vec2> v = {{-60, -30}, {60, -30}};
  const double half = std::asin(60.0 / 100.0);
  const Vec2 centre(0, 30 + 100 * std::cos(half));
  for (int i = 0; i <= 100; ++i) {
    const double a = -kPi / 2 + half - 2 * half * i / 100;
    v.push_back(centre + 100 * unitFromAngle(a));
  }
  const Contour c = makeContour(v, "saddle");
  bool found = false;
  for (const Region& r : extractRegions(c))
    if (r.inward_normal.y() < -0.9 && r.curvature > 0.05) found = true;
  EXPECT_TRUE(found);
}

TEST(Regions, ShortSidesMakeNoRegion) {
  RegionParams p;
  p.min_region_mm = 30;
  const Contour c = makeContour({{0, 0}, {100, 0}, {100, 20}, {0, 20}}, "bar");
  EXPECT_EQ(extractRegions(c, p).size(), 2u);  // the 20 mm ends are too short
}

TEST(Regions, InvariantUnderRigidMotionAndMirror) {
  const Contour c = makeContour({{0, 0}, {90, 0}, {110, 40}, {60, 70}, {40, 45}, {10, 60}}, "poly");
  const auto base = extractRegions(c);
  for (bool mirror : {false, true}) {
    const auto moved = extractRegions(transformContour(c, 0.7, {300, -20}, mirror));
    ASSERT_EQ(moved.size(), base.size());
    std::vector<double> a, b;
    for (const Region& r : base) a.push_back(r.length_mm());
    for (const Region& r : moved) b.push_back(r.length_mm());
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-6);
  }
}

TEST(Regions, ParamsValidation) {
  RegionParams p;
  EXPECT_TRUE(p.validate().empty());
  p.min_region_mm = -1;
  EXPECT_EQ(p.validate().field, "min_region_mm");
  EXPECT_EQ(p.validate().text(), "min_region_mm must be a positive number, got -1");
}
