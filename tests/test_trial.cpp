// Physics checks: an object at rest stays put, a two-pad pinch obeys the friction
// law, and (with the hand) whole trials behave monotonically and deterministically, on both
// engines (the EnginePhysics tests run once on Bullet and once on MuJoCo).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <memory>
#include <vector>

#include <BulletCollision/BroadphaseCollision/btDispatcher.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <LinearMath/btDefaultMotionState.h>

#include <nlohmann/json.hpp>

#include "file_util.hpp"

#include "gripsim/error.hpp"
#include "mesh_fixtures.hpp"
#include "temp_dir.hpp"
#include "gripsim/io/shape_source.hpp"
#include "gripsim/physics/trial_fields.hpp"
#include "gripsim/ranking.hpp"
#include "gripsim/physics/bullet/object_body.hpp"
#include "gripsim/physics/bullet/scene.hpp"
#include "gripsim/physics/trial.hpp"
#include "gripsim/physics/engine.hpp"
#include "gripsim/physics/hand_model.hpp"

using gripsim::Vec2;
using namespace gripsim::physics;

namespace {

// The scene-level checks (the pinch, the object at rest) were set at 20 solver iterations, below
// the trial's default: they keep them.
const SceneSettings kSceneChecks{kDefaultTimeStepS, 20, kGravityMps2};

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
// hold a brick against gravity for hold_s: friction alone carries it.
PinchOutcome pinch(double mu, double force_n, double mass_kg, double hold_s) {
  Scene scene(kSceneChecks);
  const double w = 60, d = 40, h = 40, lift = 200;  // mm
  ObjectModel model = makeObjectModel(brick(w, d), h, mass_kg);
  ObjectBody obj(model);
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
    auto pad = std::make_unique<btRigidBody>(info);
    scene.setPairFriction(*pad, *obj.body(), {mu, 0});  // the pads play the fingers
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

TEST(Scene, EachPairTakesItsAssignedFrictionExactlyAndTheTableItsOwn) {
  Scene scene(kSceneChecks);
  btCollisionObject hand, object, other;
  const btCollisionObject& table = scene.table();
  hand.setFriction(0.1f);  // a body's own coefficient never matters to an assigned pair
  scene.setTableFriction(hand);
  scene.setTableFriction(object);
  for (double mu : {0.05, 0.37, 1.0, 1.2, 2.0, 4.0}) {
    scene.setPairFriction(hand, object, {mu, padTorsionM(mu, 0.006)});
    for (const auto& [a, b] : {std::pair(&hand, &object), std::pair(&object, &hand)}) {
      EXPECT_EQ(scene.pairFriction(*a, *b).friction, mu);
      EXPECT_EQ(scene.pairFriction(*a, *b).spinning_m, padTorsionM(mu, 0.006));
    }
    EXPECT_EQ(scene.pairFriction(object, table).friction, kTableFriction);
    EXPECT_EQ(scene.pairFriction(table, object).spinning_m, 0.0);
  }
  EXPECT_EQ(scene.pairFriction(table, hand).friction, kTableFriction);
  // A pair without an assignment: the smaller of the bodies' own coefficients, no torsion.
  object.setFriction(0.5f);
  other.setFriction(0.3f);
  EXPECT_FLOAT_EQ(scene.pairFriction(object, other).friction, 0.3f);
  EXPECT_EQ(scene.pairFriction(object, other).spinning_m, 0.0);
}

// The pair friction reaches Bullet's contacts: the points a step makes carry the pair's
// coefficients, converted once to Bullet's scalar.
TEST(Scene, ContactsOfAStepCarryTheirPairsFriction) {
  Scene scene(kSceneChecks);
  ObjectBody obj(makeObjectModel(lShape(), 50, 0.3));
  scene.addObject(obj);
  scene.step();
  int points = 0;
  btDispatcher* d = scene.world().getDispatcher();
  for (int i = 0; i < d->getNumManifolds(); ++i) {
    const btPersistentManifold* m = d->getManifoldByIndexInternal(i);
    for (int c = 0; c < m->getNumContacts(); ++c, ++points) {
      EXPECT_EQ(m->getContactPoint(c).m_combinedFriction, btScalar(kTableFriction));
      EXPECT_EQ(m->getContactPoint(c).m_combinedSpinningFriction, btScalar(0));
    }
  }
  EXPECT_GT(points, 0);
  scene.removeObject(obj);
}

TEST(Scene, ObjectOnTheTableNeitherDriftsNorSinksOverFiveSeconds) {
  Scene scene(kSceneChecks);
  ObjectBody obj(makeObjectModel(lShape(), 50, 0.3));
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

// ---------------------------------------------------------------------------------------------
// Whole trials with the hand.

namespace {

struct Grip {
  gripsim::Contour contour;
  gripsim::Configuration config;
};

Grip bestGrip(const std::string& shape) {
  Grip g;
  g.contour = gripsim::io::builtinShape(shape);
  g.config = gripsim::rankContour(g.contour).best().config;
  return g;
}

TrialResult trial(const Grip& g, const PhysicsSettings& p, double mu, double weight, std::uint64_t seed = 1,
                  double pos_error_mm = 0) {
  TrialConditions c;
  c.mu = mu;
  c.weight = weight;
  c.seed = seed;
  c.pos_error_mm = pos_error_mm;
  return runTrial(g.contour, g.config, c, p);
}

}  // namespace

// The physics checks hold on every engine: one protocol, the same bars.
class EnginePhysics : public ::testing::TestWithParam<EngineKind> {
protected:
  PhysicsSettings physics() const {
    PhysicsSettings p;
    p.engine = GetParam();
    return p;
  }
};
INSTANTIATE_TEST_SUITE_P(Engines, EnginePhysics, ::testing::Values(EngineKind::Bullet, EngineKind::Mujoco),
                         [](const ::testing::TestParamInfo<EngineKind>& info) { return std::string(engineName(info.param)); });

TEST_P(EnginePhysics, BrickBestGripHoldsThroughLiftAndShake) {
  const Grip g = bestGrip("brick");
  std::vector<TrialMoment> moments;
  TrialConditions c;
  const TrialResult r = runTrial(g.contour, g.config, c, physics(),
                                 [&](const TrialMoment& m) { moments.push_back(m); });
  ASSERT_EQ(r.status, TrialStatus::Success) << r.failure_reason << r.unstable_reason;
  EXPECT_TRUE(r.success);
  EXPECT_LT(r.drop_time_s, 0);
  EXPECT_LT(r.com_displacement_grasp_mm, 5);
  EXPECT_LT(r.rotation_out_of_plane_deg, 10);
  for (int f = 0; f < 3; ++f) {
    EXPECT_GT(r.contact_force_n[f], 1) << "finger " << f;
    EXPECT_LT(r.contact_error_mm[f], 15) << "finger " << f;
  }
  ASSERT_EQ(moments.size(), 4u);
  EXPECT_EQ(moments[0].name, "before_closing");
  EXPECT_EQ(moments[1].name, "closed");
  EXPECT_EQ(moments[2].name, "lifted");
  EXPECT_EQ(moments[3].name, "end");
  EXPECT_TRUE(moments[0].contacts.empty());
  EXPECT_FALSE(moments[1].contacts.empty());
  // The object's pose in the "lifted" moment is about lift_mm above where it stood.
  double z_lifted = 0;
  for (const auto& b : moments[2].bodies)
    if (b.name == "object") z_lifted = b.world_from_body_mm[14];
  EXPECT_NEAR(z_lifted, PhysicsSettings{}.lift_mm, 10);
}

// Thin and fan-shaped outlines the project never drew (tests/data/mpeg7): a finger pre-shaped
// short of its contact used to come down onto a tine or a lobe, pinning the object to the table
// with 100-400 N before closing (Bullet) or throwing it off it (MuJoCo). Every pre-shaped
// finger now comes down beside the object: nothing touches the hand before the fingers close.
TEST_P(EnginePhysics, PreshapedFingersComeDownBesideThinOutlines) {
  gripsim::io::ImageScale scale;
  scale.size_mm = 110;
  for (const auto& [file, config_id] : {std::pair<const char*, int>{"fork-1.png", 2}, {"device0-2.png", 19}}) {
    SCOPED_TRACE(file);
    Grip g;
    g.contour = gripsim::io::loadShape(std::string(GRIPSIM_TEST_DATA) + "/mpeg7/" + file, scale, nullptr);
    const gripsim::Ranking ranking = gripsim::rankContour(g.contour);
    ASSERT_LT(config_id, static_cast<int>(ranking.configs.size()));
    g.config = ranking.configs[static_cast<std::size_t>(config_id)].config;
    std::vector<TrialMoment> moments;
    const TrialResult r = runTrial(g.contour, g.config, TrialConditions{}, physics(),
                                   [&](const TrialMoment& m) { moments.push_back(m); });
    ASSERT_NE(r.status, TrialStatus::Unstable) << r.unstable_reason;
    ASSERT_FALSE(moments.empty());
    EXPECT_EQ(moments[0].name, "before_closing");
    EXPECT_TRUE(moments[0].contacts.empty()) << moments[0].contacts.size() << " contacts before closing";
  }
}

// Torsional friction is solved: a T-grip at the end of a bar, F1 and F2 facing each
// other across it at spread 90 deg and the thumb on its end, holds the bar 35 mm off its centre
// of mass. Gravity twists it about the F1-F2 line; only the pads' torsional friction (and the
// thumb's short lever) resist that. Bullet 3.24 built the spinning-friction rows but solved them
// only with its implicit friction cone on: with the cone off the twist was the same with and
// without torsion.
TEST_P(EnginePhysics, PadTorsionResistsTheTwistOfAnOffCentrePinch) {
  Grip g;
  g.contour = contourOf({{-10, -80}, {10, -80}, {10, 4}, {-10, 4}});
  g.config.spread_rad = gripsim::kPi / 2;
  g.config.contacts_mm = {Vec2(-10, 0), Vec2(10, 0), Vec2(0, 4)};
  g.config.palm.centre_mm = Vec2(0, 0);
  g.config.palm.yaw_rad = 0;
  PhysicsSettings torsion = physics(), none = physics();
  torsion.disturbance = none.disturbance = false;
  none.pad_patch_radius_mm = 0;
  // Weight 1 (0.3 kg): 0.11 N m of twist, about what the thumb's and the pads' friction hold together.
  const TrialResult with = trial(g, torsion, 1.0, 1.0), without = trial(g, none, 1.0, 1.0);
  std::printf("%s: tilt %.2f deg with the pads' torsion (%s), %.2f deg without (%s)\n", engineName(GetParam()),
              with.rotation_out_of_plane_deg, outcomeName(with.outcome), without.rotation_out_of_plane_deg,
              outcomeName(without.outcome));
  ASSERT_TRUE(heldOrClean(with.outcome)) << with.failure_reason;
  ASSERT_TRUE(heldOrClean(without.outcome)) << without.failure_reason;
  // Measured: Bullet 0.74 against 3.79 deg, MuJoCo 1.60 against 2.88 deg (3.49 without torsion
  // before MuJoCo's thumb ratchet was its rigid limit; with the implicit cone off, Bullet gave
  // the same twist for both).
  EXPECT_LT(with.rotation_out_of_plane_deg, 0.6 * without.rotation_out_of_plane_deg);
  EXPECT_GT(without.rotation_out_of_plane_deg - with.rotation_out_of_plane_deg, 1.0);
}

// Regressions of two closing bugs: a 60 deg tripod with the thumb at twice the fingers' torque
// shoved the object towards F1/F2 and the disk off across the table before all fingers touched;
// the balanced torques and paced closing give three equal forces and a still object.
TEST_P(EnginePhysics, TripodClosesWithBalancedForces) {
  for (const char* shape : {"triangle", "disk"}) {
    SCOPED_TRACE(shape);
    const Grip g = bestGrip(shape);
    ASSERT_GT(g.config.spread_rad, 0.5);  // a three-finger grip
    const TrialResult r = trial(g, physics(), 0.5, 1.0);
    ASSERT_EQ(r.status, TrialStatus::Success) << r.failure_reason;
    EXPECT_LT(r.com_displacement_grasp_mm, 5);
    const double mean = (r.contact_force_n[0] + r.contact_force_n[1] + r.contact_force_n[2]) / 3;
    for (int f = 0; f < 3; ++f) EXPECT_NEAR(r.contact_force_n[f], mean, 0.4 * mean) << "finger " << f;
    for (int f = 0; f < 3; ++f) EXPECT_LT(r.contact_error_mm[f], 12) << "finger " << f;
  }
}

// Success never drops as friction rises, for a fixed seed, also above mu 1 (friction is the
// trial's mu, not capped); with almost no friction nothing holds, with plenty the best grip
// does.
TEST_P(EnginePhysics, SuccessIsMonotoneInFriction) {
  const Grip g = bestGrip("lshape");
  bool previous = false;
  std::vector<bool> outcome;
  for (double mu : {0.05, 0.15, 0.3, 0.6, 1.0, 1.5, 2.0}) {
    const TrialResult r = trial(g, physics(), mu, 3.0);
    ASSERT_NE(r.status, TrialStatus::Unstable) << r.unstable_reason;
    outcome.push_back(r.success);
    EXPECT_TRUE(r.success || !previous) << "mu " << mu << " failed after a lower mu held: " << r.failure_reason;
    previous = r.success;
  }
  EXPECT_FALSE(outcome.front()) << "mu 0.05 should not carry the object";
  EXPECT_TRUE(outcome.back()) << "mu 2 should";
}

// Forces the hand can make: over a 5 s hold of symmetric grips each finger's mean pad force lies
// between its motor's push (its closing torque over its pad lever, less 15 percent) and what the
// non-backdrivable drive holds (the motor and its ratchet: twice that, plus 15 percent), and no
// contact loads a joint beyond its drive (no jam). A squeeze locked in by two ratchets is
// allowed by the drive and happens: Bullet's square at mu 0.8 holds F2 at 1.8 and F3 at 1.4
// times their motors' push (MuJoCo at 1.0). An unbounded ratchet gave hundreds of newtons.
TEST_P(EnginePhysics, BoundedForcesFollowTheMotorTorques) {
  PhysicsSettings p = physics();
  p.hold_s = 5;
  p.shake_accel_mps2 = 0;
  p.disturbance = false;
  for (const char* shape : {"brick", "square", "disk"}) {
    SCOPED_TRACE(shape);
    const Grip g = bestGrip(shape);
    TrialConditions c;
    c.mu = 0.8;
    const TrialResult r = runTrial(g.contour, g.config, c, p);
    ASSERT_EQ(r.outcome, TrialOutcome::Clean) << r.failure_reason << r.unstable_reason;
    for (int f = 0; f < 3; ++f) {
      std::printf("%s F%d: mean %.2f N, torque / lever %.2f N\n", shape, f + 1, r.contact_force_n[f],
                  r.pad_force_estimate_n[f]);
      EXPECT_GT(r.contact_force_n[f] / r.pad_force_estimate_n[f], 0.85) << "finger " << f + 1;
      EXPECT_LT(r.contact_force_n[f] / r.pad_force_estimate_n[f], 2.3) << "finger " << f + 1;
    }
    EXPECT_LE(r.drive_load_ratio, 1.0);
    EXPECT_FALSE(r.jam) << "peak " << r.peak_pad_force_n << " N";
  }
}

// The bar for every engine: the brick's best grip holds at mu 1, a heavy brick drops at
// almost no friction, and the same seed gives the same trial.
TEST_P(EnginePhysics, BrickHoldsAtMuOneAndAHeavyBrickDropsAtAlmostNoFriction) {
  const Grip g = bestGrip("brick");
  const TrialResult held = trial(g, physics(), 1.0, 1.0, 5, 1.0);
  EXPECT_TRUE(heldOrClean(held.outcome)) << outcomeName(held.outcome) << ": " << held.failure_reason;
  const TrialResult heavy = trial(g, physics(), 0.03, 3.0, 5, 1.0), again = trial(g, physics(), 0.03, 3.0, 5, 1.0);
  EXPECT_EQ(heavy.outcome, TrialOutcome::Dropped) << heavy.failure_reason << heavy.unstable_reason;
  EXPECT_EQ(again.outcome, heavy.outcome);
  EXPECT_EQ(again.steps, heavy.steps);
  EXPECT_EQ(std::memcmp(&again.drop_time_s, &heavy.drop_time_s, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&again.com_displacement_grasp_mm, &heavy.com_displacement_grasp_mm, sizeof(double)), 0);
  EXPECT_EQ(trial(g, physics(), 1.0, 1.0, 5, 1.0).in_hand_shift_mm, held.in_hand_shift_mm);
  std::printf("brick best, %s: mu 1 %s (tilt %.1f deg, shift %.1f mm); weight 3 at mu 0.03 %s at %.2f s\n",
              engineName(GetParam()), outcomeName(held.outcome), held.rotation_out_of_plane_deg, held.in_hand_shift_mm,
              outcomeName(heavy.outcome), heavy.drop_time_s);
}

// The object stands still on the table of every engine's world: over five seconds it neither
// drifts nor sinks nor tilts.
TEST_P(EnginePhysics, ObjectOnTheTableStaysPut) {
  static const HandModel hand = loadHandModel(defaultHandUrdf());
  const ObjectModel object = makeObjectModel(lShape(), 50, 0.3);
  EngineSetup s;
  s.hand = &hand;
  s.object = &object;
  const auto engine = makeEngine(GetParam(), s);
  engine->placePalm(Vec3(0, 0, 0.5f), 0, 0, {});
  const Vec3 p0 = engine->objectTransform().translation;
  for (int i = 0; i < static_cast<int>(5.0 / s.time_step_s); ++i) engine->step(Vec3::Zero(), Vec3::Zero());
  const Vec3 p1 = engine->objectTransform().translation;
  std::printf("%s: drift %.4f mm, sink %.4f mm\n", engineName(GetParam()),
              std::hypot(p1.x() - p0.x(), p1.y() - p0.y()) * 1e3, (p0.z() - p1.z()) * 1e3);
  EXPECT_LT(std::hypot(p1.x() - p0.x(), p1.y() - p0.y()) * 1e3, 0.1) << "horizontal drift, mm";
  EXPECT_LT(std::abs(p1.z() - p0.z()) * 1e3, 0.5) << "sink, mm";
  EXPECT_GT(engine->objectTransform().rotation.column(2).z(), 0.99999);
  EXPECT_LT(length(engine->objectLinearVelocity()), 1e-3);
}

// The graded outcome follows its documented settings: a clean grip is held but not clean
// under a zero tilt limit, and counts as a success then only when held is enough.
TEST(Trial, OutcomeFollowsTheCleanLimits) {
  const Grip g = bestGrip("brick");
  PhysicsSettings p;
  p.disturbance = false;
  const TrialResult clean = runTrial(g.contour, g.config, TrialConditions{}, p);
  ASSERT_EQ(clean.outcome, TrialOutcome::Clean) << clean.failure_reason;
  EXPECT_TRUE(clean.success);
  EXPECT_TRUE(clean.failure_reason.empty());
  EXPECT_LE(clean.rotation_out_of_plane_deg, p.clean_tilt_deg);
  EXPECT_LE(clean.in_hand_shift_mm, p.clean_shift_mm);
  EXPECT_LE(clean.shove_mm, p.clean_shove_mm);
  p.clean_tilt_deg = 0;
  const TrialResult strict = runTrial(g.contour, g.config, TrialConditions{}, p);
  EXPECT_EQ(strict.outcome, TrialOutcome::Held);
  EXPECT_FALSE(strict.success);
  EXPECT_EQ(strict.failure_reason.rfind("tilted", 0), 0u) << strict.failure_reason;
  p.success_is_clean = false;
  const TrialResult lenient = runTrial(g.contour, g.config, TrialConditions{}, p);
  EXPECT_EQ(lenient.outcome, TrialOutcome::Held);
  EXPECT_TRUE(lenient.success);
  EXPECT_EQ(lenient.status, TrialStatus::Success);
  // A heavy brick at almost no friction is dropped.
  TrialConditions slippery;
  slippery.mu = 0.03;
  slippery.weight = 8;
  EXPECT_EQ(runTrial(g.contour, g.config, slippery, p).outcome, TrialOutcome::Dropped);
}

// The disturbance phase measures and never judges: with it off the outcome and every measure
// of the hold are the same and the resisted loads are NaN; with it on they are positive and
// the force no more than its cap. The grip must really give way in it (a resisted force below
// the cap: the object moved 5 mm in the hand), or the comparison says nothing; judged after the
// phase, the tilt and shift would be those of the moved object. (The loads are not monotone in
// mu: each ramp starts from the grip the previous ones left, see trial.cpp.)
TEST(Trial, DisturbancePhaseMeasuresWithoutChangingTheOutcome) {
  const Grip g = bestGrip("brick");
  PhysicsSettings on, off;
  off.disturbance = false;
  TrialConditions c;
  c.mu = 0.3;
  const TrialResult a = runTrial(g.contour, g.config, c, on), b = runTrial(g.contour, g.config, c, off);
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.failure_reason, b.failure_reason);
  EXPECT_EQ(a.rotation_out_of_plane_deg, b.rotation_out_of_plane_deg);
  EXPECT_EQ(a.in_hand_shift_mm, b.in_hand_shift_mm);
  EXPECT_EQ(a.contact_force_n, b.contact_force_n);
  EXPECT_LT(a.resisted_force_n, 80) << "the disturbance never moved the object";
  EXPECT_TRUE(std::isnan(b.resisted_force_n) && std::isnan(b.resisted_torque_nmm));
  ASSERT_TRUE(std::isfinite(a.resisted_force_n) && std::isfinite(a.resisted_torque_nmm));
  EXPECT_GT(a.resisted_force_n, 0);
  EXPECT_GT(a.resisted_torque_nmm, 0);
  EXPECT_LE(a.resisted_force_n, 80);
  EXPECT_GT(a.steps, b.steps);
}

// The outcome is judged over a window (PhysicsSettings::judge_window_s): a finger whose contact
// vanishes for the last step before the judgement is still on the object. Judged at that one
// instant (a window of 0), the same grip is "held, F3 off" (rabbit config 3, mu 1.2, weight 2
// was so, with F3 pressing 21 N on average).
TEST(Trial, OneStepContactFlickerDoesNotChangeTheOutcome) {
  const Grip g = bestGrip("brick");
  TrialConditions c;
  c.mu = 1.0;
  PhysicsSettings p;
  p.disturbance = false;
  TrialFaults flicker;
  flicker.flicker_finger = 2;
  const TrialResult steady = runTrial(g.contour, g.config, c, p), flickered = runTrial(g.contour, g.config, c, p, {}, flicker);
  ASSERT_EQ(steady.outcome, TrialOutcome::Clean) << steady.failure_reason;
  EXPECT_EQ(flickered.outcome, TrialOutcome::Clean) << flickered.failure_reason;
  PhysicsSettings instant = p;
  instant.judge_window_s = 0;
  const TrialResult at_once = runTrial(g.contour, g.config, c, instant, {}, flicker);
  EXPECT_EQ(at_once.outcome, TrialOutcome::Held);
  EXPECT_EQ(at_once.failure_reason, "finger F3 off the object at the end");
}

// The jam rule (TrialResult::drive_load_ratio): a grip whose contacts load a finger's joints
// far beyond what its drive holds is a jam, an ordinary grip is not. Bullet wedges the duck in
// configuration 13 against F2 (794 N peak, 134 N mean, its joints loaded 12 times their
// drive's hold; MuJoCo: 11 N, 0.7): something rigid carries the force, not the drive.
TEST(Trial, AGripLoadingAJointBeyondItsDriveIsAJam) {
  Grip g;
  g.contour = gripsim::io::builtinShape("duck");
  g.config = gripsim::rankContour(g.contour).configs[13].config;
  PhysicsSettings p;
  p.disturbance = false;
  const TrialResult wedged = trial(g, p, 0.5, 1.0);
  EXPECT_GT(wedged.drive_load_ratio, 3);
  EXPECT_TRUE(wedged.jam);
  const TrialResult ordinary = trial(bestGrip("brick"), p, 0.8, 1.0);
  EXPECT_LT(ordinary.drive_load_ratio, 1);
  EXPECT_FALSE(ordinary.jam);
}

// Heavier objects never succeed more often than lighter ones (same seeds, same friction).
TEST_P(EnginePhysics, HeavierNeverSucceedsMoreOften) {
  const Grip g = bestGrip("triangle");
  std::vector<int> successes;
  for (double weight : {0.5, 2.0, 8.0}) {
    int n = 0;
    for (std::uint64_t seed : {1, 2, 3}) {
      const TrialResult r = trial(g, physics(), 0.3, weight, seed, 2.0);
      ASSERT_NE(r.status, TrialStatus::Unstable) << r.unstable_reason;
      n += r.success ? 1 : 0;
    }
    successes.push_back(n);
  }
  for (std::size_t i = 1; i < successes.size(); ++i) EXPECT_LE(successes[i], successes[i - 1]);
  EXPECT_GT(successes.front(), 0);
  EXPECT_LT(successes.back(), 3);
}

// The friction law through the hand: in the brick's symmetric grip a load ramped at the centre
// of mass slides the brick when the friction it takes (with the weight) reaches mu times the
// fingers' total normal force, within 15 percent, at a low to a very high mu, in four directions:
// down, up, and both ways along the brick's gripped sides. One friction cone per contact: a
// friction pyramid (Bullet's implicit cone off) carried up to sqrt(2) mu N along its diagonals,
// and the implicit cone without warm starting 0.66 of it at mu 2.
TEST_P(EnginePhysics, CoulombRampThroughTheHandInFourDirections) {
  const Grip g = bestGrip("brick");
  PhysicsSettings p = physics();
  p.shake_accel_mps2 = 0;
  for (SlipDirection d : {SlipDirection::Down, SlipDirection::Up, SlipDirection::PalmPlusX, SlipDirection::PalmMinusX})
    for (double mu : {0.3, 0.8, 1.5, 2.0}) {
      SCOPED_TRACE(std::string(slipDirectionName(d)) + ", mu " + std::to_string(mu));
      TrialConditions c;
      c.mu = mu;
      c.weight = 0.2;  // light, so that the grip holds before the ramp at mu 0.3
      const SlipRampResult r = runSlipRamp(g.contour, g.config, c, p, d);
      ASSERT_TRUE(r.held) << r.trial.failure_reason << r.trial.unstable_reason;
      ASSERT_TRUE(std::isfinite(r.slip_load_n)) << "never slid";
      std::printf("coulomb ramp %s mu %.2f: friction at slip %.2f N, normal %.2f N, mu N %.2f N, ratio %.3f\n",
                  slipDirectionName(d), mu, r.slip_load_n, r.normal_force_n, r.coulomb_n, r.slip_load_n / r.coulomb_n);
      EXPECT_NEAR(r.slip_load_n / r.coulomb_n, 1.0, 0.15);
    }
}

// The grip's wrench space of the brick's best grip: the LP's figures are there, the
// grip force does not follow mu, the limit rises with it (the torque about in proportion; the
// weakest force direction turns drive-limited at a high mu), and at half the finger torques the
// force limit over the grip force stays put: it measures the grip, not the drive's settings.
TEST_P(EnginePhysics, WrenchSpaceFollowsMuAndNotTheDriveTorques) {
  const Grip g = bestGrip("brick");
  PhysicsSettings p = physics();
  p.disturbance = false;
  p.shake_accel_mps2 = 0;
  std::vector<TrialResult> at;
  for (double mu : {0.3, 0.8, 1.5}) {
    at.push_back(trial(g, p, mu, 1));
    const TrialResult& r = at.back();
    ASSERT_TRUE(heldOrClean(r.outcome)) << r.failure_reason;
    ASSERT_TRUE(std::isfinite(r.wrench_force_n) && std::isfinite(r.wrench_torque_nmm)) << r.wrench_note;
    EXPECT_TRUE(r.wrench_note.empty()) << r.wrench_note;
    EXPECT_NEAR(r.wrench_force_ratio, r.wrench_force_n / (mu * r.grip_force_n), 1e-9);
    std::printf("wrench %s mu %.1f: force %.2f N (%.1f deg), torque %.0f N mm, grip %.2f N, ratio %.3f\n",
                engineName(GetParam()), mu, r.wrench_force_n, r.wrench_weakest_deg, r.wrench_torque_nmm,
                r.grip_force_n, r.wrench_force_ratio);
  }
  for (std::size_t i = 1; i < at.size(); ++i)
    EXPECT_NEAR(at[i].grip_force_n, at[0].grip_force_n, 0.1 * at[0].grip_force_n);
  // At mu 0.3 friction limits the weakest direction (along the brick's sides: near mu times the
  // drives' pushes); from mu 0.8 the drives do: a push towards the thumb is held by the thumb's
  // motor and ratchet against the pushes of F1 and F2, whatever the friction (the slow ramps
  // of `gripsim fidelity --studies wrench` slip there at 19-20 N at every mu).
  EXPECT_GT(at[0].wrench_force_ratio, 0.8);
  EXPECT_GT(at[1].wrench_force_n, 1.5 * at[0].wrench_force_n);
  EXPECT_NEAR(at[2].wrench_force_n, at[1].wrench_force_n, 0.1 * at[1].wrench_force_n);
  for (std::size_t i = 1; i < at.size(); ++i)
    EXPECT_NEAR(std::abs(at[i].wrench_weakest_deg - 180), 90, 1e-9) << "mu " << i;  // palm +y or -y
  EXPECT_GT(at[2].wrench_torque_nmm, 3 * at[0].wrench_torque_nmm);  // mu 5 times
  PhysicsSettings half = p;
  half.finger_torque_nm /= 2;
  half.thumb_torque_nm /= 2;
  const TrialResult weak = trial(g, half, 0.8, 1);
  ASSERT_TRUE(std::isfinite(weak.wrench_force_n)) << weak.wrench_note;
  EXPECT_LT(weak.grip_force_n, 0.7 * at[1].grip_force_n);
  EXPECT_NEAR(weak.wrench_force_n / weak.grip_force_n, at[1].wrench_force_n / at[1].grip_force_n,
              0.15 * at[1].wrench_force_n / at[1].grip_force_n);
}

// The non-backdrivable drive holds: a load ramped across the brick's grip (palm +y and -y, into
// the thumb and into F1 and F2; drive-limited directions, at mu 0.3 too) is held by the motors
// and their ratchets, rigid up to their strength, to about the LP's limit, well beyond what the
// motors alone hold (the closing-torque LP). With MuJoCo's ratchet a soft push of its own
// (40 N m/rad) the ramp into the thumb slid at 8.6 N, 0.4 of the LP and under the motors' 14.8 N.
TEST_P(EnginePhysics, ALoadAcrossTheGripIsHeldByTheRatchets) {
  const Grip g = bestGrip("brick");
  PhysicsSettings p = physics();
  p.disturbance = false;
  TrialConditions c;
  c.mu = 0.3;
  for (int direction : {4, 12}) {
    SCOPED_TRACE("direction " + std::to_string(direction));
    const SlipRampResult r = runWrenchRamp(g.contour, g.config, c, p, direction);
    ASSERT_TRUE(r.held) << r.trial.failure_reason;
    std::printf("ramp across the grip %s, direction %d: slid at %.2f N, LP %.2f N, motors alone %.2f N\n",
                engineName(GetParam()), direction, r.load_n, r.predicted_n, r.predicted_motor_n);
    EXPECT_GT(r.load_n, 1.15 * r.predicted_motor_n);
    EXPECT_GT(r.load_n / r.predicted_n, 0.8);
    EXPECT_LT(r.load_n / r.predicted_n, 1.25);
  }
}

// A trial that drops the object before the end of the hold has no wrench space, and says why.
TEST(Trial, WrenchSpaceOfADroppedObjectIsNaNWithAReason) {
  const Grip g = bestGrip("brick");
  PhysicsSettings p;
  p.disturbance = false;
  const TrialResult r = trial(g, p, 0.03, 8);
  ASSERT_EQ(r.outcome, TrialOutcome::Dropped);
  EXPECT_TRUE(std::isnan(r.wrench_force_n) && std::isnan(r.wrench_torque_nmm) && std::isnan(r.wrench_force_ratio));
  EXPECT_FALSE(r.wrench_note.empty());
}

TEST_P(EnginePhysics, SameSeedGivesBitIdenticalMeasures) {
  const Grip g = bestGrip("duck");
  const TrialResult a = trial(g, physics(), 0.5, 1.0, 7, 3.0), b = trial(g, physics(), 0.5, 1.0, 7, 3.0);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_GT(a.applied_palm_offset_mm, 0);
  auto same = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  EXPECT_TRUE(same(a.com_displacement_grasp_mm, b.com_displacement_grasp_mm));
  EXPECT_TRUE(same(a.com_displacement_transport_mm, b.com_displacement_transport_mm));
  EXPECT_TRUE(same(a.rotation_out_of_plane_deg, b.rotation_out_of_plane_deg));
  EXPECT_TRUE(same(a.applied_palm_offset_mm, b.applied_palm_offset_mm));
  for (int f = 0; f < 3; ++f) {
    EXPECT_TRUE(same(a.contact_force_n[f], b.contact_force_n[f]));
    EXPECT_TRUE(same(a.finger_slide_mm[f], b.finger_slide_mm[f]));
    EXPECT_TRUE(same(a.contact_error_mm[f], b.contact_error_mm[f]));
  }
  // A different seed draws a different positioning error.
  EXPECT_NE(trial(g, physics(), 0.5, 1.0, 8, 3.0).applied_palm_offset_mm, a.applied_palm_offset_mm);
}

// docs/design.md §Determinism: the same seed gives the same measures whatever the thread count
// (each trial owns its world; the shared hand model and friction rule are read-only).
TEST_P(EnginePhysics, ConcurrentTrialsMatchASequentialOne) {
  const Grip g = bestGrip("lshape");
  const TrialResult alone = trial(g, physics(), 0.4, 1.0, 5, 2.0);
  std::vector<TrialResult> results(2);
  std::vector<std::thread> threads;
  for (auto& r : results) threads.emplace_back([&g, &r, p = physics()] { r = trial(g, p, 0.4, 1.0, 5, 2.0); });
  for (auto& t : threads) t.join();
  for (const auto& r : results) {
    EXPECT_EQ(r.steps, alone.steps);
    EXPECT_EQ(std::memcmp(&r.com_displacement_transport_mm, &alone.com_displacement_transport_mm, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(r.contact_force_n.data(), alone.contact_force_n.data(), sizeof(double) * 3), 0);
  }
}

TEST(Trial, BadSettingsAreInputErrors) {
  const Grip g = bestGrip("square");
  PhysicsSettings p;
  p.time_step_s = 0;
  EXPECT_FALSE(p.validate().empty());
  EXPECT_THROW(runTrial(g.contour, g.config, TrialConditions{}, p), gripsim::InputError);
  TrialConditions c;
  c.weight = -1;
  EXPECT_THROW(runTrial(g.contour, g.config, c, PhysicsSettings{}), gripsim::InputError);
  p = PhysicsSettings{};
  p.hand_urdf = "/nonexistent/hand.urdf";
  EXPECT_THROW(runTrial(g.contour, g.config, TrialConditions{}, p), gripsim::InputError);
}

// ---------------------------------------------------------------------------------------------
// gripsim simulate (docs/design.md §Contract): one JSON object with units in the key names; bad
// input exits 2.

namespace {

using CommandRun = CommandOutput;

CommandRun runGripsim(const std::string& args) { return capture(std::string(GRIPSIM_EXE) + " " + args + " 2>&1"); }

}  // namespace

TEST(SimulateCommand, JsonHasStatusSuccessAndEveryMeasure) {
  const CommandRun r = runGripsim("simulate brick --config best --mu 0.6 --seed 3 --pos-error-mm 1 --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("status"), "success");
  EXPECT_EQ(j.at("success"), true);
  for (const char* key : {"slip_time_s", "drop_time_s", "com_displacement_grasp_mm", "com_displacement_transport_mm",
                          "rotation_out_of_plane_deg", "applied_palm_offset_mm", "simulated_s", "steps",
                          "wrench_force_n", "wrench_torque_nmm", "grip_force_n", "wrench_force_ratio"})
    EXPECT_TRUE(j.at(key).is_number()) << key;
  for (const char* key : {"finger_slide_mm", "contact_force_n", "contact_error_mm"}) EXPECT_EQ(j.at(key).size(), 3u);
  EXPECT_DOUBLE_EQ(j.at("conditions").at("mu").get<double>(), 0.6);
  EXPECT_DOUBLE_EQ(j.at("conditions").at("pos_error_mm").get<double>(), 1.0);
  EXPECT_GT(j.at("applied_palm_offset_mm").get<double>(), 0);
  // Every measure of the field table, and every physics setting under its campaign key.
  for (const auto& f : resultFields()) EXPECT_TRUE(j.contains(f.group.empty() ? f.name : f.group)) << f.name;
  for (const auto& f : physicsFields()) EXPECT_TRUE(j.at("physics").contains(f.name)) << f.name;
  EXPECT_EQ(j.at("physics").at("solver_iterations"), PhysicsSettings{}.solver_iterations);
}

// A mesh's prism is as tall as the mesh and weighs --mass-kg; outlines keep 50 mm, 0.3 kg.
TEST(SimulateCommand, AMeshInMetresIsSimulatedAtItsOwnHeightAndTheGivenMass) {
  const std::filesystem::path dir = gripsim::testing::processTempDir() / "simulate_mesh";
  std::filesystem::create_directories(dir);
  const std::string bottle = (dir / "bottle.obj").string();
  gripsim::testing::writeBoxInMetres(bottle, {70, 55, 191}, 12);  // its base 12 mm up: the height is the extent
  const CommandRun m = runGripsim("simulate " + bottle + " --mesh-unit m --mass-kg 0.066 --no-disturbance --json");
  ASSERT_EQ(m.exit_code, 0) << m.out;
  const auto jm = nlohmann::json::parse(m.out);
  EXPECT_NEAR(jm.at("object_height_mm").get<double>(), 191, 2);
  EXPECT_NEAR(jm.at("physics").at("object_height_mm").get<double>(), 191, 2);
  EXPECT_DOUBLE_EQ(jm.at("object_mass_kg").get<double>(), 0.066);
  // By density: 70 x 55 x 191 mm at 500 kg/m3 and weight index 2.
  const CommandRun d = runGripsim("simulate " + bottle + " --mesh-unit m --density-kg-m3 500 --weight 2 "
                                  "--object-height-mm 100 --no-disturbance --json");
  ASSERT_EQ(d.exit_code, 0) << d.out;
  const auto jd = nlohmann::json::parse(d.out);
  EXPECT_DOUBLE_EQ(jd.at("object_height_mm").get<double>(), 100) << "a given height wins over the mesh's";
  EXPECT_NEAR(jd.at("object_mass_kg").get<double>(), 2 * 500 * 0.070 * 0.055 * 0.100, 1e-3);
  const CommandRun b = runGripsim("simulate brick --no-disturbance --json");
  ASSERT_EQ(b.exit_code, 0) << b.out;
  const auto jb = nlohmann::json::parse(b.out);
  EXPECT_DOUBLE_EQ(jb.at("object_height_mm").get<double>(), 50);
  EXPECT_DOUBLE_EQ(jb.at("object_mass_kg").get<double>(), 0.3);
  const CommandRun bad = runGripsim("simulate brick --mass-kg 1 --density-kg-m3 500");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.out, "gripsim: error: --mass-kg: give either a mass or a density, not both\n");
}

TEST(SimulateCommand, TrialConditionsDoNotRenameTheConfigurations) {
  // --mu and --weight are the trial's: the ranking keeps the thesis's selection parameters,
  // so configuration 3 is the one `gripsim rank duck` lists as 3.
  const CommandRun a = runGripsim("simulate duck --config 3 --mu 1.2 --weight 2 --json");
  const CommandRun b = runGripsim("simulate duck --config 3 --mu 0.3 --json");
  ASSERT_EQ(a.exit_code, 0) << a.out;
  ASSERT_EQ(b.exit_code, 0) << b.out;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja.at("rank"), jb.at("rank"));
  EXPECT_DOUBLE_EQ(ja.at("quality").get<double>(), jb.at("quality").get<double>());
  EXPECT_DOUBLE_EQ(ja.at("conditions").at("weight").get<double>(), 2.0);
  // The selection parameters have their own options.
  const CommandRun c = runGripsim("simulate duck --config 3 --select-mu 0.3 --json");
  ASSERT_EQ(c.exit_code, 0) << c.out;
}

TEST(SimulateCommand, TablePrintsTheOutcome) {
  const CommandRun r = runGripsim("simulate square");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("outcome"), std::string::npos);
  EXPECT_NE(r.out.find("mean normal force held (N)"), std::string::npos);
}

TEST(SimulateCommand, BadInputExitsTwoWithOneLine) {
  for (const char* args : {"simulate brick --config 9999", "simulate brick --config x", "simulate no_such_shape",
                           "simulate brick --weight -2", "simulate brick --time-step-s 0",
                           "simulate brick --hand /nonexistent.urdf"}) {
    const CommandRun r = runGripsim(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.out;
    EXPECT_EQ(r.out.rfind("gripsim: error: ", 0), 0u) << args << ": " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << args << ": " << r.out;
  }
}
