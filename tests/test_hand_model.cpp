// The hand description agrees with itself and with the core: committed files = generator
// output, URDF structure and mimics, finger lines seen from above = gripsim::fingerLine,
// fingertip reach = BarrettGeometry::tipReach, the rounded pads, mass, and a clean close in an
// empty world.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>

#include "gripsim/error.hpp"
#include "gripsim/physics/bullet/hand_instance.hpp"
#include "gripsim/physics/engine.hpp"
#include "gripsim/physics/object_model.hpp"
#include "gripsim/physics/bullet/scene.hpp"
#include "hand_description.hpp"

namespace fs = std::filesystem;
using namespace gripsim;
using gripsim::physics::HandInstance;
using gripsim::physics::HandModel;

namespace {

constexpr double kDeg = kPi / 180;
constexpr int kMountLinks = 3;  // hand_model.hpp: multibody link 3 + i is model link i

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path makeTempDir() {
  std::string templ = (fs::temp_directory_path() / "gripsim_hand_XXXXXX").string();
  EXPECT_NE(mkdtemp(templ.data()), nullptr);
  return templ;
}

struct World {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
};

const HandModel& model() {
  static const HandModel m = physics::loadHandModel(physics::defaultHandUrdf());
  return m;
}

btTransform linkWorld(const HandInstance& hand, const std::string& name) {
  for (const auto& [n, t] : hand.linkTransforms())
    if (n == name) return t;
  ADD_FAILURE() << "no link " << name;
  return btTransform::getIdentity();
}

int mbLinkOfJoint(const std::string& joint) { return kMountLinks + model().jointIndex(joint) + 1; }

const char* const kFinger[3] = {"f1", "f2", "f3"};

}  // namespace

TEST(HandModel, CommittedFilesAreWhatTheGeneratorWrites) {
  const fs::path committed = fs::path(physics::defaultHandUrdf()).parent_path();
  const fs::path tmp = makeTempDir();
  const auto written = hand::writeBarrettHand(tmp.string(), BarrettGeometry{});
  ASSERT_EQ(written.size(), 6u);
  for (const auto& f : hand::describeBarrettHand(BarrettGeometry{})) {
    SCOPED_TRACE(f.relative_path);
    EXPECT_EQ(readFile(tmp / f.relative_path), f.contents);
    ASSERT_TRUE(fs::exists(committed / f.relative_path)) << "run gripsim-make-hand";
    EXPECT_TRUE(readFile(committed / f.relative_path) == f.contents)
        << "models/barrett is stale: run build/gripsim-make-hand";
  }
  // No stray meshes: every committed mesh is one the generator writes.
  std::size_t meshes = 0;
  for (const auto& e : fs::directory_iterator(committed / "meshes")) meshes += e.is_regular_file();
  EXPECT_EQ(meshes, 5u);
  fs::remove_all(tmp);
}

