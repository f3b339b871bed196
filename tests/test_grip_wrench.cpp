// The grip's wrench space (grip_wrench.hpp) on hand-made contact sets with known answers.
#include "gripsim/physics/grip_wrench.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace gripsim::physics;

namespace {

using gripsim::kPi;
constexpr double kA = 0.03;       // contacts at x = +-30 mm
constexpr double kH = 0.05;       // joint axes 50 mm above them
constexpr double kMaxN = 10;      // each joint's hold over its lever: the largest normal force
constexpr double kMu = 0.5, kMass = 0.2, kG = 9.81;

// Two opposed contacts on the x axis through the centre of mass, each pushing towards it, each
// on its finger's proximal link, whose axis (along y) lies kH straight above the contact: the
// normal force loads it with kH N, the tangential forces not at all.
GripWrenchInput opposed(FingerSegment segment = FingerSegment::Proximal) {
  GripWrenchInput in;
  in.mu = kMu;
  in.mass_kg = kMass;
  in.gravity_mps2 = Eigen::Vector3d(0, 0, -kG);
  for (int k = 0; k < 2; ++k) {
    const int finger = k == 0 ? 0 : 2;
    const double x = k == 0 ? kA : -kA;
    in.contacts.push_back({finger, segment, Eigen::Vector3d(x, 0, 0), Eigen::Vector3d(-x / kA, 0, 0)});
    for (WrenchJoint* j : {&in.proximal[finger], &in.distal[finger]}) {
      j->origin_m = Eigen::Vector3d(x, 0, kH);
      j->axis = Eigen::Vector3d::UnitY();
      j->hold_nm = kMaxN * kH;
    }
  }
  return in;
}

// The 8-facet cone's section is an octagon with its vertices on the circle of radius mu N, one
// of them vertical: with a vertical friction w, the horizontal one reaches mu N - w tan(pi / 8).
double octagonReach(double mu_n, double w) { return mu_n - w * std::tan(kPi / 8); }

}  // namespace

// Along the tangent (y, direction 4 of 16) only friction resists: 2 mu N at the drive-bounded N,
// less what the weight's share (m g / 2 per contact) takes of each cone.
TEST(GripWrench, OpposedContactsTangentIsFrictionAtTheDriveBoundLessWeight) {
  const GripWrench w = gripWrench(opposed());
  ASSERT_TRUE(w.note.empty()) << w.note;
  ASSERT_EQ(w.direction_force_n.size(), 16u);
  const double tangent = 2 * octagonReach(kMu * kMaxN, kMass * kG / 2);
  EXPECT_NEAR(w.direction_force_n[4], tangent, 1e-6);
  EXPECT_NEAR(w.direction_force_n[12], tangent, 1e-6);
  // Along the normal (x): one finger at its drive's bound, the other pushing just enough for
  // its cone to carry half the weight (its vertical vertex: mu N = m g / 2).
  const double normal = kMaxN - kMass * kG / 2 / kMu;
  EXPECT_NEAR(w.direction_force_n[0], normal, 1e-6);
  EXPECT_NEAR(w.direction_force_n[8], normal, 1e-6);
  EXPECT_LE(w.force_n, std::min(normal, tangent) + 1e-9);
  EXPECT_GT(w.force_n, 0);
  // The torque about z: the two tangential frictions in opposite senses, lever kA each (N mm).
  EXPECT_NEAR(w.torque_nmm, 2 * kA * 1e3 * octagonReach(kMu * kMaxN, kMass * kG / 2), 1e-4);
  EXPECT_NEAR(w.torque_sense_nmm[0], w.torque_sense_nmm[1], 1e-6);
  // The grip is symmetric about both axes: so are the 16 directions' limits (GLPK's primal
  // simplex alone once stopped at 0 in the 135 and 315 deg directions).
  for (std::size_t k = 0; k < 16; ++k) {
    EXPECT_NEAR(w.direction_force_n[k], w.direction_force_n[(k + 8) % 16], 1e-6) << k;
    EXPECT_NEAR(w.direction_force_n[k], w.direction_force_n[(16 - k) % 16], 1e-6) << k;
  }
}

// Without weight the tangent limit is exactly 2 mu N; it scales with mu and with the holds.
TEST(GripWrench, TangentLimitScalesWithMuAndDriveHold) {
  GripWrenchInput in = opposed();
  in.mass_kg = 0;
  EXPECT_NEAR(gripWrench(in).direction_force_n[4], 2 * kMu * kMaxN, 1e-6);
  in.mu = 1.5;
  EXPECT_NEAR(gripWrench(in).direction_force_n[4], 2 * 1.5 * kMaxN, 1e-6);
  for (auto* j : {&in.proximal[0], &in.proximal[2]}) j->hold_nm *= 2;
  EXPECT_NEAR(gripWrench(in).direction_force_n[4], 2 * 1.5 * 2 * kMaxN, 1e-6);
  EXPECT_NEAR(gripWrench(in).direction_force_n[0], 2 * kMaxN, 1e-6);
}

