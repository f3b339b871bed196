#include "gripsim/criteria.hpp"

#include <gtest/gtest.h>

using namespace gripsim;

namespace {
const CriteriaParams kParams;  // mu 0.4, lambda 2 mm, W 1, eta 101.5 mm

// Three long regions around an equilateral triangle of side 120 with contacts at their middles.
struct Equilateral {
  std::vector<Region> regions;
  Grasp grasp;
  ObjectFeatures obj{};
  Equilateral() {
    const double r_in = 120 / (2 * std::sqrt(3.0));  // inradius
    for (int i = 0; i < 3; ++i) {
      const double a = kPi / 2 + 2 * kPi * i / 3;
      const Vec2 n = -unitFromAngle(a);                 // inward
      const Vec2 mid = r_in * unitFromAngle(a);
      const Vec2 t = -perpLeft(n);
      Region r;
      r.index = i;
      r.inward_normal = n;
      r.a_mm = mid - 40 * t;
      r.b_mm = mid + 40 * t;
      regions.push_back(r);
      grasp.contacts_mm[i] = mid;
      grasp.normals[i] = n;
      grasp.regions[i] = i;
    }
    grasp.focus_mm = {0, 0};
    obj = {120 * 120 * std::sqrt(3.0) / 4, Vec2(0, 0), 30};
  }
};
}  // namespace

TEST(Criteria, EquilateralGraspIsIdeal) {
  const Equilateral e;
  const CriteriaValues v = graspCriteria(e.grasp, e.regions, e.obj, kParams);
  EXPECT_NEAR(v[S1], 0, 1e-9);        // equilateral contact triangle
  EXPECT_NEAR(v[S2], 1, 1e-9);        // contacts at the middles of the sides: a quarter of the area
  EXPECT_NEAR(v[S3], 0, 1e-12);       // contacts 40 mm from every end
  EXPECT_NEAR(v[S4], 1, 1e-12);       // flat regions
  EXPECT_NEAR(v[G1], 0, 1e-9);        // forces 120 degrees apart
  EXPECT_NEAR(v[G2], 0, 1e-9);        // focus on the centroid
  EXPECT_NEAR(graspQuality(v), 2, 1e-9);
}

TEST(Criteria, GraspingMarginPenalisesContactsNearRegionEnds) {
  Equilateral e;
  // Move region 0 so that its contact is 0.5 mm from an end: q = 2 / 0.5 - 1 = 3.
  const Vec2 t = (e.regions[0].b_mm - e.regions[0].a_mm).normalized();
  e.regions[0].a_mm = e.grasp.contacts_mm[0] - 0.5 * t;
  EXPECT_NEAR(graspCriteria(e.grasp, e.regions, e.obj, kParams)[S3], 3, 1e-9);
}

TEST(Criteria, CurvatureAndWeight) {
  Equilateral e;
  e.regions[0].curvature = 0.2;   // concave helps
  e.regions[1].curvature = -0.1;  // convex hurts
  const CriteriaValues v = graspCriteria(e.grasp, e.regions, e.obj, kParams);
  EXPECT_NEAR(v[S4], 1 - 0.1, 1e-12);
  CriteriaParams heavy = kParams;
  heavy.weight = 2;
  e.grasp.focus_mm = {6, 0};
  const CriteriaValues h = graspCriteria(e.grasp, e.regions, e.obj, heavy);
  EXPECT_NEAR(h[S2], 2, 1e-9);            // S2 scales with W
  EXPECT_NEAR(h[G2], 6.0 / (30.0 / 2), 1e-9);  // N_G2 = mean semi-axis / W
}

TEST(Criteria, ForceArrangementGrowsTowardsOpposition) {
  std::array<Vec2, 3> n = {unitFromAngle(0), unitFromAngle(2 * kPi / 3), unitFromAngle(4 * kPi / 3)};
  Equilateral e;
  e.grasp.normals = n;
  EXPECT_NEAR(graspCriteria(e.grasp, e.regions, e.obj, kParams)[G1], 0, 1e-9);
  e.grasp.normals = {unitFromAngle(0), unitFromAngle(kPi / 2), unitFromAngle(kPi)};
  // phi = 90, 90, 180 deg: the product vanishes, the criterion is infinite.
  EXPECT_TRUE(std::isinf(graspCriteria(e.grasp, e.regions, e.obj, kParams)[G1]));
  e.grasp.normals = {unitFromAngle(0), unitFromAngle(kPi / 2), unitFromAngle(5 * kPi / 4)};
  const double expect = (kPi * kPi * kPi / 27) / ((kPi / 2) * (kPi / 4) * (kPi / 4)) - 1;
  EXPECT_NEAR(graspCriteria(e.grasp, e.regions, e.obj, kParams)[G1], expect, 1e-9);
}

