// The MuJoCo engine through the Engine interface: the scene is the Bullet one (the
// object's mass properties and frames, the hand's kinematics), the object rests, friction is the
// trial's mu exactly, the drives close, stall and hold as specified, and runs are bit-identical.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <thread>
#include <vector>

#include <Eigen/Geometry>

#include "gripsim/error.hpp"
#include "gripsim/physics/engine.hpp"
#include "gripsim/physics/hand_model.hpp"
#include "gripsim/physics/object_model.hpp"

using namespace gripsim;
using namespace gripsim::physics;

namespace {

constexpr double kDeg = kPi / 180;
constexpr double kDt = 0.002;

const HandModel& hand() {
  static const HandModel m = loadHandModel(defaultHandUrdf());
  return m;
}

Contour contourOf(std::vector<Vec2> v) {
  Contour c;
  c.vertices = std::move(v);
  return c;
}

// The built-in brick, 120 x 60 mm, 50 mm tall.
Contour brick() { return contourOf({{-60, -30}, {60, -30}, {60, 30}, {-60, 30}}); }
Contour lShape() { return contourOf({{0, 0}, {60, 0}, {60, 20}, {20, 20}, {20, 80}, {0, 80}}); }

// One engine's world with its object.
struct World {
  ObjectModel object;
  std::unique_ptr<Engine> engine;
  World(const Contour& c, double mass_kg, double mu, double gravity = 9.81) {
    object = makeObjectModel(c, 50, mass_kg);
    EngineSetup s;
    s.hand = &hand();
    s.object = &object;
    s.mu = mu;
    s.pad_torsion_m = padTorsionM(mu, PhysicsSettings{}.pad_patch_radius_mm * 1e-3);
    s.time_step_s = kDt;
    s.gravity_mps2 = gravity;
    engine = makeMujocoEngine(s);
  }
  void run(double seconds, const Vec3& load = Vec3(0, 0, 0)) {
    const long n = std::lround(seconds / kDt);
    for (long i = 0; i < n; ++i) engine->step(load, Vec3(0, 0, 0));
  }
};

// The brick's best grip (gripsim rank brick: configuration 1): spread 0, palm at (-2.6, 0) mm
// with yaw -90 deg, the thumb on the +x end, F1 and F2 on the -x end. Seen from the side each
// pad meets its end about 104 mm below its knuckle at proximal 55 deg (F1, F2) and 52.5 deg
// (thumb): the palm at 138.8 mm puts the pads at the brick's mid-height. The fingers start
// 0.2 rad short of those angles (as the trial pre-shapes them).
const Vec3 kBrickPalm(-0.002604, 0, 0.1388);
constexpr double kBrickYaw = -kPi / 2;
const std::array<double, 3> kBrickPreshape = {55 * kDeg - 0.2, 55 * kDeg - 0.2, 52.5 * kDeg - 0.2};
const std::array<double, 3> kBrickTorques = {1.0, 1.0, 2.0};  // the thumb against two fingers

// Closes the hand on the brick standing on the table until the fingers have stalled.
void closeOnBrick(World& w) {
  w.engine->placePalm(kBrickPalm, kBrickYaw, 0.0, kBrickPreshape);
  w.run(0.05);
  w.engine->closeFingers(2.5, kBrickTorques);
  w.run(0.4);
}

// Each finger's moment of its contact forces about its proximal axis (N m), the torque its
// motor holds them with.
std::array<double, 3> contactMoments(const Engine& e) {
  std::array<double, 3> out{};
  for (const auto& c : e.handContacts()) {
    const auto links = e.linkTransforms();
    const std::string name = std::string("f") + char('1' + c.finger) + "_proximal_link";
    for (const auto& [n, t] : links)
      if (n == name) {
        const Vec3 axis = t.rotation.column(1);  // the knuckle turns about its link's y
        // The force on the finger is the reaction of the one on the object.
        out[c.finger] += -(c.point_world - t.translation).cross(-c.normal_force).dot(axis);
      }
  }
  return out;
}

Transform linkWorld(const Engine& e, const std::string& name) {
  for (const auto& [n, t] : e.linkTransforms())
    if (n == name) return t;
  ADD_FAILURE() << "no link " << name;
  return Transform();
}

}  // namespace

