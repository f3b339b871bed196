// The extruded object: convex partition and exact mass properties against hand-computed and
// analytic references (issue 4 "Scene").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>

#include "gripsim/error.hpp"
#include "gripsim/io/shape_source.hpp"
#include "gripsim/physics/object_body.hpp"

using gripsim::Vec2;
using gripsim::physics::convexPartition;
using gripsim::physics::polygonArea;
using gripsim::physics::prismMassProperties;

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

void expectValidPartition(const std::vector<Vec2>& poly) {
  const auto pieces = convexPartition(poly);
  ASSERT_FALSE(pieces.empty());
  double sum = 0;
  for (const auto& piece : pieces) {
    ASSERT_GE(piece.size(), 3u);
    for (std::size_t i = 0; i < piece.size(); ++i) {
      const Vec2& a = piece[i];
      const Vec2& b = piece[(i + 1) % piece.size()];
      const Vec2& c = piece[(i + 2) % piece.size()];
      EXPECT_GE(gripsim::cross(b - a, c - b), -1e-9 * (b - a).norm() * (c - b).norm())
          << "reflex vertex in a piece";
    }
    EXPECT_GT(polygonArea(piece), 0);
    sum += polygonArea(piece);
  }
  EXPECT_NEAR(sum, polygonArea(poly), 1e-9 * polygonArea(poly));
}

}  // namespace

TEST(ObjectBody, RectangleInertiaMatchesTheBox) {
  const double m = 0.3, h = 50;
  const auto mp = prismMassProperties(rectangle(100, 50, 0, {0, 0}), h, m);
  EXPECT_NEAR(mp.centre_mm.x(), 0, 1e-9);
  EXPECT_NEAR(mp.centre_mm.z(), 25, 1e-12);
  EXPECT_NEAR(mp.inertia_kgmm2(0, 0), m * (50 * 50 + h * h) / 12, 1e-9);
  EXPECT_NEAR(mp.inertia_kgmm2(1, 1), m * (100 * 100 + h * h) / 12, 1e-9);
  EXPECT_NEAR(mp.inertia_kgmm2(2, 2), m * (100 * 100 + 50 * 50) / 12, 1e-9);
  EXPECT_NEAR(mp.inertia_kgmm2(0, 1), 0, 1e-9);
}