TEST(HandModel, UrdfHasTheBarrettStructure) {
  const HandModel& m = model();
  const BarrettGeometry g;
  ASSERT_EQ(m.links.size(), 10u);
  EXPECT_EQ(m.links[0].name, "palm");
  ASSERT_EQ(m.joints.size(), 9u);
  for (std::size_t j = 0; j < m.joints.size(); ++j) EXPECT_EQ(m.joints[j].child, m.links[j + 1].name);
  for (const auto& l : m.links) {
    SCOPED_TRACE(l.name);
    ASSERT_TRUE(l.collision && l.visual);
    EXPECT_GE(l.collision->vertices_m.size(), 8u);
    EXPECT_GE(l.collision->triangles.size(), 12u);
    EXPECT_GT(l.mass_kg, 0);
  }
  EXPECT_GE(m.totalMassKg(), 1.0);
  EXPECT_LE(m.totalMassKg(), 1.4);
  EXPECT_GE(m.links[0].mass_kg, 0.6);
  EXPECT_LE(m.links[0].mass_kg, 0.8);

  const auto& f2 = m.joints[m.jointIndex("f2_spread")];
  EXPECT_EQ(f2.mimic_of, "f1_spread");
  EXPECT_DOUBLE_EQ(f2.mimic_multiplier, 1.0);
  EXPECT_DOUBLE_EQ(f2.mimic_offset_rad, 0.0);
  for (const char* s : {"f1_spread", "f2_spread"}) {
    const auto& j = m.joints[m.jointIndex(s)];
    EXPECT_EQ(j.type, HandModel::Joint::Type::Revolute);
    EXPECT_NEAR(j.lower_rad, 0, 1e-9);
    EXPECT_NEAR(j.upper_rad, kPi, 1e-8);
    EXPECT_GT(j.effort_nm, 0);
  }
  EXPECT_EQ(m.joints[m.jointIndex("f3_base_joint")].type, HandModel::Joint::Type::Fixed);
  EXPECT_LT(m.jointIndex("f3_spread"), 0);
  for (const char* f : kFinger) {
    const std::string p(f);
    const auto& prox = m.joints[m.jointIndex(p + "_proximal")];
    const auto& dist = m.joints[m.jointIndex(p + "_distal")];
    EXPECT_EQ(prox.parent, p + "_base");
    EXPECT_TRUE(prox.mimic_of.empty());
    EXPECT_NEAR(prox.lower_rad, 0, 1e-9);
    EXPECT_NEAR(prox.upper_rad, 140 * kDeg, 1e-8);
    EXPECT_GT(prox.effort_nm, 0);
    EXPECT_EQ(dist.mimic_of, p + "_proximal");
    EXPECT_NEAR(dist.mimic_multiplier, 1.0 / 3.0, 1e-9);
    EXPECT_NEAR(dist.mimic_offset_rad, 42 * kDeg, 1e-9);
    EXPECT_NEAR(dist.lower_rad, 42 * kDeg, 1e-8);
    EXPECT_NEAR(dist.upper_rad, (42 + 140.0 / 3) * kDeg, 1e-8);
    EXPECT_NEAR(dist.origin.translation.x() * 1e3, g.proximal_mm, 1e-6);
  }
}

// Seen from above, the built multibody's finger bases, knuckles and planes of motion are the
// core's finger lines, at any palm pose and for every spread the planner uses.
TEST(HandModel, FingerLinesFromAboveMatchTheCore) {
  World w;
  const BarrettGeometry g;
  HandInstance hand(w.world, model(), g);
  const btVector3 centre(0.12, -0.05, 0.4);
  const double yaw = 0.7;
  for (double spread_deg : {0.0, 30.0, 60.0, 90.0}) {
    SCOPED_TRACE(spread_deg);
    const double spread = spread_deg * kDeg;
    hand.placePalm(centre, yaw, spread);
    EXPECT_NEAR(hand.spreadAngle(), spread, 1e-6);  // single-precision Bullet
    const btTransform palm = hand.palmTransform();
    EXPECT_NEAR((palm.getOrigin() - centre).length() * 1e3, 0, 1e-3);
    EXPECT_NEAR(palm.getBasis().getColumn(2).z(), 1.0, 1e-9);  // palm faces -z
    EXPECT_NEAR(std::atan2(palm.getBasis().getColumn(0).y(), palm.getBasis().getColumn(0).x()), yaw, 1e-6);
    const btTransform to_palm = palm.inverse();
    EXPECT_EQ(hand.fingerOfLink(kMountLinks), -1);  // the palm
    EXPECT_EQ(hand.fingerOfLink(0), -1);            // a mount carriage
    for (int f = 0; f < 3; ++f) {
      const int distal_link = kMountLinks + model().linkIndex(std::string(kFinger[f]) + "_distal_link");
      EXPECT_EQ(hand.fingerOfLink(distal_link), f);
      SCOPED_TRACE(kFinger[f]);
      const FingerLine line = fingerLine(g, f, spread);
      const btTransform knuckle = to_palm * linkWorld(hand, std::string(kFinger[f]) + "_proximal_link");
      EXPECT_NEAR(knuckle.getOrigin().x() * 1e3, line.knuckle_mm.x(), 0.1);
      EXPECT_NEAR(knuckle.getOrigin().y() * 1e3, line.knuckle_mm.y(), 0.1);
      // The finger's plane of motion contains its push line: the link's x axis points outward
      // along -push, its joint axis (y) is horizontal.
      const btVector3 out = knuckle.getBasis().getColumn(0);
      const double heading_error = angleBetween(Vec2(out.x(), out.y()), -line.push);
      EXPECT_LT(heading_error, 0.1 * kDeg);
      EXPECT_NEAR(knuckle.getBasis().getColumn(1).z(), 0.0, 1e-6);
      if (f != kThumb) {
        const btTransform base = to_palm * linkWorld(hand, std::string(kFinger[f]) + "_base");
        EXPECT_NEAR(base.getOrigin().x() * 1e3, line.base_mm.x(), 0.1);
        EXPECT_NEAR(base.getOrigin().y() * 1e3, line.base_mm.y(), 0.1);
      }
    }
  }
}