// A contact on the distal link loads the distal joint too: the smaller hold bounds it.
TEST(GripWrench, DistalContactsAreBoundByTheDistalJoint) {
  GripWrenchInput in = opposed(FingerSegment::Distal);
  in.mass_kg = 0;
  for (int f : {0, 2}) in.distal[static_cast<std::size_t>(f)].hold_nm = 0.4 * kMaxN * kH;
  const GripWrench w = gripWrench(in);
  EXPECT_NEAR(w.direction_force_n[0], 0.4 * kMaxN, 1e-6);
  EXPECT_NEAR(w.direction_force_n[4], 2 * kMu * 0.4 * kMaxN, 1e-6);
}

// An oblique direction (45 deg) in the plane's own axes: the palm turned by 90 deg about z
// swaps what the tangent and normal directions are.
TEST(GripWrench, DirectionsFollowThePlaneAxes) {
  GripWrenchInput in = opposed();
  in.plane_x = Eigen::Vector3d::UnitY();
  in.plane_y = -Eigen::Vector3d::UnitX();
  const GripWrench w = gripWrench(in);
  EXPECT_NEAR(w.direction_force_n[0], 2 * octagonReach(kMu * kMaxN, kMass * kG / 2), 1e-6);
  EXPECT_NEAR(w.direction_force_n[4], kMaxN - kMass * kG / 2 / kMu, 1e-6);
}

// No friction: nothing carries the weight; the LP is infeasible and says so.
TEST(GripWrench, FrictionlessContactsCannotHoldTheWeight) {
  GripWrenchInput in = opposed();
  in.mu = 0;
  const GripWrench w = gripWrench(in);
  EXPECT_TRUE(std::isnan(w.force_n));
  EXPECT_TRUE(std::isnan(w.torque_nmm));
  EXPECT_NE(w.note.find("weight"), std::string::npos) << w.note;
}

// Two contacts on a line that misses the centre of mass by d: the weight's moment about that
// line (m g d) has only the pads' torsion about their normals to resist it. With both fingers
// at their drives' bound N, each contact must carry a = m g / (2 mu N) of its friction and
// b = m g d / (2 t N) of its torsion: MuJoCo's law (the ellipsoid) allows it when
// a^2 + b^2 <= 1, a law with the two bounded apart (Bullet's) when a <= 1 and b <= 1. Without
// torsion the LP cannot balance the weight; at a = 0.2, b = 0.5 it can; at a = 0.6, b = 0.9,
// which only the looser law allows, and with b > 1, which no law allows, it cannot.
TEST(GripWrench, PadTorsionBalancesTheWeightsMomentAboutTheContactLine) {
  GripWrenchInput in = opposed();
  const double d = 0.01;
  in.com_m = Eigen::Vector3d(0, d, 0);
  const GripWrench none = gripWrench(in);
  EXPECT_TRUE(std::isnan(none.force_n));
  EXPECT_NE(none.note.find("weight"), std::string::npos) << none.note;
  auto balanced = [&](double a, double b) {
    in.mass_kg = a * 2 * kMu * kMaxN / kG;
    in.torsion_m = in.mass_kg * kG * d / (2 * b * kMaxN);
    const GripWrench w = gripWrench(in);
    EXPECT_EQ(std::isnan(w.force_n), w.note.find("weight") != std::string::npos) << w.note;
    return !std::isnan(w.force_n);
  };
  EXPECT_TRUE(balanced(0.2, 0.5));
  EXPECT_FALSE(balanced(0.6, 0.9));
  EXPECT_FALSE(balanced(0.2, 1.05));
}

TEST(GripWrench, NoContactsIsNaNWithAReason) {
  GripWrenchInput in = opposed();
  in.contacts.clear();
  const GripWrench w = gripWrench(in);
  EXPECT_TRUE(std::isnan(w.force_n));
  EXPECT_EQ(w.note, "no contacts");
}

// Contacts on a link no drive bounds (a knuckle, the spread joint taken as rigid): unbounded.
TEST(GripWrench, RigidLinkContactsAreUnboundedAndSaySo) {
  const GripWrench w = gripWrench(opposed(FingerSegment::Other));
  EXPECT_TRUE(std::isnan(w.force_n));
  EXPECT_NE(w.note.find("unbounded"), std::string::npos) << w.note;
}

// An LP that needs more simplex iterations than the limit is a NaN with its reason, never an
// endless solve (GLPK's primal simplex can cycle on a near-degenerate problem).
TEST(GripWrench, AnLpStoppedAtItsIterationLimitIsNaNWithAReason) {
  GripWrenchInput in = opposed();
  in.iteration_limit = 1;
  const GripWrench w = gripWrench(in);
  EXPECT_TRUE(std::isnan(w.force_n));
  EXPECT_TRUE(std::isnan(w.torque_nmm));
  EXPECT_NE(w.note.find("iteration limit 1"), std::string::npos) << w.note;
  in.iteration_limit = GripWrenchInput{}.iteration_limit;
  EXPECT_TRUE(gripWrench(in).note.empty());
}

