// The grip's wrench space (docs/design.md §Wrench space): from a set of finger contacts on the
// object and the hand's joint axes, the largest in-plane load the grip can balance
// quasi-statically. Engine- neutral (trial.cpp fills it from Engine::handContacts() and
// Engine::linkTransforms()).
//
// For each of `directions` in-plane force directions at the object's centre of mass (angles
// 2 pi k / directions from plane_x towards plane_y), and for a torque about the plane's normal
// (plane_x x plane_y) in each sense, one linear programme (GLPK's simplex):
//   maximise s >= 0 subject to
//   - each contact force inside its friction cone, linearised by `cone_facets` generators on
//     the cone's surface, n + mu (cos phi t1 + sin phi t2) (an inscribed pyramid: conservative
//     by at most 1 - cos(pi / facets), 7.6 % at 8); with torsion_m > 0, a torsional moment
//     about the normal too, as the engines' soft pads have (an inscribed polytope of MuJoCo's
//     law, which Bullet's contains: grip_wrench.cpp's contactGenerators);
//   - full 3D force and torque balance of the object: the contact forces, its weight (mass
//     times gravity, at the centre of mass) and the load s d (or the torque s z) sum to zero;
//   - for each finger, the torque its contacts' forces put on its proximal joint (all of the
//     finger's contacts) and on its distal joint (the distal link's contacts), about the joint's
//     axis (the transpose of the finger's Jacobian), balanced by the joint's drive: a closing
//     torque from its push to its hold (WrenchJoint). A ratchet joint (a stalled motor with a
//     one-sided catch behind it) holds more than its push only when the load moves the object
//     into the finger, backdriving it onto the catch; under every other load it pushes. A
//     contact on another link of a finger (its knuckle) loads only the spread joint, which is
//     taken as rigid.
// A direction whose LP is unbounded (no drive bounds it: a contact on a rigid link) counts as
// infinite; the grip's figure is the smallest over the directions.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gripsim/physics/engine.hpp"
#include "gripsim/units.hpp"

namespace gripsim::physics {

struct WrenchContact {
  int finger = 0;                                   // 0 = F1, 1 = F2, 2 = F3
  FingerSegment segment = FingerSegment::Distal;    // which link of the finger it is on
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();  // world, m
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  // unit, the finger's push on the object (into it)
};

// A finger joint: a point on its axis, the axis (positive rotation closes the finger), and its
// drive's closing torque (N m). push_nm is what the drive applies of itself (a stalled
// torque-limited motor pushes its torque), within a factor push_tolerance either way (the
// engine's solver, the links' own weight); NaN: a position servo, which holds in either sense,
// its torque anywhere in [-hold_nm, hold_nm]. hold_nm (> 0) is the most it holds once
// backdriven. With ratchet set (a motor with a one-sided catch kept behind it, not yet on the
// catch), it holds more than its push only under a load that moves the object into the finger
// (the object's motion under the load against the finger's contacts' normals, their mean, more
// than sin 5 deg), which backdrives it onto the catch; under any other load it pushes.
struct WrenchJoint {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double hold_nm = 0;
  double push_nm = std::numeric_limits<double>::quiet_NaN();
  double push_tolerance = 1;
  bool ratchet = false;
  // The joint rests on its closing limit: the stop takes whatever the drive's push does not,
  // so the contacts may load it in the closing sense without bound and in the opening sense
  // up to the push, not at least the push (a finger closed onto its stop, as on an object
  // that has turned in the hand, presses the object with anything from nothing to its push).
  bool at_closing_stop = false;
};

struct GripWrenchInput {
  std::vector<WrenchContact> contacts;
  std::array<WrenchJoint, 3> proximal{}, distal{};  // per finger
  double mass_kg = 0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d gravity_mps2{0, 0, -9.81};
  double mu = 0.5;
  // The contacts' torsional friction coefficient (m): a moment about the normal up to torsion_m
  // times the normal force, as the engines' pads have (EngineSetup::pad_torsion_m); 0: none.
  double torsion_m = 0;
  // The grasp plane's axes (unit, orthogonal): the palm's x and y.
  Eigen::Vector3d plane_x = Eigen::Vector3d::UnitX(), plane_y = Eigen::Vector3d::UnitY();
  int directions = 16;
  int cone_facets = 8;
  // Simplex iterations per LP at most. These LPs take about 20; GLPK's primal simplex was seen
  // to cycle for minutes on a near-degenerate one (the built-in bridge, in a select
  // evaluation), so a bound keeps every trial finite. An LP that reaches it gives a NaN with
  // its note, as any failed LP does (deterministic, unlike a time limit).
  int iteration_limit = 1000;
};

struct GripWrench {
  // The smallest over the directions of the largest force at the centre of mass balanced (N);
  // NaN when no LP could be solved (see note).
  double force_n = kNaN;
  int weakest_direction = -1;        // its index (angle 2 pi k / directions from plane_x)
  double torque_nmm = kNaN;          // the weaker sense's largest torque about the plane's normal (N mm)
  std::vector<double> direction_force_n;  // per direction; +inf unbounded, NaN failed
  std::array<double, 2> torque_sense_nmm{kNaN, kNaN};  // +normal, -normal
  // Empty when every LP had an optimum; otherwise why the figures are NaN or partial:
  // "no contacts", "the contacts cannot balance the object's weight", "unbounded", a solver error.
  std::string note;
};

GripWrench gripWrench(const GripWrenchInput& in);

}  // namespace gripsim::physics