// The protocol's own forward kinematics (it keeps pre-shaped fingers off the object before any
// engine steps) puts every link where each engine's placePalm does.
TEST(HandModel, LinkFramesInPalmAreWhereTheEnginesPutTheLinks) {
  Contour c;
  c.vertices = {{-60, -30}, {60, -30}, {60, 30}, {-60, 30}};
  const physics::ObjectModel object = physics::makeObjectModel(c, 50, 0.3);
  physics::EngineSetup setup;
  setup.hand = &model();
  setup.object = &object;
  const physics::Vec3 centre(0.12f, -0.05f, 0.3f);
  const double yaw = 0.7, spread = 50 * kDeg;
  const std::array<double, 3> proximal = {0.3, 0.9, 1.4};
  const std::vector<physics::Transform> frames = physics::linkFramesInPalm(model(), spread, proximal);
  const physics::Transform palm(physics::Quat::axisAngle(physics::Vec3(0, 0, 1), physics::Real(yaw)), centre);
  for (physics::EngineKind kind : {physics::EngineKind::Bullet, physics::EngineKind::Mujoco}) {
    SCOPED_TRACE(physics::engineName(kind));
    auto engine = physics::makeEngine(kind, setup);
    engine->placePalm(centre, yaw, spread, proximal);
    for (const auto& [name, t] : engine->linkTransforms()) {
      SCOPED_TRACE(name);
      const physics::Transform mine = palm * frames[model().linkIndex(name)];
      EXPECT_LT(physics::length(mine.translation - t.translation) * 1e3, 0.01);
      EXPECT_LT((mine.rotation.m - t.rotation.m).cwiseAbs().maxCoeff(), 1e-5);  // about 1e-5 rad
    }
  }
}

// The fingertip (pad middle on the distal axis) moves as BarrettGeometry::tipReach says, and the
// fully open reach against the thesis's eta is what models/barrett/README.md states.
TEST(HandModel, FingertipReachMatchesTheCore) {
  World w;
  const BarrettGeometry g;
  HandInstance hand(w.world, model(), g);
  hand.placePalm(btVector3(0, 0, 0.4), 0.0, 0.0);
  btMultiBody* mb = hand.body();
  const double z_tip_mm = g.distal_mm;
  auto setFinger = [&](int f, double q) {
    mb->setJointPos(mbLinkOfJoint(std::string(kFinger[f]) + "_proximal"), q);
    mb->setJointPos(mbLinkOfJoint(std::string(kFinger[f]) + "_distal"), g.distal_offset_rad + g.distal_coupling * q);
  };
  for (int f = 0; f < 3; ++f) {
    for (double q_deg : {0.0, 20.0, 45.0, 90.0, 120.0, 140.0}) {
      SCOPED_TRACE(std::string(kFinger[f]) + " " + std::to_string(q_deg));
      setFinger(f, q_deg * kDeg);
      const btTransform to_palm = hand.palmTransform().inverse();
      const btTransform knuckle = to_palm * linkWorld(hand, std::string(kFinger[f]) + "_proximal_link");
      const btVector3 tip = to_palm * linkWorld(hand, std::string(kFinger[f]) + "_distal_link") *
                            btVector3(z_tip_mm * 1e-3, 0, 0);
      const FingerLine line = fingerLine(g, f, 0.0);
      const Vec2 rel = Vec2(tip.x(), tip.y()) * 1e3 - line.knuckle_mm;
      EXPECT_NEAR(rel.dot(-line.push), g.tipReach(q_deg * kDeg), 0.1);
      EXPECT_NEAR(cross(rel, line.push), 0.0, 0.1);  // stays in the finger's plane
      EXPECT_LE(tip.z(), knuckle.getOrigin().z() + 1e-6);  // closing bends towards -z
    }
    setFinger(f, 0.0);
  }

  // Fully open: tip over the palm centre's distance (thumb, along +y).
  const btTransform to_palm = hand.palmTransform().inverse();
  const btVector3 tip_open = to_palm * linkWorld(hand, "f3_distal_link") * btVector3(z_tip_mm * 1e-3, 0, 0);
  const double open_reach_mm = tip_open.y() * 1e3;
  EXPECT_NEAR(open_reach_mm, g.knuckle_offset_mm + g.tipReach(0.0), 0.1);
  constexpr double kEtaMm = 101.5;  // thesis 4.3.6, C6's optimal maximum extension
  // Mechanically the open finger reaches about 60 mm past eta, but its pad then faces down
  // and inward at 42 deg: eta is no reach limit. The largest extension at which the distal pad
  // stands vertical (pushes horizontally) is at q = (90 - 42) / (4/3) = 36 deg.
  const double q_vertical = (kPi / 2 - g.distal_offset_rad) / (1 + g.distal_coupling);
  setFinger(kThumb, q_vertical);
  const btTransform distal = hand.palmTransform().inverse() * linkWorld(hand, "f3_distal_link");
  EXPECT_NEAR(distal.getBasis().getColumn(0).z(), -1.0, 1e-6);
  const btVector3 pad_surface = distal * btVector3(z_tip_mm * 1e-3, 0, -g.pad_thickness_mm * 1e-3);
  const double vertical_pad_extension_mm = pad_surface.y() * 1e3;
  const double vertical_axis_extension_mm = distal.getOrigin().y() * 1e3;
  EXPECT_NEAR(vertical_axis_extension_mm, g.knuckle_offset_mm + g.proximal_mm * std::cos(q_vertical), 0.1);
  // eta lies between the pad surface and the link axis of that posture, within 5 mm of each.
  EXPECT_LT(vertical_pad_extension_mm, kEtaMm);
  EXPECT_GT(vertical_axis_extension_mm, kEtaMm);
  EXPECT_LT(kEtaMm - vertical_pad_extension_mm, 5.0);
  EXPECT_LT(vertical_axis_extension_mm - kEtaMm, 5.5);
  std::printf("open reach %.1f mm (eta %.1f, +%.1f); distal vertical at q = %.1f deg: "
              "axis %.1f mm, pad surface %.1f mm\n",
              open_reach_mm, kEtaMm, open_reach_mm - kEtaMm, q_vertical / kDeg, vertical_axis_extension_mm,
              vertical_pad_extension_mm);
}