// Placed at rest on the table, the object stays: no corner of it moves 0.1 mm in a second.
TEST(MujocoEngine, ObjectAtRestStaysAtRest) {
  World w(lShape(), 0.3, 0.5);
  w.engine->placePalm(Vec3(0, 0, 0.4), 0, 0, {});
  std::vector<Vec3> corners;  // contour frame, m
  for (const Vec2& v : lShape().vertices)
    for (double z : {0.0, 0.05}) corners.emplace_back(Real(v.x() * 1e-3), Real(v.y() * 1e-3), Real(z));
  const Transform start = w.engine->objectContourFrame();
  double worst_mm = 0;
  for (int i = 0; i < 500; ++i) {
    w.run(kDt);
    for (const auto& c : corners)
      worst_mm = std::max(worst_mm, double((w.engine->objectContourFrame() * c - start * c).norm()) * 1e3);
  }
  const Transform end = w.engine->objectContourFrame();
  std::printf("rest: worst corner %.4f mm, centre %.4f mm (sink %.4f mm), speed %.2e m/s\n", worst_mm,
              (end.translation - start.translation).norm() * 1e3, (start.translation.z() - end.translation.z()) * 1e3,
              w.engine->objectLinearVelocity().norm());
  EXPECT_LT(worst_mm, 0.1);
  EXPECT_LT(w.engine->objectLinearVelocity().norm(), 1e-3);
  EXPECT_LT(w.engine->objectAngularVelocity().norm(), 1e-2);
  EXPECT_TRUE(w.engine->handContacts().empty());
}

// Seen from above the knuckles, finger bases and planes of motion are the core's finger lines
// (the kinematic tree is the URDF's), and the links are named as the URDF's, palm first.
TEST(MujocoEngine, HandKinematicsMatchTheCore) {
  World w(lShape(), 0.3, 0.5);
  const BarrettGeometry g;
  const auto links = w.engine->linkTransforms();
  ASSERT_EQ(links.size(), hand().links.size());
  for (std::size_t i = 0; i < links.size(); ++i) EXPECT_EQ(links[i].first, hand().links[i].name);
  const Vec3 centre(0.12, -0.05, 0.4);
  const double yaw = 0.7;
  for (double spread_deg : {0.0, 30.0, 60.0, 90.0}) {
    SCOPED_TRACE(spread_deg);
    w.engine->placePalm(centre, yaw, spread_deg * kDeg, {});
    const Transform palm = w.engine->palmTransform();
    EXPECT_LT((palm.translation - centre).norm() * 1e3, 1e-3);
    EXPECT_NEAR(palm.rotation.column(2).z(), 1.0, 1e-9);
    EXPECT_NEAR(std::atan2(palm.rotation.column(0).y(), palm.rotation.column(0).x()), yaw, 1e-6);
    for (int f = 0; f < 3; ++f) {
      const std::string finger = std::string("f") + char('1' + f);
      const FingerLine line = fingerLine(g, f, spread_deg * kDeg);
      const Transform knuckle = palm.inverse() * linkWorld(*w.engine, finger + "_proximal_link");
      EXPECT_NEAR(knuckle.translation.x() * 1e3, line.knuckle_mm.x(), 0.1) << finger;
      EXPECT_NEAR(knuckle.translation.y() * 1e3, line.knuckle_mm.y(), 0.1) << finger;
      const Vec3 out = knuckle.rotation.column(0);
      EXPECT_LT(angleBetween(Vec2(out.x(), out.y()), -line.push), 0.1 * kDeg) << finger;
      EXPECT_NEAR(w.engine->proximalAngle(f), 0.0, 1e-9);
      EXPECT_NEAR(w.engine->distalAngle(f), g.distal_offset_rad, 1e-9);
    }
  }
}

