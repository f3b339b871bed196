// Physics checks of issue 4: an object at rest stays put, a two-pad pinch obeys the friction
// law, and (with the hand) whole trials behave monotonically and deterministically.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <LinearMath/btDefaultMotionState.h>

#include "gripsim/sim/object_body.hpp"
#include "gripsim/sim/scene.hpp"

using gripsim::Vec2;
using namespace gripsim::sim;

namespace {

gripsim::Contour contourOf(std::vector<Vec2> v) {
  gripsim::Contour c;
  c.vertices = std::move(v);
  return c;
}

gripsim::Contour lShape() { return contourOf({{0, 0}, {60, 0}, {60, 20}, {20, 20}, {20, 80}, {0, 80}}); }

gripsim::Contour brick(double w_mm, double d_mm) {
  return contourOf({{-w_mm / 2, -d_mm / 2}, {w_mm / 2, -d_mm / 2}, {w_mm / 2, d_mm / 2}, {-w_mm / 2, d_mm / 2}});
}

// Outcome of holding a brick between two pads pressed with force_n each (no table under it).
struct PinchOutcome {
  double drop_mm;  // how far the brick slid down in the pads
};

// Two pads that can only move along x, each pushed towards the brick with a constant force,
// hold a brick against gravity for hold_s: friction alone carries it (issue 4 "Physics checks").
PinchOutcome pinch(double mu, double force_n, double mass_kg, double hold_s) {
  Scene scene(SceneSettings{});
  const double w = 60, d = 40, h = 40, lift = 200;  // mm
  ObjectModel model = makeObjectModel(brick(w, d), h, mass_kg);
  ObjectBody obj(model, mu);
  btTransform t = obj.body()->getWorldTransform();
  t.getOrigin().setZ(t.getOrigin().z() + btScalar(lift * 1e-3));
  obj.body()->setWorldTransform(t);
  scene.addObject(obj);

  btBoxShape pad_shape(btVector3(0.01f, 0.03f, 0.03f));
  std::vector<std::unique_ptr<btRigidBody>> pads;
  for (int side : {-1, 1}) {
    btTransform pt = btTransform::getIdentity();
    // Pad face just outside the brick's side (its hull margin is 1 mm outside the outline).
    pt.setOrigin(btVector3(btScalar(side * (w / 2 + 1 + 10 + 0.2) * 1e-3), 0, btScalar((lift + h / 2) * 1e-3)));
    btRigidBody::btRigidBodyConstructionInfo info(0.2f, nullptr, &pad_shape, btVector3(1e-4f, 1e-4f, 1e-4f));
    info.m_startWorldTransform = pt;
    info.m_friction = btScalar(kHandFriction);
    auto pad = std::make_unique<btRigidBody>(info);
    pad->setLinearFactor(btVector3(1, 0, 0));
    pad->setAngularFactor(btVector3(0, 0, 0));
    pad->setActivationState(DISABLE_DEACTIVATION);
    scene.addRigidBody(*pad);
    pads.push_back(std::move(pad));
  }
  const double z0 = obj.body()->getCenterOfMassPosition().z();
  const int steps = static_cast<int>(hold_s / scene.settings().time_step_s);
  for (int i = 0; i < steps; ++i) {
    pads[0]->applyCentralForce(btVector3(btScalar(force_n), 0, 0));
    pads[1]->applyCentralForce(btVector3(btScalar(-force_n), 0, 0));
    scene.step();
    if (z0 - obj.body()->getCenterOfMassPosition().z() > 0.05) break;  // clearly dropped
  }
  for (auto& p : pads) scene.removeRigidBody(*p);
  scene.removeObject(obj);
  return {(z0 - obj.body()->getCenterOfMassPosition().z()) * 1e3};
}

}  // namespace

TEST(Scene, FrictionRuleTakesTheSmallerCoefficientExceptAtTheTable) {
  installFrictionRule();
  btCollisionObject a, b, table;
  a.setFriction(1.0f);
  b.setFriction(0.37f);
  setFixedFriction(table, kTableFriction);
  EXPECT_FLOAT_EQ(combinedFriction(a, b), 0.37f);
  EXPECT_FLOAT_EQ(combinedFriction(b, a), 0.37f);
  EXPECT_FLOAT_EQ(combinedFriction(b, table), float(kTableFriction));
  EXPECT_FLOAT_EQ(combinedFriction(table, a), float(kTableFriction));
}

TEST(Scene, ObjectOnTheTableNeitherDriftsNorSinksOverFiveSeconds) {
  Scene scene(SceneSettings{});
  ObjectBody obj(makeObjectModel(lShape(), 50, 0.3), 0.5);
  scene.addObject(obj);
  const btVector3 p0 = obj.body()->getCenterOfMassPosition();
  for (int i = 0; i < static_cast<int>(5.0 / scene.settings().time_step_s); ++i) scene.step();
  const btVector3 p1 = obj.body()->getCenterOfMassPosition();
  EXPECT_LT(std::hypot(p1.x() - p0.x(), p1.y() - p0.y()) * 1e3, 0.1) << "horizontal drift, mm";
  EXPECT_LT(std::abs(p1.z() - p0.z()) * 1e3, 0.5) << "sink, mm";
  // Still level and at rest.
  EXPECT_GT(obj.body()->getWorldTransform().getBasis().getColumn(2).z(), 0.99999);
  EXPECT_LT(obj.body()->getLinearVelocity().length(), 1e-3);
}

// Predicted load 2 mu N: the pinch holds clearly below it, drops clearly above it, and the
// switch lies within 15 percent of it, for two friction coefficients.
TEST(Scene, PinchHoldsExactlyUpToTwiceMuTimesTheGripForce) {
  const double g = 9.81, force_n = 5.0;
  for (double mu : {0.3, 0.8}) {
    const double predicted_kg = 2 * mu * force_n / g;
    double switch_ratio = -1;
    for (double ratio : {0.7, 0.85, 0.95, 1.05, 1.15, 1.3}) {
      const PinchOutcome o = pinch(mu, force_n, ratio * predicted_kg, 0.6);
      const bool held = o.drop_mm < 2.0;
      if (ratio <= 0.85) {
        EXPECT_TRUE(held) << "mu " << mu << " load ratio " << ratio << " slid " << o.drop_mm << " mm";
      }
      if (ratio >= 1.15) {
        EXPECT_FALSE(held) << "mu " << mu << " load ratio " << ratio << " slid " << o.drop_mm << " mm";
      }
      std::printf("pinch mu %.2f load ratio %.2f: slid %.3f mm\n", mu, ratio, o.drop_mm);
      if (!held && switch_ratio < 0) switch_ratio = ratio;
    }
    EXPECT_GT(switch_ratio, 0.85);
    EXPECT_LE(switch_ratio, 1.15);
  }
}
