// The object of a trial (object_model.hpp) as a Bullet rigid body made of convex pieces, with
// its exact mass properties.
#pragma once

#include <memory>
#include <vector>

#include <LinearMath/btTransform.h>

#include "gripsim/physics/object_model.hpp"

class btCollisionShape;
class btCompoundShape;
class btConvexHullShape;
class btRigidBody;
class btDefaultMotionState;

namespace gripsim::physics {

// The object in one world: compound of convex hulls whose frame is the centre of mass with
// principal axes, standing on z = 0 at the contour's own xy position. Per-trial state.
class ObjectBody {
public:
  // Its friction is each contact pair's (scene.hpp), not the body's.
  explicit ObjectBody(const ObjectModel& model);
  ~ObjectBody();
  ObjectBody(const ObjectBody&) = delete;
  ObjectBody& operator=(const ObjectBody&) = delete;

  btRigidBody* body() const { return body_.get(); }
  // Pose of the contour frame (the frame the contour and the configuration are written in,
  // z = 0 at the table) in the world, SI.
  btTransform contourFrame() const;
  // Transform from the contour frame to the body (centre-of-mass) frame, SI.
  const btTransform& bodyFromContour() const { return body_from_contour_; }
  const ObjectModel& model() const { return model_; }

private:
  ObjectModel model_;
  btTransform body_from_contour_;
  std::vector<std::unique_ptr<btConvexHullShape>> pieces_;
  std::unique_ptr<btCompoundShape> compound_;
  std::unique_ptr<btDefaultMotionState> motion_;
  std::unique_ptr<btRigidBody> body_;
};

}  // namespace gripsim::physics
