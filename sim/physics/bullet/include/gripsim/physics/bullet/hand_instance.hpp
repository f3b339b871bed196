// The Barrett hand as a Bullet multibody, built from the parsed description (hand_model.hpp).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <LinearMath/btTransform.h>

#include "gripsim/barrett.hpp"
#include "gripsim/physics/engine.hpp"
#include "gripsim/physics/hand_model.hpp"

class btCollisionObject;
class btMultiBody;
class btMultiBodyDynamicsWorld;

namespace gripsim::physics {

// One hand in one world, with the mount that moves the palm: world -> x, y, z prismatic ->
// yaw revolute -> palm (palm facing down, -z). Per-trial mutable state; thrown away after.
// Multibody links 0-2 are the mount carriages (no collider), link 3 the palm (model link 0),
// link 3 + i model link i. The hand's joints are found by name: f1_spread, f2_spread,
// f{1,2,3}_proximal, f{1,2,3}_distal (models/barrett/README.md).
class HandInstance {
public:
  // Throws InputError(model.urdf_path, ...) when the model lacks those joints or its knuckles,
  // link lengths or distal coupling disagree with `geometry` (the planner's hand).
  HandInstance(btMultiBodyDynamicsWorld& world, const HandModel& model, const BarrettGeometry& geometry);
  ~HandInstance();
  HandInstance(const HandInstance&) = delete;
  HandInstance& operator=(const HandInstance&) = delete;

  // Palm centre position (m, world) and yaw (rad, world angle of the palm's +x axis), reached
  // by the mount's position motors.
  void setPalmTarget(const btVector3& centre_m, double yaw_rad);
  // The same with a feed-forward velocity (m/s, world) for moving targets (lift, shake).
  void setPalmTarget(const btVector3& centre_m, double yaw_rad, const btVector3& velocity_mps);
  // Puts the palm, spread and fingers there at once, at rest, and makes it the target: call
  // before the first step (the instance starts with the palm centre at the world origin).
  // proximal_rad: the pre-shape each open finger holds until it closes (0: fully open).
  void placePalm(const btVector3& centre_m, double yaw_rad, double spread_rad,
                 const std::array<double, 3>& proximal_rad = {});
  void setSpreadTarget(double spread_rad);           // F1 and F2 together
  // Torque-limited velocity motors on the three proximal joints (stall at contact); the distal
  // joints follow their URDF mimic relation. torque_nm per finger: {F1, F2, F3}, each capped
  // at the proximal joint's URDF effort.
  void closeFingers(double velocity_radps, const std::array<double, 3>& torque_nm);
  // The BH8's TorqueSwitch breakaway: once a finger's proximal link is blocked, its distal link
  // leaves the mimic relation and closes on by itself, driven with the finger's closing torque
  // at the coupled speed, until contact or its joint limit.
  void breakAway(int finger);
  bool brokenAway(int finger) const;
  void openFingers();
  // Call once before every simulation step (updates the mimic targets).
  void preStep(double dt_s);

  btMultiBody* body() const;
  // The colliders of the palm and the fingers' links (the mount's touch nothing), palm first.
  std::vector<const btCollisionObject*> linkColliders() const;
  btVector3 palmCentre() const;                      // m, world
  btTransform palmTransform() const;                 // palm link frame in the world
  double proximalAngle(int finger) const;            // rad, finger 0 = F1, 1 = F2, 2 = F3
  double distalAngle(int finger) const;              // rad, the distal joint's own angle
  double spreadAngle() const;                        // rad, F1's spread joint
  btTransform distalTransform(int finger) const;     // the distal link's frame in the world
  // World transform of every link (palm first), names as in the model, for renderers.
  std::vector<std::pair<std::string, btTransform>> linkTransforms() const;
  // Finger (0..2) that multibody link index belongs to, or -1 (palm, mount).
  int fingerOfLink(int multibody_link) const;
  // Which part of its finger a multibody link is: the proximal or distal link, or another.
  FingerSegment segmentOfLink(int multibody_link) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gripsim::physics