// Gravity on, mount holding: the fingers close under their velocity drives to the joint limit,
// the distal joints follow their coupling, the spread and the palm hold.
TEST(MujocoEngine, FingersClosingOnNothingReachTheirLimits) {
  World w(lShape(), 0.3, 0.5);
  const BarrettGeometry g;
  const Vec3 centre(0.05, 0.02, 0.5);
  w.engine->placePalm(centre, 0.3, 45 * kDeg, {});
  w.engine->closeFingers(1.5, {2.0, 2.0, 4.0});
  double worst_mimic_deg = 0;
  for (int step = 0; step < 1000; ++step) {
    w.run(kDt);
    for (int f = 0; f < 3; ++f) {
      ASSERT_TRUE(std::isfinite(w.engine->proximalAngle(f))) << "step " << step;
      const double mimic = g.distal_offset_rad + g.distal_coupling * w.engine->proximalAngle(f);
      worst_mimic_deg = std::max(worst_mimic_deg, std::abs(w.engine->distalAngle(f) - mimic) / kDeg);
    }
  }
  std::printf("proximal %.3f %.3f %.3f deg; worst distal mimic error %.3f deg; palm sag %.4f mm\n",
              w.engine->proximalAngle(0) / kDeg, w.engine->proximalAngle(1) / kDeg, w.engine->proximalAngle(2) / kDeg,
              worst_mimic_deg, (w.engine->palmTransform().translation - centre).norm() * 1e3);
  EXPECT_LT(worst_mimic_deg, 2.0);
  for (int f = 0; f < 3; ++f) EXPECT_NEAR(w.engine->proximalAngle(f) / kDeg, 140.0, 0.5) << f;
  EXPECT_LT((w.engine->palmTransform().translation - centre).norm() * 1e3, 1.0);
  EXPECT_TRUE(w.engine->handContacts().empty());
}

// The object's body frame is ObjectBody's (centre of mass, principal axes), its contour frame
// starts as the world frame, and it moves as its exact mass and principal inertia say: a load
// on the floating object changes its velocities by dt / m and dt I^-1.
TEST(MujocoEngine, ObjectCarriesTheExactMassProperties) {
  World w(lShape(), 0.24, 0.5, 0.0);  // no gravity: the object floats once pushed off the table
  const PrismMassProperties& mp = w.object.mass;
  const Transform body = w.engine->objectTransform();
  EXPECT_NEAR(body.translation.x() * 1e3, mp.centre_mm.x(), 1e-4);
  EXPECT_NEAR(body.translation.y() * 1e3, mp.centre_mm.y(), 1e-4);
  EXPECT_NEAR(body.translation.z() * 1e3, 25.0, 1e-4);
  const Vec3 x_axis = body.rotation.column(0);
  EXPECT_NEAR(std::atan2(x_axis.y(), x_axis.x()), mp.principal_angle_rad, 1e-6);
  ASSERT_GT(std::abs(mp.principal_angle_rad), 0.1);  // the L's axes are not the contour's
  const Transform contour = w.engine->objectContourFrame();
  EXPECT_LT(contour.translation.norm() * 1e3, 1e-4);
  EXPECT_NEAR(contour.rotation.column(0).x(), 1.0, 1e-6);

  w.engine->placePalm(Vec3(0, 0, 0.4), 0, 0, {});
  w.run(0.1, Vec3(0, 0, 0.5));  // up off the table, then coast
  w.run(0.1);
  ASSERT_GT(w.engine->objectTransform().translation.z() - 0.025, 0.005);
  const Vec3 v0 = w.engine->objectLinearVelocity(), w0 = w.engine->objectAngularVelocity();
  const Vec3 force(0.3, -0.2, 0.4), torque(0.004, -0.003, 0.002);
  w.engine->step(force, torque);
  const Vec3 dv = w.engine->objectLinearVelocity() - v0;
  const Vec3 dw = w.engine->objectAngularVelocity() - w0;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(dv[i], force[i] / mp.mass_kg * kDt, 1e-6) << i;
  const Rotation R = w.engine->objectTransform().rotation;
  const Vec3 in_body = R.transposed() * torque;
  const Vec3 expected =
      R * Vec3(Real(in_body.x() / (mp.principal_kgmm2.x() * 1e-6)), Real(in_body.y() / (mp.principal_kgmm2.y() * 1e-6)),
               Real(in_body.z() / (mp.principal_kgmm2.z() * 1e-6))) * Real(kDt);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(dw[i], expected[i], 1e-3 * expected.norm()) << i;
}