// A flat side meets a link as the collision hull's support along the side's normal. Tilted t
// (rad) in the finger's plane from the pad normal (-z) towards the tip (+x): mm.
double padSupportMm(const physics::TriangleMesh& mesh, double t) {
  double best = -1e300;
  for (const auto& v : mesh.vertices_m) best = std::max(best, (v[0] * std::sin(t) - v[2] * std::cos(t)) * 1e3);
  return best;
}

// The distal pad is the arcs models/barrett/README.md describes, as a flat side tilted from the
// heel's angle to 90 deg towards the tip meets it: the pad arc touching the pad surface at the
// pad middle only, then the tip's round; the hull lies inside them by under 0.2 mm.
TEST(HandModel, DistalPadIsTheDocumentedArc) {
  const BarrettGeometry g;
  const hand::HandBodyParameters body;
  const auto& mesh = *model().links[model().linkIndex("f1_distal_link")].collision;
  const double R = body.distal_pad_radius_mm, r = body.distal_tip_radius_mm;
  const Vec2 pad_centre(g.distal_mm, -g.pad_thickness_mm + R);
  const double a_tip = std::asin((body.distal_tip_length_mm - r) / (R - r));  // tangent, tip end as set
  const Vec2 tip_centre = pad_centre + (R - r) * Vec2(std::sin(a_tip), -std::cos(a_tip));
  double worst_mm = 0, outside_mm = 0;
  for (double t_deg = -body.distal_heel_deg; t_deg <= 90; t_deg += 0.25) {
    const double t = t_deg * kDeg;
    const Vec2 n(std::sin(t), -std::cos(t));
    const double arc_mm = t < a_tip ? pad_centre.dot(n) + R : tip_centre.dot(n) + r;
    const double inside_mm = arc_mm - padSupportMm(mesh, t);
    worst_mm = std::max(worst_mm, inside_mm);
    outside_mm = std::max(outside_mm, -inside_mm);
  }
  EXPECT_LT(worst_mm, 0.2);
  EXPECT_LT(outside_mm, 1e-4);  // an edge sticking out of the arcs
  EXPECT_NEAR(padSupportMm(mesh, 0), g.pad_thickness_mm, 1e-4);
  for (const auto& v : mesh.vertices_m)
    if (v[2] * 1e3 < -g.pad_thickness_mm + 1e-3) {
      EXPECT_NEAR(v[0] * 1e3, g.distal_mm, 1e-4);
    }
  std::printf("distal pad: hull at most %.3f mm inside the %.0f mm pad arc and %.1f mm tip round\n", worst_mm, R, r);
}