TEST(Criteria, ForceLineThreshold) {
  const double v = std::atan(0.4);
  // All deviations at half the threshold: exactly the normalisation value.
  EXPECT_NEAR(forceLineC1({v / 2, v / 2, v / 2}, 0.4), 1, 1e-12);
  // One force outside the friction cone triples the value.
  const double inside = forceLineC1({v * 0.99, 0, 0}, 0.4), outside = forceLineC1({v * 1.01, 0, 0}, 0.4);
  EXPECT_NEAR(outside / inside, 3 * (1.01 * 1.01) / (0.99 * 0.99), 1e-9);
}

TEST(Criteria, ConfigurationCriteria) {
  const Equilateral e;
  Configuration c;
  c.contacts_mm = e.grasp.contacts_mm;
  c.normals = e.grasp.normals;
  c.forces = e.grasp.normals;
  c.regions = e.grasp.regions;
  c.real_focus_mm = {3, 4};
  c.extension_mm = {100, 100, 110};
  c.spread_rad = 75 * kPi / 180;
  const CriteriaValues v = configurationCriteria(c, e.grasp, e.regions, e.obj, kParams);
  EXPECT_NEAR(v[C1], 0, 1e-12);
  EXPECT_NEAR(v[C2], 5 / (101.5 * 0.4 / 2), 1e-9);
  EXPECT_NEAR(v[C3], (0 + 100 + 100) / (101.5 * 101.5), 1e-9);
  EXPECT_NEAR(v[C4], (kPi / 6) / (kPi / 2 - c.spread_rad) - 1, 1e-9);  // = 1 at 75 deg
  EXPECT_NEAR(v[C4], 1, 1e-9);
  EXPECT_NEAR(v[C5], 5 / 30.0, 1e-9);
  EXPECT_NEAR(v[C6], 110 - 101.5, 1e-9);
  c.spread_rad = kPi / 3;
  EXPECT_EQ(configurationCriteria(c, e.grasp, e.regions, e.obj, kParams)[C4], 0);  // spread <= 60 deg
  // The overall quality is the plain sum of the ten (the thesis's Duck check sums to 3.23).
  CriteriaValues duck{0.00, 0.01, 0.31, 0.00, 0.78, 0.00, 0.45, 0.73, 0.00, 0.95, 0.10, 0.78};
  EXPECT_NEAR(configurationQuality(duck), 3.23, 1e-12);
}

TEST(Criteria, TwoFingerPointArrangement) {
  Equilateral e;
  Grasp g;
  g.two_finger = true;
  g.contacts_mm = {Vec2(25, 0), Vec2(-25, 0), Vec2(0, 50)};
  g.normals = {Vec2(0, 1), Vec2(0, 1), Vec2(0, -1)};
  g.regions = {0, 0, 1};
  g.focus_mm = (g.contacts_mm[0] + g.contacts_mm[1] + g.contacts_mm[2]) / 3;
  const double alpha = 2 * std::atan(25.0 / 50.0);
  // Isosceles: beta = gamma, so S1'' = alpha / 90 deg in both variants.
  EXPECT_NEAR(graspCriteria(g, e.regions, e.obj, kParams)[S1], alpha / (kPi / 2), 1e-9);
  EXPECT_EQ(graspCriteria(g, e.regions, e.obj, kParams)[G1], 0);
  g.contacts_mm[2] = {10, 50};
  const double a0 = angleBetween(g.contacts_mm[1] - g.contacts_mm[0], g.contacts_mm[2] - g.contacts_mm[0]);
  const double a1 = angleBetween(g.contacts_mm[0] - g.contacts_mm[1], g.contacts_mm[2] - g.contacts_mm[1]);
  const double a2 = kPi - a0 - a1;
  EXPECT_NEAR(graspCriteria(g, e.regions, e.obj, kParams)[S1], (a2 + 3 * std::abs(a0 - a1)) / (kPi / 2), 1e-9);
  CriteriaParams text = kParams;
  text.s1_text_two_finger = true;
  EXPECT_NEAR(graspCriteria(g, e.regions, e.obj, text)[S1], (a2 + std::abs(a0 - a1)) / (kPi / 2), 1e-9);
}