// Closed on the brick standing on the table, every finger stalls with its motor torque: the
// moment of its pad force about its knuckle is the closing torque (pad force = torque / lever,
// 9.6 N and 19.2 N here), the forces push the brick away from the pads, on the distal links.
TEST(MujocoEngine, ClosingOnABrickStallsAtTheMotorTorques) {
  World w(brick(), 0.3, 0.8);
  closeOnBrick(w);
  const auto moments = contactMoments(*w.engine);
  for (int f = 0; f < 3; ++f) {
    std::printf("F%d: proximal %.2f deg, moment of its contacts %.3f N m (torque %.1f)\n", f + 1,
                w.engine->proximalAngle(f) / kDeg, moments[f], kBrickTorques[f]);
    EXPECT_NEAR(moments[f] / kBrickTorques[f], 1.0, 0.05) << "F" << f + 1;
  }
  const Vec3 centre = w.engine->objectTransform().translation;
  std::array<int, 3> on{};
  for (const auto& c : w.engine->handContacts()) {
    ++on[c.finger];
    EXPECT_EQ(c.segment, FingerSegment::Distal);
    EXPECT_NEAR(c.normal_force.norm() / c.normal_n, 1.0, 1e-6);
    const double inwards = c.point_world.x() < centre.x() ? 1 : -1;  // on the brick's ends: along x, inwards
    EXPECT_GT(inwards * c.normal_force.x(), 0.999 * c.normal_n);
    EXPECT_NEAR(std::abs(c.point_world.x()), 0.0605, 0.001);  // the ends, x = +-60 mm, within the margin
  }
  for (int f = 0; f < 3; ++f) EXPECT_GT(on[f], 0) << "F" << f + 1;
  EXPECT_LT((centre - Vec3(0, 0, 0.025)).norm() * 1e3, 1.0);  // not shoved
}

// Friction is the trial's mu exactly, also above 1 (no combine rule): closed on the brick and
// the fingers then locked (rigid bounds at their stall angles, so that the pads cannot roll),
// an upward load at its centre of mass lifts it off the table at its weight and slides it
// through the pads once the rest exceeds mu times their normal forces.
TEST(MujocoEngine, HandContactsTakeTheTrialsMuExactly) {
  for (double mu : {0.3, 0.8, 1.5}) {
    SCOPED_TRACE(mu);
    World w(brick(), 0.1, mu);  // light: it covers the 1 mm that say "slid" within 0.4 N of its slip load
    closeOnBrick(w);
    for (int f = 0; f < 3; ++f) {
      const double q = w.engine->proximalAngle(f);
      w.engine->setProximalBounds(f, q, q, std::numeric_limits<double>::infinity());
    }
    const double weight = 0.1 * 9.81, rate = 10;  // N, N/s
    std::array<Vec3, 3> start;
    auto inDistal = [&](int f) {
      return w.engine->distalTransform(f).inverse() * w.engine->objectTransform().translation;
    };
    for (int f = 0; f < 3; ++f) start[f] = inDistal(f);
    std::vector<double> normals;  // the pads' total normal force, step by step
    double slip_load = -1;
    for (int i = 1; i < 10000 && slip_load < 0; ++i) {
      double sum = 0;
      for (const auto& c : w.engine->handContacts()) sum += c.normal_n;
      normals.push_back(sum);
      const double load = rate * i * kDt;
      w.engine->step(Vec3(0, 0, Real(load)), Vec3(0, 0, 0));
      double slid = 0;
      for (int f = 0; f < 3; ++f) slid += (inDistal(f) - start[f]).norm() / 3;
      if (slid > 0.001) slip_load = load;
    }
    ASSERT_GT(slip_load, 0) << "never slid";
    const std::size_t window = std::min<std::size_t>(normals.size(), 50);  // the last 0.1 s
    double normal = 0;
    for (std::size_t k = normals.size() - window; k < normals.size(); ++k) normal += normals[k] / double(window);
    const double ratio = (slip_load - weight) / (mu * normal);
    std::printf("mu %.1f: slid at %.2f N, weight %.2f N, normal %.2f N: friction / (mu N) = %.3f\n", mu, slip_load,
                weight, normal, ratio);
    EXPECT_NEAR(ratio, 1.0, 0.1);
  }
}