// The proximal pad is flat between the joint axes and its ends are half rounds about them.
TEST(HandModel, ProximalPadIsFlatWithRoundEnds) {
  const BarrettGeometry g;
  const auto& mesh = *model().links[model().linkIndex("f1_proximal_link")].collision;
  double worst_mm = 0, outside_mm = 0;
  for (double t_deg = -90; t_deg <= 90; t_deg += 0.25) {
    const double t = t_deg * kDeg;
    const double axis_x_mm = t < 0 ? 0 : g.proximal_mm;  // the end the side tilts towards
    const double inside_mm = axis_x_mm * std::sin(t) + g.pad_thickness_mm - padSupportMm(mesh, t);
    worst_mm = std::max(worst_mm, inside_mm);
    outside_mm = std::max(outside_mm, -inside_mm);
  }
  EXPECT_LT(worst_mm, 0.2);
  EXPECT_LT(outside_mm, 1e-4);
  double flat_from = 1e300, flat_to = -1e300;
  for (const auto& v : mesh.vertices_m)
    if (v[2] * 1e3 < -g.pad_thickness_mm + 1e-3) {
      flat_from = std::min(flat_from, v[0] * 1e3);
      flat_to = std::max(flat_to, v[0] * 1e3);
    }
  EXPECT_NEAR(flat_from, 0, 1e-4);
  EXPECT_NEAR(flat_to, g.proximal_mm, 1e-4);
}

// Gravity on, mount holding: the fingers close under their velocity motors to the joint
// limit, the distal joints follow their mimic relation, nothing goes non-finite.
TEST(HandModel, ClosesToTheLimitInAnEmptyWorld) {
  World w;
  w.world.setGravity(btVector3(0, 0, -9.81));
  const BarrettGeometry g;
  HandInstance hand(w.world, model(), g);
  const btVector3 centre(0.05, 0.02, 0.5);
  hand.placePalm(centre, 0.3, 45 * kDeg);
  hand.closeFingers(1.5, {2.0, 2.0, 4.0});
  const double dt = 0.002;
  double worst_mimic_deg = 0;
  for (int step = 0; step < 1000; ++step) {
    hand.preStep(dt);
    w.world.stepSimulation(dt, 0, dt);
    for (int f = 0; f < 3; ++f) {
      ASSERT_TRUE(std::isfinite(hand.proximalAngle(f)) && std::isfinite(hand.distalAngle(f))) << "step " << step;
      const double mimic = g.distal_offset_rad + g.distal_coupling * hand.proximalAngle(f);
      worst_mimic_deg = std::max(worst_mimic_deg, std::abs(hand.distalAngle(f) - mimic) / kDeg);
    }
  }
  EXPECT_LT(worst_mimic_deg, 2.0);
  for (int f = 0; f < 3; ++f) {
    SCOPED_TRACE(kFinger[f]);
    EXPECT_NEAR(hand.proximalAngle(f) / kDeg, 140.0, 0.5);
  }
  EXPECT_NEAR(hand.spreadAngle() / kDeg, 45.0, 0.5);
  EXPECT_LT((hand.palmCentre() - centre).length() * 1e3, 1.0);
  std::printf("proximal %.2f %.2f %.2f deg; worst distal mimic error %.3f deg; palm sag %.3f mm\n",
              hand.proximalAngle(0) / kDeg, hand.proximalAngle(1) / kDeg, hand.proximalAngle(2) / kDeg,
              worst_mimic_deg, (hand.palmCentre() - centre).length() * 1e3);

  // Opening again returns the fingers to 0.
  hand.openFingers();
  for (int step = 0; step < 1000; ++step) {
    hand.preStep(dt);
    w.world.stepSimulation(dt, 0, dt);
  }
  for (int f = 0; f < 3; ++f) EXPECT_NEAR(hand.proximalAngle(f) / kDeg, 0.0, 1.0);
}

