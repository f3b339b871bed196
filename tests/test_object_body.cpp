// The extruded object: the Bullet body carries the exact mass properties, and every built-in
// shape gives exact collision pieces (docs/design.md §Object; the polygon code itself is tested in
// test_polygon.cpp, which links the core only).
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>

#include "gripsim/io/shape_source.hpp"
#include "gripsim/physics/bullet/object_body.hpp"
#include "polygon_checks.hpp"

using gripsim::Vec2;

namespace {

std::vector<Vec2> lShape() { return {{0, 0}, {60, 0}, {60, 20}, {20, 20}, {20, 80}, {0, 80}}; }

}  // namespace

TEST(ObjectBody, EveryBuiltinShapePartitionsExactly) {
  for (const auto& name : gripsim::io::builtinShapeNames()) {
    SCOPED_TRACE(name);
    const gripsim::Contour c = gripsim::io::builtinShape(name);
    gripsim::testing::expectValidPartition(c.vertices);
  }
}

// Every dropped vertex lies within the tolerance of the simplified outline, and the collision
// pieces of the simplified outline still tile it.
TEST(ObjectBody, SimplifiedOutlineStaysWithinTolerance) {
  for (const auto& name : gripsim::io::builtinShapeNames()) {
    SCOPED_TRACE(name);
    gripsim::testing::expectSimplifiedWithin(gripsim::io::builtinShape(name).vertices, 0.25);
  }
}

TEST(ObjectBody, BulletBodyCarriesTheExactMassProperties) {
  gripsim::Contour c;
  c.vertices = lShape();
  const auto model = gripsim::physics::makeObjectModel(c, 30, 0.24);
  gripsim::physics::ObjectBody obj(model);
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