// Bounds on the proximal joints: a rigid one stops the finger, a bounded one yields to a drive
// stronger than it and holds against a weaker one; and the breakaway's distal drive closes a
// blocked finger's distal link on to its limit.
TEST(MujocoEngine, ProximalBoundsAndBreakaway) {
  World w(lShape(), 0.3, 0.5);
  const BarrettGeometry g;
  w.engine->placePalm(Vec3(0, 0, 0.5), 0, 0, {});
  w.engine->closeFingers(1.5, {1.0, 1.0, 1.0});
  const double infinity = std::numeric_limits<double>::infinity();
  w.engine->setProximalBounds(0, 0, 50 * kDeg, infinity);
  w.engine->setProximalBounds(1, 0, 50 * kDeg, 0.3);
  w.engine->setProximalBounds(2, 0, 50 * kDeg, 3.0);
  w.run(2.0);
  std::printf("bounded at 50 deg: %.2f (rigid), %.2f (0.3 N m), %.2f (3 N m) deg\n", w.engine->proximalAngle(0) / kDeg,
              w.engine->proximalAngle(1) / kDeg, w.engine->proximalAngle(2) / kDeg);
  EXPECT_NEAR(w.engine->proximalAngle(0) / kDeg, 50, 0.5);
  EXPECT_NEAR(w.engine->proximalAngle(1) / kDeg, 140, 0.5);
  EXPECT_NEAR(w.engine->proximalAngle(2) / kDeg, 50, 2.0);
  const double mimic = g.distal_offset_rad + g.distal_coupling * w.engine->proximalAngle(0);
  EXPECT_NEAR(w.engine->distalAngle(0), mimic, 1 * kDeg);
  EXPECT_FALSE(w.engine->brokenAway(0));
  EXPECT_NEAR(w.engine->distalAngle(2), g.distal_offset_rad + g.distal_coupling * w.engine->proximalAngle(2), 1 * kDeg);
  for (int f : {0, 2}) {
    w.engine->breakAway(f);
    EXPECT_TRUE(w.engine->brokenAway(f));
  }
  w.run(2.0);
  const double distal_upper = g.distal_offset_rad + g.distal_coupling * g.proximal_max_rad;
  for (int f : {0, 2}) {
    EXPECT_NEAR(w.engine->proximalAngle(f) / kDeg, 50, f == 0 ? 0.5 : 2.0) << f;  // rigid, bounded at 3 N m
    EXPECT_NEAR(w.engine->distalAngle(f) / kDeg, distal_upper / kDeg, 1.0) << f;
  }
}