// The TorqueSwitch (docs/design.md §Hand): with the proximal joints held at 50 deg (as a contact
// on the proximal link would), the distal links stop at their mimic angle; once they break away
// they close on by themselves to their joint limit while the proximal joints stay put. At the
// trial's solver iterations: at Bullet's default 10 the thumb (twice the torque) ran through its
// 50 deg block to 140 deg and its distal below its lower limit; from 20 on it behaves.
TEST(HandModel, DistalLinksCloseOnAfterTheBreakaway) {
  World w;
  w.world.getSolverInfo().m_numIterations = physics::PhysicsSettings{}.solver_iterations;
  const BarrettGeometry g;
  HandInstance hand(w.world, model(), g);
  hand.placePalm(btVector3(0, 0, 0.5), 0.0, 0.0);
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> blocks;
  for (const char* name : {"f1_proximal", "f2_proximal", "f3_proximal"}) {
    const int link = 4 + model().jointIndex(name);  // hand_model.hpp: the child of joint j is link 4 + j
    blocks.push_back(std::make_unique<btMultiBodyJointLimitConstraint>(hand.body(), link, 0.0, 50 * kDeg));
    w.world.addMultiBodyConstraint(blocks.back().get());
  }
  hand.closeFingers(1.5, {1.0, 1.0, 2.0});
  const double dt = 0.002;
  auto run = [&](int steps) {
    for (int step = 0; step < steps; ++step) {
      hand.preStep(dt);
      w.world.stepSimulation(dt, 0, dt);
    }
  };
  run(500);
  const double mimic = g.distal_offset_rad + g.distal_coupling * 50 * kDeg;
  for (int f = 0; f < 3; ++f) {
    EXPECT_NEAR(hand.proximalAngle(f) / kDeg, 50, 2) << kFinger[f];
    EXPECT_NEAR(hand.distalAngle(f), mimic, 1 * kDeg) << kFinger[f];
    EXPECT_FALSE(hand.brokenAway(f));
  }
  for (int f = 0; f < 3; ++f) {
    hand.breakAway(f);
    EXPECT_TRUE(hand.brokenAway(f));
  }
  run(1000);
  const double distal_upper = g.distal_offset_rad + g.distal_coupling * g.proximal_max_rad;
  for (int f = 0; f < 3; ++f) {
    EXPECT_NEAR(hand.proximalAngle(f) / kDeg, 50, 2) << kFinger[f];
    EXPECT_NEAR(hand.distalAngle(f) / kDeg, distal_upper / kDeg, 1.0) << kFinger[f];
  }
  for (auto& b : blocks) w.world.removeMultiBodyConstraint(b.get());
}

TEST(HandModel, BadDescriptionsAreInputErrors) {
  const fs::path tmp = makeTempDir();
  EXPECT_THROW(physics::loadHandModel((tmp / "missing.urdf").string()), InputError);
  const std::string broken = (tmp / "broken.urdf").string();
  std::ofstream(broken) << "<robot name=\"x\"><link name=\"a\">";
  EXPECT_THROW(physics::loadHandModel(broken), InputError);
  // The real description pointed at a mesh that is not there.
  std::string urdf = readFile(physics::defaultHandUrdf());
  const std::string dir = fs::path(physics::defaultHandUrdf()).parent_path().string() + "/";
  for (std::size_t at = urdf.find("\"meshes/"); at != std::string::npos; at = urdf.find("\"meshes/", at + dir.size()))
    urdf.insert(at + 1, dir);
  const std::string from = "meshes/distal.obj";
  urdf.replace(urdf.find(from), from.size(), "meshes/nowhere.obj");
  const std::string moved = (tmp / "moved.urdf").string();
  std::ofstream(moved) << urdf;
  try {
    physics::loadHandModel(moved);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), moved);
    EXPECT_NE(e.problem().find("nowhere.obj"), std::string::npos) << e.problem();
  }
  fs::remove_all(tmp);
}

// A description whose kinematics differ from the planner's hand is refused, not simulated.
TEST(HandModel, DisagreementWithTheCoreGeometryIsAnInputError) {
  World w;
  BarrettGeometry longer;
  longer.proximal_mm = 72;
  EXPECT_THROW(HandInstance(w.world, model(), longer), InputError);
  BarrettGeometry wider;
  wider.knuckle_offset_mm = 52;
  EXPECT_THROW(HandInstance(w.world, model(), wider), InputError);
  BarrettGeometry coupled;
  coupled.distal_coupling = 0.4;
  EXPECT_THROW(HandInstance(w.world, model(), coupled), InputError);
  EXPECT_NO_THROW(HandInstance(w.world, model(), BarrettGeometry{}));
}
