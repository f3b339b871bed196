// The physics engine behind the trial protocol (docs/design.md §Engines): one world holding
// the table (top at z = 0), the extruded object and the Barrett hand on its x, y, z, yaw
// mount, built from the shared descriptions (HandModel from the URDF, ObjectModel from the
// contour's convex pieces). The protocol (trial.cpp) owns the phases, the schedule, the
// measures and the outcome; an engine only builds its scene and steps it. One adapter per
// engine: bullet/ (the default) and mujoco/.
//
// SI units (m, kg, s, N, rad). Poses and vectors are the physics' own (rigid.hpp); each adapter
// converts its engine's at its boundary.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "gripsim/barrett.hpp"
#include "gripsim/physics/physics_settings.hpp"
#include "gripsim/physics/rigid.hpp"
#include "gripsim/physics/step_profile.hpp"

namespace gripsim::physics {

struct HandModel;
struct ObjectModel;

// The scene's fixed physical facts, the same in every engine (docs/design.md
// §Friction): a hand contact takes the trial's mu exactly, at any mu; the table its own.
// Torsional friction (about the contact normal) is what a soft pad's contact patch resists:
// for a uniform pressure over a disk of radius a (PhysicsSettings::pad_patch_radius_mm), the
// largest torque is (2/3) mu a N.
constexpr double kTableFriction = 0.6;
constexpr double kGravityMps2 = 9.81;  // along -z
// The collision margin of every hull, the hand's links and the object's pieces, in every engine
// (Bullet adds it outside each hull; MuJoCo's contact pairs take the same): Bullet's default
// 0.04 m wrecks small parts (docs/libraries.md §Bullet collision margin).
constexpr double kCollisionMarginM = 0.001;
// The torsional coefficient (m) of a soft pad at friction coefficient mu: torque <= it times N.
constexpr double padTorsionM(double mu, double patch_radius_m) { return 2.0 / 3.0 * mu * patch_radius_m; }

// The finger links' contact compliance: the BH8's pads are rubber, and a rigid contact leaves
// the force sharing between three fingers on one object to the solver's penetration correction
// (pad forces of hundreds of newtons where the drives push tens). As a spring and damper in
// series with each finger contact: 12 N of grip sinks a pad about 0.4 mm, and the contact's
// own time constant (damping / stiffness, 1.7 ms) is below a 2 ms step, so it does not ring.
constexpr double kPadContactStiffnessNpm = 3e4;
constexpr double kPadContactDampingNspm = 50;

// While closing, a finger's distal joint follows its proximal one through the non-backdrivable
// drive, so it holds at most this many closing torques, what the proximal joint and its ratchet
// hold (a servo at the URDF effort squeezed objects caught between the two links with 170 N).
constexpr double kDistalHoldTorques = 2;

// The table: a static slab 2 m x 2 m (wider than any trial's scene) and 0.1 m thick, its top
// face the plane z = 0; Engine::tableTransform() is its centre. Half sizes, m.
constexpr double kTableHalfSizeM[3] = {1, 1, 0.05};
inline Transform tableBoxFrame() { return Transform(Rotation(), Vec3(0, 0, -Real(kTableHalfSizeM[2]))); }

// The hand's mount and drives (docs/design.md §Hand), the same figures in every engine; each
// engine makes them its own way (Bullet's joint motors, MuJoCo's controllers).
// The mount's x, y and z carriages below the palm's yaw joint: light, so that the mount adds
// little inertia to the hand and its servos move the palm rather than themselves.
constexpr double kCarriageMassKg = 0.05, kCarriageInertiaKgm2 = 1e-5;
// The mount stands in for a robot arm that never gives way: its servos' caps, per translation
// axis and about the vertical, are far above the weight of the hand and any object it grips.
constexpr double kMountForceN = 400, kMountTorqueNm = 40;
// The time constants the position servos reach their targets with: the mount's 10 ms, the
// finger joints' 5 ms (spread, distal, an open proximal one, MuJoCo's bounds, and the closing
// speed's taper at the upper limit). Several
// default steps long, so a servo is stable, and short beside the protocol's motions (a 0.12 s
// approach, a 0.4 s lift, a 3 Hz shake), so the palm and the fingers keep up with them.
constexpr double kMountTimeConstantS = 0.01;
constexpr double kJointTimeConstantS = 0.005;

// Everything an engine needs to build one trial's world.
struct EngineSetup {
  const HandModel* hand = nullptr;      // parsed URDF, shared and immutable
  BarrettGeometry geometry;             // the planner's hand, checked against the URDF
  const ObjectModel* object = nullptr;  // convex pieces and exact mass properties
  double mu = 0.5;                      // finger-object friction, exactly (no combine rule)
  double pad_torsion_m = 0;             // finger-object torsional friction coefficient (padTorsionM)
  double time_step_s = kDefaultTimeStepS;
  int solver_iterations = kDefaultSolverIterations;
  double gravity_mps2 = kGravityMps2;
};

// Which part of its finger a hand link is.
enum class FingerSegment { Other, Proximal, Distal };

// One contact point between a finger link and the object after the last step.
struct HandContact {
  int finger = 0;                              // 0 = F1, 1 = F2, 2 = F3
  FingerSegment segment = FingerSegment::Other;
  Vec3 point_world = Vec3::Zero();             // on the object, m
  Vec3 normal_force = Vec3::Zero();            // normal force on the object, N (pushes it away from the finger)
  double normal_n = 0;                         // its magnitude
};

class Engine {
public:
  virtual ~Engine() = default;

