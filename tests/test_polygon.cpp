// Planar polygons: area, convex partition, outline simplification and exact prism mass
// properties against hand-computed and analytic references (docs/design.md §Object).
#include "gripsim/polygon.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "gripsim/error.hpp"
#include "polygon_checks.hpp"

using gripsim::Vec2;
using gripsim::convexPartition;
using gripsim::polygonArea;
using gripsim::prismMassProperties;
using gripsim::testing::expectSimplifiedWithin;
using gripsim::testing::expectValidPartition;

namespace {

std::vector<Vec2> rectangle(double w, double h, double angle, Vec2 at) {
  std::vector<Vec2> r = {{-w / 2, -h / 2}, {w / 2, -h / 2}, {w / 2, h / 2}, {-w / 2, h / 2}};
  for (auto& v : r) v = gripsim::rotate(v, angle) + at;
  return r;
}

std::vector<Vec2> star(int points, double r_out, double r_in) {
  std::vector<Vec2> s;
  for (int i = 0; i < 2 * points; ++i) {
    const double a = gripsim::kPi * i / points;
    s.push_back((i % 2 ? r_in : r_out) * gripsim::unitFromAngle(a));
  }
  return s;
}

std::vector<Vec2> lShape() { return {{0, 0}, {60, 0}, {60, 20}, {20, 20}, {20, 80}, {0, 80}}; }

// A comb: a base bar with teeth, concave at every tooth root.
std::vector<Vec2> comb(int teeth) {
  std::vector<Vec2> c = {{0, 0}, {10.0 * (2 * teeth - 1), 0}};
  for (int t = teeth - 1; t >= 0; --t) {
    const double x0 = 20.0 * t;
    c.push_back({x0 + 10, 40});
    c.push_back({x0, 40});
    if (t > 0) {
      c.push_back({x0, 10});
      c.push_back({x0 - 10, 10});
    }
  }
  return c;
}

// Blob with concave and convex stretches, many vertices, like a silhouette contour.
std::vector<Vec2> wobbly(int n) {
  std::vector<Vec2> w;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * gripsim::kPi * i / n;
    const double r = 50 + 15 * std::sin(3 * a) + 6 * std::cos(7 * a);
    w.push_back(r * gripsim::unitFromAngle(a));
  }
  return w;
}

}  // namespace

TEST(Polygon, AreaIsPositiveCounterClockwiseAndNegativeClockwise) {
  auto r = rectangle(100, 50, 0.3, {40, -70});
  EXPECT_NEAR(polygonArea(r), 5000, 1e-9);
  std::reverse(r.begin(), r.end());
  EXPECT_NEAR(polygonArea(r), -5000, 1e-9);
  EXPECT_DOUBLE_EQ(polygonArea(lShape()), 2400);
}

TEST(Polygon, RectangleInertiaMatchesTheBox) {
  const double m = 0.3, h = 50;
  const auto mp = prismMassProperties(rectangle(100, 50, 0, {0, 0}), h, m);
  EXPECT_NEAR(mp.centre_mm.x(), 0, 1e-9);
  EXPECT_NEAR(mp.centre_mm.z(), 25, 1e-12);
  EXPECT_NEAR(mp.inertia_kgmm2(0, 0), m * (50 * 50 + h * h) / 12, 1e-9);
  EXPECT_NEAR(mp.inertia_kgmm2(1, 1), m * (100 * 100 + h * h) / 12, 1e-9);
  EXPECT_NEAR(mp.inertia_kgmm2(2, 2), m * (100 * 100 + 50 * 50) / 12, 1e-9);
  EXPECT_NEAR(mp.inertia_kgmm2(0, 1), 0, 1e-9);
}

TEST(Polygon, MovedRectangleHasTheSamePrincipalMoments) {
  const double m = 0.3, h = 50, angle = 0.5;
  const auto mp = prismMassProperties(rectangle(100, 50, angle, {200, -30}), h, m);
  EXPECT_NEAR(mp.centre_mm.x(), 200, 1e-9);
  EXPECT_NEAR(mp.centre_mm.y(), -30, 1e-9);
  EXPECT_NEAR(std::remainder(mp.principal_angle_rad - angle, gripsim::kPi / 2), 0, 1e-9);
  std::vector<double> got = {mp.principal_kgmm2.x(), mp.principal_kgmm2.y()};
  std::sort(got.begin(), got.end());
  EXPECT_NEAR(got[0], m * (50 * 50 + h * h) / 12, 1e-8);
  EXPECT_NEAR(got[1], m * (100 * 100 + h * h) / 12, 1e-8);
  EXPECT_NEAR(mp.principal_kgmm2.z(), m * (100 * 100 + 50 * 50) / 12, 1e-8);
}

