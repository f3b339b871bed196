#include "gripsim/contour.hpp"

#include <gtest/gtest.h>

#include "gripsim/error.hpp"

using namespace gripsim;

namespace {
std::vector<Vec2> rectangle(double w, double h) { return {{0, 0}, {w, 0}, {w, h}, {0, h}}; }
std::vector<Vec2> regularPolygon(int n, double r) {
  std::vector<Vec2> v;
  for (int i = 0; i < n; ++i) v.push_back(r * unitFromAngle(2 * kPi * i / n));
  return v;
}
}  // namespace

TEST(Contour, RectangleFeaturesMatchAnalyticValues) {
  const Contour c = makeContour(rectangle(100, 50), "rect");
  EXPECT_NEAR(c.area_mm2, 5000, 1e-9);
  EXPECT_NEAR(c.centroid_mm.x(), 50, 1e-9);
  EXPECT_NEAR(c.centroid_mm.y(), 25, 1e-9);
  EXPECT_NEAR(c.perimeter_mm, 300, 1e-9);
  // Second moment of a w-wide rectangle along its width: w^2 / 12 = a^2 / 4.
  EXPECT_NEAR(c.semi_major_mm, 2 * std::sqrt(100.0 * 100.0 / 12), 1e-9);
  EXPECT_NEAR(c.semi_minor_mm, 2 * std::sqrt(50.0 * 50.0 / 12), 1e-9);
  EXPECT_NEAR(std::abs(std::sin(c.major_axis_rad)), 0, 1e-9);
}

TEST(Contour, DiskPolygonApproachesAnEllipseOfEqualAxes) {
  const Contour c = makeContour(regularPolygon(720, 40), "disk");
  EXPECT_NEAR(c.area_mm2, kPi * 1600, 1.0);
  EXPECT_NEAR(c.semi_major_mm, 40, 0.01);
  EXPECT_NEAR(c.semi_minor_mm, 40, 0.01);
  EXPECT_NEAR(c.centroid_mm.norm(), 0, 1e-9);
}

TEST(Contour, RotatedEllipseAxes) {
  std::vector<Vec2> v;
  for (int i = 0; i < 2000; ++i) {
    const double t = 2 * kPi * i / 2000;
    v.push_back(rotate(Vec2(80 * std::cos(t), 30 * std::sin(t)), 0.5) + Vec2(7, -3));
  }
  const Contour c = makeContour(v, "ellipse");
  EXPECT_NEAR(c.semi_major_mm, 80, 0.01);
  EXPECT_NEAR(c.semi_minor_mm, 30, 0.01);
  EXPECT_NEAR(c.major_axis_rad, 0.5, 1e-6);
  EXPECT_NEAR(c.centroid_mm.x(), 7, 1e-9);
}

TEST(Contour, ClockwiseInputIsStoredCounterClockwise) {
  auto v = rectangle(10, 20);
  std::reverse(v.begin(), v.end());
  const Contour c = makeContour(v, "cw");
  EXPECT_GT(c.area_mm2, 0);
  double a = 0;
  for (size_t i = 0; i < c.vertices.size(); ++i) a += cross(c.vertices[i], c.vertices[(i + 1) % c.vertices.size()]);
  EXPECT_GT(a, 0);
}

TEST(Contour, DuplicateAndClosingVerticesAreDropped) {
  const Contour c = makeContour({{0, 0}, {0, 0}, {10, 0}, {10, 10}, {0, 10}, {0, 0}}, "dup");
  EXPECT_EQ(c.vertices.size(), 4u);
}

TEST(Contour, BadOutlinesAreRejectedWithTheirSource) {
  auto expectError = [](std::vector<Vec2> v, const std::string& fragment) {
    try {
      makeContour(std::move(v), "in.txt");
      ADD_FAILURE() << "expected an error about " << fragment;
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), "in.txt");
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expectError({{0, 0}, {1, 1}}, "at least 3");
  expectError({{0, 0}, {1, 1}, {2, 2}, {3, 3}}, "no area");
  expectError({{0, 0}, {10, 10}, {10, 0}, {0, 10}}, "intersects itself");  // bow-tie
  expectError({{0, 0}, {NAN, 1}, {2, 0}}, "not finite");
  expectError({{0, 0}, {1e9, 1}, {2, 0}}, "absurdly far");
  // A spike folding back on itself.
  expectError({{0, 0}, {10, 0}, {10, 10}, {5, 10}, {5, 20}, {5, 10}, {0, 10}}, "intersects itself");
}

TEST(Contour, TransformKeepsFeatures) {
  const Contour c = makeContour(rectangle(30, 70), "r");
  const Contour t = transformContour(c, 1.1, {100, -50}, true);
  EXPECT_NEAR(t.area_mm2, c.area_mm2, 1e-9);
  EXPECT_NEAR(t.semi_major_mm, c.semi_major_mm, 1e-9);
  EXPECT_NEAR(t.perimeter_mm, c.perimeter_mm, 1e-9);
}

TEST(Contour, SamplingIsEvenAndCurvatureSigned) {
  const Contour disk = makeContour(regularPolygon(400, 40), "disk");
  const auto s = sampleContour(disk, 1.0, 10.0);
  EXPECT_NEAR(static_cast<double>(s.size()), 2 * kPi * 40, 1.0);
  // Convex: negative curvature of about window / radius.
  for (const auto& p : s) EXPECT_NEAR(p.curvature, -10.0 / 40, 0.02);
  // A concave notch gives positive curvature somewhere.
  const Contour notch = makeContour({{0, 0}, {40, 0}, {40, 40}, {25, 40}, {20, 30}, {15, 40}, {0, 40}}, "notch");
  double max_k = -1;
  for (const auto& p : sampleContour(notch, 1.0, 10.0)) max_k = std::max(max_k, p.curvature);
  EXPECT_GT(max_k, 0.5);
}
