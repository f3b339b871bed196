// The object of a trial: the contour extruded to a prism standing on the table (DESIGN 5),
// as a Bullet rigid body made of convex pieces, with its exact mass properties.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <LinearMath/btTransform.h>

#include "gripsim/contour.hpp"

class btCollisionShape;
class btCompoundShape;
class btConvexHullShape;
class btRigidBody;
class btDefaultMotionState;

namespace gripsim::physics {

// Exact convex partition of a simple counter-clockwise polygon (mm): ear-clipping
// triangulation, then Hertel-Mehlhorn removal of every diagonal whose removal keeps both
// endpoints convex (at most four times the optimal piece count). Collinear vertices are
// dropped first. Each piece is counter-clockwise. Throws InputError("contour", ...) when the
// polygon cannot be triangulated (self-intersecting or degenerate).
std::vector<std::vector<Vec2>> convexPartition(const std::vector<Vec2>& ccw_polygon_mm);

// Signed area (mm^2) of a polygon, positive when counter-clockwise.
double polygonArea(const std::vector<Vec2>& polygon_mm);

// Douglas-Peucker simplification of a closed outline: every dropped vertex lies within
// tolerance_mm of the kept outline.
std::vector<Vec2> simplifyOutline(const std::vector<Vec2>& polygon_mm, double tolerance_mm);
// The convex pieces of the collision shape: the outline simplified within tolerance_mm
// (noisy silhouettes otherwise give a hundred slivers, and the solver pays for every piece on
// the table), then partitioned exactly; the unsimplified outline if simplifying breaks it.
std::vector<std::vector<Vec2>> collisionPieces(const std::vector<Vec2>& ccw_polygon_mm, double tolerance_mm);

// Mass properties of a polygon extruded from z = 0 to z = height_mm with uniform density.
struct PrismMassProperties {
  double mass_kg = 0;
  Eigen::Vector3d centre_mm{0, 0, 0};       // centre of mass in the contour frame
  Eigen::Matrix3d inertia_kgmm2;            // about the centre, contour axes
  double principal_angle_rad = 0;           // rotation about z from contour x to body x
  Eigen::Vector3d principal_kgmm2{0, 0, 0}; // moments about the body (principal) axes
};
PrismMassProperties prismMassProperties(const std::vector<Vec2>& polygon_mm, double height_mm,
                                        double mass_kg);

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