  // --- The world
  // Solver effort per step (iterations, where the engine has that knob): the protocol lowers
  // it while nothing touches the hand.
  virtual void setSolverIterations(int iterations) = 0;
  // One fixed time step; load_n (N) and load_nm (N m) act at the object's centre of mass
  // during this step only.
  virtual void step(const Vec3& load_n, const Vec3& load_nm) = 0;
  virtual long steps() const = 0;
  double timeS() const { return double(steps()) * timeStepS(); }
  virtual double timeStepS() const = 0;
  virtual Transform tableTransform() const = 0;  // the table's box frame (top at z = 0)
  // The steps' profile since the world was built (zero unless enableStepProfiling()).
  virtual StepProfile stepProfile() const = 0;

  // --- The object
  virtual Transform objectTransform() const = 0;     // body frame (centre of mass, principal axes) in the world
  virtual Transform objectContourFrame() const = 0;  // the contour's frame (z = 0 at its base) in the world
  virtual Vec3 objectLinearVelocity() const = 0;       // m/s
  virtual Vec3 objectAngularVelocity() const = 0;      // rad/s
  virtual void setObjectLinearVelocity(const Vec3& v) = 0;  // fault injection (tests only)

  // --- The hand
  // Puts the palm (centre m, yaw rad), the spread and the proximal joints (the distal ones by
  // their coupling) there at once, at rest, and makes it the mount's target. Before the first step.
  virtual void placePalm(const Vec3& centre_m, double yaw_rad, double spread_rad,
                         const std::array<double, 3>& proximal_rad) = 0;
  // The mount's target, with a feed-forward velocity (m/s) for moving targets.
  virtual void setPalmTarget(const Vec3& centre_m, double yaw_rad, const Vec3& velocity_mps) = 0;
  // Torque-limited velocity drives on the proximal joints (stall at contact), torque per
  // finger {F1, F2, F3} capped at the URDF effort; the distal joints follow the URDF coupling
  // with a servo that holds at most twice the closing torque.
  virtual void closeFingers(double velocity_radps, const std::array<double, 3>& torque_nm) = 0;
  // The BH8 TorqueSwitch: the finger's distal link leaves the coupling and closes on by itself
  // with the finger's closing torque at the coupled speed.
  virtual void breakAway(int finger) = 0;
  virtual bool brokenAway(int finger) const = 0;
  // Bounds on a proximal joint's travel beyond its URDF limits, held by a constraint that
  // pushes with at most max_torque_nm (infinity: rigid). The protocol's closing guides and the
  // ratchets of the non-backdrivable drive (trial.cpp). Takes effect from the next step.
  virtual void setProximalBounds(int finger, double lower_rad, double upper_rad, double max_torque_nm) = 0;

  virtual double proximalAngle(int finger) const = 0;  // rad
  virtual double distalAngle(int finger) const = 0;    // rad, the distal joint's own angle
  virtual Transform palmTransform() const = 0;         // the palm link's frame in the world
  virtual Transform distalTransform(int finger) const = 0;
  // Every hand link's frame in the world, palm first, names as in the URDF (for renderers).
  virtual std::vector<std::pair<std::string, Transform>> linkTransforms() const = 0;
  // The finger-object contacts after the last step.
  virtual std::vector<HandContact> handContacts() const = 0;
};

// The engine's world of one trial, bodies created in the order table, object, hand.
// Throws InputError(hand URDF, ...) when the hand description does not fit the geometry.
std::unique_ptr<Engine> makeEngine(EngineKind kind, const EngineSetup& setup);
std::unique_ptr<Engine> makeBulletEngine(const EngineSetup& setup);
std::unique_ptr<Engine> makeMujocoEngine(const EngineSetup& setup);

// One engine: what every front end, the store and the report know of it.
struct EngineEntry {
  EngineKind kind;
  const char* name;         // campaign files, --engine, the store's engine column, report columns
  const char* description;  // one line, for help texts
  std::unique_ptr<Engine> (*make)(const EngineSetup&);
};

// The registry of engines, one row each, in EngineKind's order: the order in which campaigns
// run them, the report lists them and pairs them (the first of a pair is the reference, a
// difference is the second minus the first). The first row is the default. engineName,
// parseEngine, engineChoices, engineHelp and makeEngine read it.
const std::vector<EngineEntry>& engineRegistry();
const EngineEntry& engineEntry(EngineKind kind);

}  // namespace gripsim::physics