// Two identical worlds give bit-identical states, also on another thread.
TEST(MujocoEngine, IdenticalRunsAreBitIdentical) {
  auto run = [] {
    World w(brick(), 0.3, 0.6);
    closeOnBrick(w);
    w.engine->setPalmTarget(kBrickPalm + Vec3(0, 0, 0.02), kBrickYaw, Vec3(0, 0, 0));
    w.run(0.2);
    std::vector<double> state;
    const Transform t = w.engine->objectTransform();
    for (int i = 0; i < 3; ++i) state.push_back(t.translation[i]);
    const Quat q = t.quat();
    for (double v : {q.x, q.y, q.z, q.w}) state.push_back(v);
    for (int f = 0; f < 3; ++f) {
      state.push_back(w.engine->proximalAngle(f));
      state.push_back(w.engine->distalAngle(f));
    }
    for (const auto& c : w.engine->handContacts()) state.push_back(c.normal_n);
    return state;
  };
  const std::vector<double> a = run(), b = run();
  std::vector<double> c;
  std::thread([&] { c = run(); }).join();
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  EXPECT_GT(a.size(), 13u);  // the fingers still touch
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.data(), c.data(), a.size() * sizeof(double)), 0);
}

// A step MuJoCo finds bad (it then resets its data) leaves the object's velocities non-finite,
// so that the trial's watchdog reports the trial unstable rather than going on from a reset
// world; so does a non-finite velocity set from outside.
TEST(MujocoEngine, DivergenceReadsAsNonFinite) {
  {
    World w(brick(), 0.3, 0.5);
    w.engine->placePalm(kBrickPalm, kBrickYaw, 0, {});
    w.run(0.01);
    w.engine->step(Vec3(0, 0, 1e12f), Vec3(0, 0, 0));  // qacc beyond MuJoCo's bound
    EXPECT_FALSE(std::isfinite(w.engine->objectLinearVelocity().norm()));
    EXPECT_FALSE(std::isfinite(w.engine->objectAngularVelocity().norm()));
    w.run(0.01);
    EXPECT_FALSE(std::isfinite(w.engine->objectLinearVelocity().norm()));
    EXPECT_TRUE(w.engine->handContacts().empty());
    EXPECT_EQ(w.engine->steps(), 11);
  }
  {
    World w(brick(), 0.3, 0.5);
    w.engine->placePalm(kBrickPalm, kBrickYaw, 0, {});
    w.run(0.01);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    w.engine->setObjectLinearVelocity(Vec3(Real(nan), 0, 0));
    EXPECT_FALSE(std::isfinite(w.engine->objectLinearVelocity().norm()));
    w.run(kDt);
    EXPECT_FALSE(std::isfinite(w.engine->objectLinearVelocity().norm()));
  }
}

// A description MuJoCo cannot build, one without the Barrett joints or one that is not the
// planner's hand is the description's error (InputError naming the URDF), never a crash.
TEST(MujocoEngine, BadHandDescriptionsAreInputErrors) {
  const ObjectModel object = makeObjectModel(brick(), 50, 0.3);
  auto build = [&](const HandModel& h, const BarrettGeometry& g = BarrettGeometry{}) {
    EngineSetup s;
    s.hand = &h;
    s.geometry = g;
    s.object = &object;
    return makeMujocoEngine(s);
  };
  HandModel impossible = hand();
  impossible.links[4].inertia_diag_kgm2 = {1e-6, 1e-6, 1e-3};  // violates A + B >= C
  try {
    build(impossible);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), hand().urdf_path);
    EXPECT_NE(e.problem().find("MuJoCo"), std::string::npos) << e.problem();
    EXPECT_NE(e.problem().find(hand().links[4].name), std::string::npos) << e.problem();
    EXPECT_EQ(e.problem().find('\n'), std::string::npos) << e.problem();
    std::printf("%s\n", e.what());
  }
  HandModel no_thumb = hand();
  no_thumb.joints[static_cast<std::size_t>(no_thumb.jointIndex("f3_distal"))].name = "f3_tip";
  EXPECT_THROW(build(no_thumb), InputError);
  BarrettGeometry longer;  // the planner's hand and the description must agree
  longer.proximal_mm = 72;
  EXPECT_THROW(build(hand(), longer), InputError);
  EXPECT_NO_THROW(build(hand()));
}
