// The extruded object (docs/design.md §Object) in Bullet: the compound built from the
// contour's convex pieces and exact mass properties (object_model.hpp).
#include "gripsim/physics/bullet/object_body.hpp"

#include <utility>

#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <LinearMath/btDefaultMotionState.h>

#include "gripsim/polygon.hpp"
#include "gripsim/units.hpp"

namespace gripsim::physics {

ObjectBody::ObjectBody(const ObjectModel& model) : model_(model) {
  const auto& mp = model_.mass;
  btTransform world_from_body;  // at rest on the table, contour frame = world frame
  world_from_body.setOrigin(btVector3(btScalar(mp.centre_mm.x() * kMmToM), btScalar(mp.centre_mm.y() * kMmToM),
                                      btScalar(mp.centre_mm.z() * kMmToM)));
  world_from_body.setBasis(btMatrix3x3(btQuaternion(btVector3(0, 0, 1), btScalar(mp.principal_angle_rad))));
  body_from_contour_ = world_from_body.inverse();

  compound_ = std::make_unique<btCompoundShape>(false, static_cast<int>(model_.pieces_mm.size()));
  // Hull margins lie outside the hull: the top and bottom faces are pulled in by the margin
  // so that the object stands exactly on z = 0; the sides keep the outline (+1 mm margin).
  const double m_mm = model_.margin_m / kMmToM;
  for (const auto& piece : model_.pieces_mm) {
    auto hull = std::make_unique<btConvexHullShape>();
    for (double z : {m_mm, model_.height_mm - m_mm})
      for (const auto& v : piece) {
        const btVector3 pc(btScalar(v.x() * kMmToM), btScalar(v.y() * kMmToM), btScalar(z * kMmToM));
        hull->addPoint(body_from_contour_ * pc, false);
      }
    hull->setMargin(btScalar(model_.margin_m));  // before recalcLocalAabb (inertia trap)
    hull->recalcLocalAabb();
    compound_->addChildShape(btTransform::getIdentity(), hull.get());
    pieces_.push_back(std::move(hull));
  }
  motion_ = std::make_unique<btDefaultMotionState>(world_from_body);
  const btVector3 inertia(btScalar(mp.principal_kgmm2.x() * 1e-6), btScalar(mp.principal_kgmm2.y() * 1e-6),
                          btScalar(mp.principal_kgmm2.z() * 1e-6));
  btRigidBody::btRigidBodyConstructionInfo info(btScalar(mp.mass_kg), motion_.get(), compound_.get(), inertia);
  info.m_restitution = 0;
  body_ = std::make_unique<btRigidBody>(info);
  body_->setActivationState(DISABLE_DEACTIVATION);
}

ObjectBody::~ObjectBody() = default;

btTransform ObjectBody::contourFrame() const { return body_->getWorldTransform() * body_from_contour_; }

}  // namespace gripsim::physics
