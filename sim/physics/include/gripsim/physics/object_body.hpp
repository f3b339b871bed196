// The object of a trial: the contour extruded to a prism standing on the table (DESIGN 5),
// as a Bullet rigid body made of convex pieces, with its exact mass properties.
#pragma once

#include <memory>
#include <vector>

#include <LinearMath/btTransform.h>

#include "gripsim/contour.hpp"
#include "gripsim/polygon.hpp"

class btCollisionShape;
class btCompoundShape;
class btConvexHullShape;
class btRigidBody;
class btDefaultMotionState;

namespace gripsim::physics {

// Immutable description of the object built once per contour (style note 3). The mass
// properties are those of the exact contour; the collision pieces follow it within
// outline_tolerance_mm.
struct ObjectModel {
  double height_mm = 0;
  PrismMassProperties mass;                 // at the mass it was built with
  std::vector<std::vector<Vec2>> pieces_mm; // convex pieces (collisionPieces), contour frame
  double outline_tolerance_mm = 0.25;       // collision outline vs contour; a quarter of the margin
  double margin_m = 0.001;                  // Bullet collision margin of every piece
};
ObjectModel makeObjectModel(const Contour& contour, double height_mm, double mass_kg);

// The object in one world: compound of convex hulls whose frame is the centre of mass with
// principal axes, standing on z = 0 at the contour's own xy position. Per-trial state.
class ObjectBody {
public:
  ObjectBody(const ObjectModel& model, double friction);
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