TEST(Polygon, LShapeMatchesHandComputation) {
  // Two 1200 mm^2 bars: [0,60]x[0,20] and [0,20]x[20,80]; centroid (20, 30); about it
  // Sxx = 640000, Syy = 1360000, Sxy = -480000 mm^4; m/A = 1e-4 kg/mm^2, h = 30 mm.
  const auto mp = prismMassProperties(lShape(), 30, 0.24);
  EXPECT_NEAR(mp.centre_mm.x(), 20, 1e-9);
  EXPECT_NEAR(mp.centre_mm.y(), 30, 1e-9);
  EXPECT_NEAR(mp.inertia_kgmm2(0, 0), 136 + 18, 1e-9);
  EXPECT_NEAR(mp.inertia_kgmm2(1, 1), 64 + 18, 1e-9);
  EXPECT_NEAR(mp.inertia_kgmm2(2, 2), 200, 1e-9);
  EXPECT_NEAR(mp.inertia_kgmm2(0, 1), 48, 1e-9);
  // Principal moments are the eigenvalues of the in-plane block.
  const double mean = (154 + 82) / 2.0, r = std::hypot((154 - 82) / 2.0, 48.0);
  std::vector<double> got = {mp.principal_kgmm2.x(), mp.principal_kgmm2.y()};
  std::sort(got.begin(), got.end());
  EXPECT_NEAR(got[0], mean - r, 1e-9);
  EXPECT_NEAR(got[1], mean + r, 1e-9);
}

TEST(Polygon, PartitionPiecesAreConvexAndTileThePolygon) {
  expectValidPartition(rectangle(100, 50, 0.3, {5, 5}));
  expectValidPartition(lShape());
  expectValidPartition(star(5, 60, 25));
  expectValidPartition(star(12, 60, 45));
  expectValidPartition(comb(5));
  expectValidPartition(wobbly(400));
  EXPECT_EQ(convexPartition(lShape()).size(), 2u);
  EXPECT_EQ(convexPartition(comb(5)).size(), 6u);  // five teeth and the bar, at best
  // A 5-point star needs 3 pieces at least; Hertel-Mehlhorn stays within 4x the optimum.
  const auto s = convexPartition(star(5, 60, 25));
  EXPECT_GE(s.size(), 3u);
  EXPECT_LE(s.size(), 12u);
}

// The built-in shapes are checked the same way in test_object_body.cpp (they come from
// gripsim_io, which the core's tests do not link).
TEST(Polygon, SimplifiedOutlineStaysWithinTolerance) {
  const double tol = 0.25;
  expectSimplifiedWithin(wobbly(400), tol);
  expectSimplifiedWithin(star(12, 60, 45), tol);
  expectSimplifiedWithin(comb(5), tol);
  // A noisy circle loses most of its vertices.
  std::vector<Vec2> noisy;
  for (int i = 0; i < 720; ++i)
    noisy.push_back((50 + 0.05 * ((i * 7919) % 3 - 1)) * gripsim::unitFromAngle(2 * gripsim::kPi * i / 720));
  expectSimplifiedWithin(noisy, tol);
  EXPECT_LT(gripsim::simplifyOutline(noisy, tol).size(), 120u);
}

TEST(Polygon, ConvexPolygonWithCollinearPointsIsOnePiece) {
  std::vector<Vec2> r = {{0, 0}, {50, 0}, {100, 0}, {100, 25}, {100, 50}, {50, 50}, {0, 50}, {0, 25}};
  const auto pieces = convexPartition(r);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].size(), 4u);
  std::vector<Vec2> circle;
  for (int i = 0; i < 90; ++i) circle.push_back(40 * gripsim::unitFromAngle(2 * gripsim::kPi * i / 90));
  EXPECT_EQ(convexPartition(circle).size(), 1u);
}

TEST(Polygon, DegenerateOutlineIsAnInputError) {
  EXPECT_THROW(convexPartition({{0, 0}, {10, 0}, {20, 0}}), gripsim::InputError);
  EXPECT_THROW(convexPartition({{0, 0}, {0, 10}, {10, 0}}), gripsim::InputError);  // clockwise
}

TEST(Polygon, ConvexHullDropsInteriorAndCollinearPointsCounterClockwise) {
  const std::vector<Vec2> hull = gripsim::convexHull(
      {{0, 0}, {2, 0}, {1, 0}, {2, 2}, {0, 2}, {1, 1}, {0.5, 1.5}, {2, 2}, {0, 1}});
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_NEAR(polygonArea(hull), 4.0, 1e-12);
  EXPECT_EQ(gripsim::convexHull({{1, 1}, {1, 1}}).size(), 1u);
}

TEST(Polygon, ConvexPolygonsWithinAClearance) {
  const std::vector<Vec2> square = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  const std::vector<Vec2> right = {{13, 2}, {20, 2}, {20, 8}, {13, 8}};
  EXPECT_FALSE(gripsim::convexPolygonsWithin(square, right, 2.0));  // 3 mm apart
  EXPECT_TRUE(gripsim::convexPolygonsWithin(square, right, 4.0));
  const std::vector<Vec2> inside = {{4, 4}, {6, 4}, {5, 6}};
  EXPECT_TRUE(gripsim::convexPolygonsWithin(square, inside, 0.0));
  EXPECT_TRUE(gripsim::convexPolygonsWithin(inside, square, 0.0));
  // A diagonal gap only the triangle's own edge normal sees.
  const std::vector<Vec2> corner = {{11, 30}, {30, 11}, {30, 30}};
  EXPECT_FALSE(gripsim::convexPolygonsWithin(square, corner, 1.5));
  EXPECT_FALSE(gripsim::convexPolygonsWithin(corner, square, 1.5));
  const std::vector<Vec2> segment = {{5, 12}, {5, 20}};  // a degenerate hull: a segment
  EXPECT_FALSE(gripsim::convexPolygonsWithin(square, segment, 1.0));
  EXPECT_TRUE(gripsim::convexPolygonsWithin(square, segment, 3.0));
}