// A ratchet finger pushes its drive's torque and holds up to its hold only under a load that
// pushes the object into it. Two opposed proximal contacts, each finger's motor pushing P (N
// at the contact, lever kH) with a hold of 2 P, no weight: along +x the object moves into the
// finger at +x, which holds 2 P, while the one at -x still pushes P: the load is 2 P - P = P
// (the symmetric LP of the same holds, where a finger may push anything up to its hold: 2 P).
// Along y neither finger is pushed open: both push P, friction carries 2 mu P. A finger already
// on its catch (ratchet off) holds under any load.
TEST(GripWrench, ARatchetHoldsOnlyWhenTheLoadPushesIntoItsFinger) {
  constexpr double kP = 6;  // N
  GripWrenchInput in = opposed();
  in.mass_kg = 0;
  in.proximal[2].axis = -Eigen::Vector3d::UnitY();  // the finger at -x closes the other way
  const GripWrench symmetric = [&] {
    GripWrenchInput s = in;
    for (int f : {0, 2}) s.proximal[static_cast<std::size_t>(f)].hold_nm = 2 * kP * kH;
    return gripWrench(s);
  }();
  EXPECT_NEAR(symmetric.direction_force_n[0], 2 * kP, 1e-6);
  for (int f : {0, 2}) {
    WrenchJoint& j = in.proximal[static_cast<std::size_t>(f)];
    j.push_nm = kP * kH;
    j.hold_nm = 2 * kP * kH;
    j.ratchet = true;
  }
  GripWrench w = gripWrench(in);
  ASSERT_TRUE(w.note.empty()) << w.note;
  EXPECT_NEAR(w.direction_force_n[0], kP, 1e-6);
  EXPECT_NEAR(w.direction_force_n[8], kP, 1e-6);
  EXPECT_NEAR(w.direction_force_n[4], 2 * kMu * kP, 1e-6);
  // The push's tolerance: the trailing finger may push as little as P / 1.25, the others as
  // much as 1.25 P along the tangent.
  for (int f : {0, 2}) in.proximal[static_cast<std::size_t>(f)].push_tolerance = 1.25;
  w = gripWrench(in);
  EXPECT_NEAR(w.direction_force_n[0], 2 * kP - kP / 1.25, 1e-6);
  EXPECT_NEAR(w.direction_force_n[4], 2 * kMu * 1.25 * kP, 1e-6);
  // The finger at -x on its catch: a load along -x now meets its full hold.
  in.proximal[2].ratchet = false;
  w = gripWrench(in);
  EXPECT_NEAR(w.direction_force_n[8], 2 * kP - kP / 1.25, 1e-6);
  EXPECT_NEAR(w.direction_force_n[0], 2 * kP - kP / 1.25, 1e-6);
  EXPECT_NEAR(w.direction_force_n[4], 2 * kMu * 1.25 * kP, 1e-6);  // the x balance: both at most 1.25 P
}

// A finger that has closed onto its joint's stop (as on an object turned in the hand) presses
// with anything from nothing up to its push: the stop takes the rest. Two opposed fingers whose
// motors push P and 2P cannot balance each other off their stops (the one pushes at most
// 1.25 P, the other at least 2P / 1.25); with the stronger one on its stop they can.
TEST(GripWrench, AFingerOnItsClosingStopPressesAnythingUpToItsPush) {
  constexpr double kP = 6;  // N
  GripWrenchInput in = opposed();
  in.mass_kg = 0;
  in.proximal[2].axis = -Eigen::Vector3d::UnitY();  // the finger at -x closes the other way
  for (int f : {0, 2}) {
    WrenchJoint& j = in.proximal[static_cast<std::size_t>(f)];
    j.push_nm = (f == 0 ? 1 : 2) * kP * kH;
    j.hold_nm = 2 * j.push_nm;
    j.push_tolerance = 1.25;
    j.ratchet = true;
  }
  GripWrench w = gripWrench(in);
  EXPECT_TRUE(std::isnan(w.force_n));
  EXPECT_NE(w.note.find("cannot balance"), std::string::npos) << w.note;
  in.proximal[2].at_closing_stop = true;
  w = gripWrench(in);
  ASSERT_TRUE(w.note.empty()) << w.note;
  // Along the tangent: both fingers at the weaker one's most, 1.25 P.
  EXPECT_NEAR(w.direction_force_n[4], 2 * kMu * 1.25 * kP, 1e-6);
  // Into the weaker finger (+x): its ratchet holds 2P, the finger on its stop may press nothing.
  EXPECT_NEAR(w.direction_force_n[0], 2 * kP, 1e-6);
  // Into the finger on its stop (-x): the load opens it, off its stop, onto its ratchet's 4P
  // hold, less the other finger's push, at least P / 1.25.
  EXPECT_NEAR(w.direction_force_n[8], 4 * kP - kP / 1.25, 1e-6);
}