TEST(ObjectBody, MovedRectangleHasTheSamePrincipalMoments) {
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

TEST(ObjectBody, LShapeMatchesHandComputation) {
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

TEST(ObjectBody, PartitionPiecesAreConvexAndTileThePolygon) {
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

TEST(ObjectBody, EveryBuiltinShapePartitionsExactly) {
  for (const auto& name : gripsim::io::builtinShapeNames()) {
    SCOPED_TRACE(name);
    const gripsim::Contour c = gripsim::io::builtinShape(name);
    expectValidPartition(c.vertices);
  }
}

// Every dropped vertex lies within the tolerance of the simplified outline, and the collision
// pieces of the simplified outline still tile it.
TEST(ObjectBody, SimplifiedOutlineStaysWithinTolerance) {
  const double tol = 0.25;
  for (const auto& name : gripsim::io::builtinShapeNames()) {
    SCOPED_TRACE(name);
    const auto& v = gripsim::io::builtinShape(name).vertices;
    const auto simple = gripsim::physics::simplifyOutline(v, tol);
    ASSERT_GE(simple.size(), 3u);
    ASSERT_LE(simple.size(), v.size());
    for (const auto& p : v) {
      double best = 1e9;
      for (std::size_t i = 0; i < simple.size(); ++i) {
        const Vec2 a = simple[i], b = simple[(i + 1) % simple.size()];
        const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        best = std::min(best, (a + t * (b - a) - p).norm());
      }
      EXPECT_LE(best, tol + 1e-9);
    }
    double sum = 0;
    for (const auto& piece : gripsim::physics::collisionPieces(v, tol)) sum += polygonArea(piece);
    EXPECT_NEAR(sum, polygonArea(v), tol * gripsim::io::builtinShape(name).perimeter_mm);
  }
  // A noisy circle loses most of its vertices.
  std::vector<Vec2> noisy;
  for (int i = 0; i < 720; ++i)
    noisy.push_back((50 + 0.05 * ((i * 7919) % 3 - 1)) * gripsim::unitFromAngle(2 * gripsim::kPi * i / 720));
  EXPECT_LT(gripsim::physics::simplifyOutline(noisy, tol).size(), 120u);
}

TEST(ObjectBody, ConvexPolygonWithCollinearPointsIsOnePiece) {
  std::vector<Vec2> r = {{0, 0}, {50, 0}, {100, 0}, {100, 25}, {100, 50}, {50, 50}, {0, 50}, {0, 25}};
  const auto pieces = convexPartition(r);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].size(), 4u);
  std::vector<Vec2> circle;
  for (int i = 0; i < 90; ++i) circle.push_back(40 * gripsim::unitFromAngle(2 * gripsim::kPi * i / 90));
  EXPECT_EQ(convexPartition(circle).size(), 1u);
}

TEST(ObjectBody, DegenerateOutlineIsAnInputError) {
  EXPECT_THROW(convexPartition({{0, 0}, {10, 0}, {20, 0}}), gripsim::InputError);
  EXPECT_THROW(convexPartition({{0, 0}, {0, 10}, {10, 0}}), gripsim::InputError);  // clockwise
}

TEST(ObjectBody, BulletBodyCarriesTheExactMassProperties) {
  gripsim::Contour c;
  c.vertices = lShape();
  const auto model = gripsim::physics::makeObjectModel(c, 30, 0.24);
  gripsim::physics::ObjectBody obj(model, 0.5);
  const btRigidBody& b = *obj.body();
  EXPECT_NEAR(1.0 / b.getInvMass(), 0.24, 1e-6);
  const btVector3 inv = b.getInvInertiaDiagLocal();
  EXPECT_NEAR(1.0 / inv.x(), model.mass.principal_kgmm2.x() * 1e-6, 1e-9);
  EXPECT_NEAR(1.0 / inv.z(), 200e-6, 1e-9);
  EXPECT_NEAR(b.getFriction(), 0.5, 1e-6);
  // Body frame at the centre of mass; the contour frame starts as the world frame.
  EXPECT_NEAR(b.getCenterOfMassPosition().x(), 0.020, 1e-6);
  EXPECT_NEAR(b.getCenterOfMassPosition().z(), 0.015, 1e-6);
  const btTransform cf = obj.contourFrame();
  EXPECT_NEAR(cf.getOrigin().length(), 0, 1e-6);
  auto* compound = static_cast<const btCompoundShape*>(b.getCollisionShape());
  EXPECT_EQ(compound->getNumChildShapes(), 2);
  EXPECT_NEAR(compound->getChildShape(0)->getMargin(), 0.001, 1e-9);
  // The hulls plus their margin span the prism: bottom on z = 0, top at the height, sides
  // one margin outside the outline.
  double zmin = 1, zmax = -1, ymax = -1;
  for (int i = 0; i < compound->getNumChildShapes(); ++i) {
    auto* hull = static_cast<const btConvexHullShape*>(compound->getChildShape(i));
    for (int k = 0; k < hull->getNumPoints(); ++k) {
      const btVector3 w = b.getWorldTransform() * hull->getUnscaledPoints()[k];
      zmin = std::min<double>(zmin, w.z() - hull->getMargin());
      zmax = std::max<double>(zmax, w.z() + hull->getMargin());
      ymax = std::max<double>(ymax, w.y() + hull->getMargin());
    }
  }
  EXPECT_NEAR(zmin, 0.0, 1e-6);
  EXPECT_NEAR(zmax, 0.030, 1e-6);
  EXPECT_NEAR(ymax, 0.081, 1e-6);
}
