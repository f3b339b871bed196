// The Barrett hand as a Bullet multibody (docs/design.md §Hand): the parsed URDF
// (hand_model.hpp) built into a fixed-base btMultiBody behind a motorised x, y, z, yaw mount.
#include "gripsim/physics/bullet/hand_instance.hpp"

#include <algorithm>
#include <cmath>

#include <BulletCollision/BroadphaseCollision/btBroadphaseProxy.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include "gripsim/error.hpp"
#include "gripsim/physics/bullet/bullet_math.hpp"
#include "gripsim/physics/bullet/scene.hpp"

namespace gripsim::physics {
namespace {

// The mount's figures and the servos' time constants are every engine's (engine.hpp).
constexpr int kMountLinks = 3;  // x, y, z carriages; the palm is multibody link 3

btQuaternion rotationOf(const btMatrix3x3& m) {
  btQuaternion q;
  m.getRotation(q);
  return q;
}

}  // namespace

struct HandInstance::Impl {
  btMultiBodyDynamicsWorld& world;
  const HandModel& model;
  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;  // motors and limits
  std::vector<int> link_finger;                                       // per multibody link
  std::vector<FingerSegment> link_segment;                    // per multibody link

  std::array<btMultiBodyJointMotor*, 4> mount{};                       // x, y, z, yaw
  std::array<double, 4> mount_target{}, mount_velocity{};
  std::array<int, 2> spread_joint{};                                   // model joint indices
  std::array<int, 3> proximal_joint{}, distal_joint{};
  std::array<btMultiBodyJointMotor*, 2> spread_motor{};
  std::array<btMultiBodyJointMotor*, 3> proximal_motor{}, distal_motor{};
  double spread_target = 0;
  bool closing = false;
  double close_velocity = 0;
  std::array<double, 3> close_torque{};
  std::array<bool, 3> broken_away{};
  std::array<double, 3> open_rad{};  // proximal angle an open finger holds (placePalm's pre-shape)

  Impl(btMultiBodyDynamicsWorld& w, const HandModel& m) : world(w), model(m) {}
  // Building the instance, in this order.
  void buildBody();
  void addLinkColliders();
  void addCarriageColliders();
  void addMotorsAndLimits();
  static int mbLinkOfModelLink(int i) { return kMountLinks + i; }
  static int mbLinkOfJoint(int j) { return kMountLinks + j + 1; }
  const HandModel::Joint& joint(int j) const { return model.joints[j]; }
  // q the joint should have given its mimic source (the URDF relation).
  double mimicTarget(int j) const {
    const auto& jt = joint(j);
    const int src = model.jointIndex(jt.mimic_of);
    return jt.mimic_multiplier * body->getJointPos(mbLinkOfJoint(src)) + jt.mimic_offset_rad;
  }
  btMultiBodyJointMotor* addMotor(int mb_link) {
    auto motor = std::make_unique<btMultiBodyJointMotor>(body.get(), mb_link, 0, 0.0, 0.0);
    btMultiBodyJointMotor* raw = motor.get();
    world.addMultiBodyConstraint(raw);
    constraints.push_back(std::move(motor));
    return raw;
  }
  void refreshTransforms() {
    btAlignedObjectArray<btQuaternion> rot;
    btAlignedObjectArray<btVector3> pos;
    body->forwardKinematics(rot, pos);
    body->updateCollisionObjectWorldTransforms(rot, pos);
  }
  // Link frame (URDF) of model link i in the world.
  btTransform modelLinkWorld(int i) const {
    const int mb = mbLinkOfModelLink(i);
    const btTransform com(body->localFrameToWorld(mb, btMatrix3x3::getIdentity()),
                          body->localPosToWorld(mb, btVector3(0, 0, 0)));
    return com * toBt(model.links[i].inertial_origin).inverse();
  }
};

// The mount's x, y, z carriages, then the palm on the yaw joint, then the URDF tree, in the world.
void HandInstance::Impl::buildBody() {
  const int n_links = kMountLinks + static_cast<int>(model.links.size());
  body = std::make_unique<btMultiBody>(n_links, 0.0, btVector3(0, 0, 0), true, false);
  btMultiBody& mb = *body;
  const btVector3 carriage_inertia(kCarriageInertiaKgm2, kCarriageInertiaKgm2, kCarriageInertiaKgm2);
  const btVector3 zero(0, 0, 0);
  const btQuaternion identity = btQuaternion::getIdentity();
  mb.setupPrismatic(0, kCarriageMassKg, carriage_inertia, -1, identity, btVector3(1, 0, 0), zero, zero, true);
  mb.setupPrismatic(1, kCarriageMassKg, carriage_inertia, 0, identity, btVector3(0, 1, 0), zero, zero, true);
  mb.setupPrismatic(2, kCarriageMassKg, carriage_inertia, 1, identity, btVector3(0, 0, 1), zero, zero, true);

  // Bullet's link frames are centre-of-mass frames along the principal axes; a link's joint
  // axis, pivot offsets and zero rotation are re-expressed from the URDF link frames.
  auto inertiaOf = [&](int i) {
    const auto& I = model.links[i].inertia_diag_kgm2;
    return btVector3(I[0], I[1], I[2]);
  };
  {
    const btTransform Ip = toBt(model.links[0].inertial_origin);
    const btMatrix3x3 Rt = Ip.getBasis().transpose();
    mb.setupRevolute(3, model.links[0].mass_kg, inertiaOf(0), 2, rotationOf(Ip.getBasis()).inverse(),
                     Rt * btVector3(0, 0, 1), zero, Rt * Ip.getOrigin(), true);
  }
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    const HandModel::Joint& jt = model.joints[j];
    const int child = static_cast<int>(j) + 1;
    const int parent = model.linkIndex(jt.parent);
    const btTransform Ip = toBt(model.links[parent].inertial_origin);
    const btTransform Ic = toBt(model.links[child].inertial_origin);
    const btTransform origin = toBt(jt.origin);
    const btMatrix3x3 zero_rot = Ip.getBasis().transpose() * origin.getBasis() * Ic.getBasis();
    const btQuaternion rot_parent_to_this = rotationOf(zero_rot).inverse();
    const btVector3 parent_com_to_pivot = Ip.inverse() * origin.getOrigin();
    const btVector3 pivot_to_com = Ic.getBasis().transpose() * Ic.getOrigin();
    const btVector3 axis = Ic.getBasis().transpose() * toBt(jt.axis);
    const int i = mbLinkOfModelLink(child), p = mbLinkOfModelLink(parent);
    const double m = model.links[child].mass_kg;
    switch (jt.type) {
      case HandModel::Joint::Type::Revolute:
      case HandModel::Joint::Type::Continuous:
        mb.setupRevolute(i, m, inertiaOf(child), p, rot_parent_to_this, axis, parent_com_to_pivot, pivot_to_com, true);
        break;
      case HandModel::Joint::Type::Prismatic:
        mb.setupPrismatic(i, m, inertiaOf(child), p, rot_parent_to_this, axis, parent_com_to_pivot, pivot_to_com, true);
        break;
      case HandModel::Joint::Type::Fixed:
        mb.setupFixed(i, m, inertiaOf(child), p, rot_parent_to_this, parent_com_to_pivot, pivot_to_com);
        break;
    }
  }
  mb.finalizeMultiDof();
  mb.setBaseWorldTransform(btTransform::getIdentity());
  mb.setHasSelfCollision(false);  // fingers never touch the palm or each other in a planar grip
  world.addMultiBody(&mb);
}

// One convex hull per link, its vertices moved into the link's centre-of-mass frame, and which
// finger each multibody link belongs to (name prefix f1_, f2_, f3_) for the trial's contacts.
void HandInstance::Impl::addLinkColliders() {
  btMultiBody& mb = *body;
  link_finger.assign(mb.getNumLinks(), -1);
  link_segment.assign(mb.getNumLinks(), FingerSegment::Other);
  for (std::size_t i = 1; i < model.links.size(); ++i) {
    link_finger[mbLinkOfModelLink(static_cast<int>(i))] = fingerOfLinkName(model.links[i].name);
  }
  for (int f = 0; f < 3; ++f) {
    link_segment[mbLinkOfJoint(proximal_joint[f])] = FingerSegment::Proximal;
    link_segment[mbLinkOfJoint(distal_joint[f])] = FingerSegment::Distal;
  }
  for (std::size_t i = 0; i < model.links.size(); ++i) {
    const HandModel::Link& link = model.links[i];
    if (!link.collision) continue;
    const btTransform com_from_mesh = toBt(link.inertial_origin).inverse() * toBt(link.collision_origin);
    auto shape = std::make_unique<btConvexHullShape>();
    for (const auto& v : link.collision->vertices_m)
      shape->addPoint(com_from_mesh * btVector3(v[0], v[1], v[2]), false);
    shape->setMargin(kCollisionMarginM);
    shape->recalcLocalAabb();  // after setMargin (docs/libraries.md §Bullet inertia)
    const int mb_link = mbLinkOfModelLink(static_cast<int>(i));
    auto col = std::make_unique<btMultiBodyLinkCollider>(&mb, mb_link);
    col->setCollisionShape(shape.get());
    col->setRestitution(0.0);
    col->setContactStiffnessAndDamping(btScalar(kPadContactStiffnessNpm), btScalar(kPadContactDampingNspm));
    col->setActivationState(DISABLE_DEACTIVATION);
    world.addCollisionObject(col.get(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
    mb.getLink(mb_link).m_collider = col.get();
    shapes.push_back(std::move(shape));
    colliders.push_back(std::move(col));
  }
}

// The carriages get colliders that touch nothing (filter group and mask 0): Bullet solves a
// multibody constraint only inside the simulation island of its link's collider, and drops
// the motors of a link that has none.
void HandInstance::Impl::addCarriageColliders() {
  btMultiBody& mb = *body;
  auto dot = std::make_unique<btSphereShape>(kCollisionMarginM);
  for (int k = 0; k < kMountLinks; ++k) {
    auto col = std::make_unique<btMultiBodyLinkCollider>(&mb, k);
    col->setCollisionShape(dot.get());
    col->setCollisionFlags(col->getCollisionFlags() | btCollisionObject::CF_NO_CONTACT_RESPONSE);
    col->setActivationState(DISABLE_DEACTIVATION);
    world.addCollisionObject(col.get(), 0, 0);
    mb.getLink(k).m_collider = col.get();
    colliders.push_back(std::move(col));
  }
  shapes.push_back(std::move(dot));
}

// Mount position servos, spread and distal position servos, proximal velocity motors, and the
// URDF joint limits.
void HandInstance::Impl::addMotorsAndLimits() {
  for (int k = 0; k < 4; ++k) mount[k] = addMotor(k);
  for (int f = 0; f < 2; ++f) spread_motor[f] = addMotor(mbLinkOfJoint(spread_joint[f]));
  for (int f = 0; f < 3; ++f) {
    proximal_motor[f] = addMotor(mbLinkOfJoint(proximal_joint[f]));
    distal_motor[f] = addMotor(mbLinkOfJoint(distal_joint[f]));
  }
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    const auto& jt = model.joints[j];
    if (jt.type != HandModel::Joint::Type::Revolute && jt.type != HandModel::Joint::Type::Prismatic) continue;
    auto limit = std::make_unique<btMultiBodyJointLimitConstraint>(body.get(), mbLinkOfJoint(static_cast<int>(j)),
                                                                   jt.lower_rad, jt.upper_rad);
    world.addMultiBodyConstraint(limit.get());
    constraints.push_back(std::move(limit));
  }
}

HandInstance::HandInstance(btMultiBodyDynamicsWorld& world, const HandModel& model, const BarrettGeometry& geometry)
    : impl_(std::make_unique<Impl>(world, model)) {
  Impl& d = *impl_;
  const BarrettJoints joints = findBarrettJoints(model, geometry);
  d.spread_joint = joints.spread;
  d.proximal_joint = joints.proximal;
  d.distal_joint = joints.distal;
  d.buildBody();
  d.addLinkColliders();
  d.addCarriageColliders();
  d.addMotorsAndLimits();
  placePalm(btVector3(0, 0, 0), 0.0, 0.0);
}

// Impl's members then free constraints, colliders, shapes and the body, in that order.
HandInstance::~HandInstance() {
  Impl& d = *impl_;
  for (auto& c : d.constraints) d.world.removeMultiBodyConstraint(c.get());
  for (auto& c : d.colliders) d.world.removeCollisionObject(c.get());
  d.world.removeMultiBody(d.body.get());
}

void HandInstance::setPalmTarget(const btVector3& centre_m, double yaw_rad) {
  setPalmTarget(centre_m, yaw_rad, btVector3(0, 0, 0));
}

void HandInstance::setPalmTarget(const btVector3& centre_m, double yaw_rad, const btVector3& velocity_mps) {
  Impl& d = *impl_;
  d.mount_target = {centre_m.x(), centre_m.y(), centre_m.z(), yaw_rad};
  d.mount_velocity = {velocity_mps.x(), velocity_mps.y(), velocity_mps.z(), 0.0};
}

void HandInstance::placePalm(const btVector3& centre_m, double yaw_rad, double spread_rad,
                             const std::array<double, 3>& proximal_rad) {
  Impl& d = *impl_;
  btMultiBody& mb = *d.body;
  setPalmTarget(centre_m, yaw_rad);
  for (int k = 0; k < 4; ++k) {
    mb.setJointPos(k, d.mount_target[k]);
    mb.setJointVel(k, 0);
  }
  d.spread_target = spread_rad;
  for (int i = kMountLinks; i < mb.getNumLinks(); ++i)
    if (mb.getLink(i).m_dofCount == 1) mb.setJointVel(i, 0);
  for (int f = 0; f < 2; ++f) {
    const int j = d.spread_joint[f];
    const auto& jt = d.joint(j);
    mb.setJointPos(Impl::mbLinkOfJoint(j), jt.mimic_of.empty() ? spread_rad
                                                                 : jt.mimic_multiplier * spread_rad + jt.mimic_offset_rad);
  }
  for (int f = 0; f < 3; ++f) {
    const auto& prox = d.joint(d.proximal_joint[f]);
    d.open_rad[f] = std::clamp(proximal_rad[f], prox.lower_rad, prox.upper_rad);
    mb.setJointPos(Impl::mbLinkOfJoint(d.proximal_joint[f]), d.open_rad[f]);
  }
  for (int f = 0; f < 3; ++f) mb.setJointPos(Impl::mbLinkOfJoint(d.distal_joint[f]), d.mimicTarget(d.distal_joint[f]));
  d.closing = false;
  d.broken_away = {};
  d.refreshTransforms();
}

void HandInstance::setSpreadTarget(double spread_rad) { impl_->spread_target = spread_rad; }

void HandInstance::closeFingers(double velocity_radps, const std::array<double, 3>& torque_nm) {
  Impl& d = *impl_;
  d.closing = true;
  d.close_velocity = velocity_radps;
  for (int f = 0; f < 3; ++f)
    d.close_torque[f] = std::clamp(torque_nm[f], 0.0, d.joint(d.proximal_joint[f]).effort_nm);
}

void HandInstance::openFingers() {
  impl_->closing = false;
  impl_->broken_away = {};
}

void HandInstance::breakAway(int finger) { impl_->broken_away.at(finger) = impl_->closing; }

bool HandInstance::brokenAway(int finger) const { return impl_->broken_away.at(finger); }

void HandInstance::preStep(double dt_s) {
  Impl& d = *impl_;
  btMultiBody& mb = *d.body;
  const double kp_mount = std::min(1.0, dt_s / kMountTimeConstantS);
  const double kp_joint = std::min(1.0, dt_s / kJointTimeConstantS);
  for (int k = 0; k < 4; ++k) {
    d.mount[k]->setPositionTarget(d.mount_target[k], kp_mount);
    d.mount[k]->setVelocityTarget(d.mount_velocity[k], 1.0);
    d.mount[k]->setMaxAppliedImpulse((k < 3 ? kMountForceN : kMountTorqueNm) * dt_s);
  }
  for (int f = 0; f < 2; ++f) {
    const auto& jt = d.joint(d.spread_joint[f]);
    const double target = jt.mimic_of.empty() ? d.spread_target : jt.mimic_multiplier * d.spread_target + jt.mimic_offset_rad;
    d.spread_motor[f]->setPositionTarget(target, kp_joint);
    d.spread_motor[f]->setVelocityTarget(0.0, 1.0);
    d.spread_motor[f]->setMaxAppliedImpulse(jt.effort_nm * dt_s);
  }
  for (int f = 0; f < 3; ++f) {
    const auto& prox = d.joint(d.proximal_joint[f]);
    btMultiBodyJointMotor* motor = d.proximal_motor[f];
    if (d.closing) {
      // Torque-limited velocity motor: stalls at contact like the real hand's (docs/libraries.md
      // §Bullet drives). The commanded speed tapers to zero at the upper limit (the real hand's
      // motor stops there) instead of pressing the soft limit constraint, which then gives about
      // 1 deg.
      const double q = mb.getJointPos(Impl::mbLinkOfJoint(d.proximal_joint[f]));
      const double speed = std::min(d.close_velocity, std::max(0.0, prox.upper_rad - q) / kJointTimeConstantS);
      motor->setPositionTarget(0.0, 0.0);
      motor->setVelocityTarget(speed, 1.0);
      motor->setMaxAppliedImpulse(d.close_torque[f] * dt_s);
    } else {
      motor->setPositionTarget(d.open_rad[f], kp_joint);
      motor->setVelocityTarget(0.0, 1.0);
      motor->setMaxAppliedImpulse(prox.effort_nm * dt_s);
    }
    const int dj = d.distal_joint[f];
    const auto& dist = d.joint(dj);
    if (d.broken_away[f]) {
      // After the breakaway: a torque-limited velocity motor, tapering at the upper limit as
      // the proximal one does.
      const double q = mb.getJointPos(Impl::mbLinkOfJoint(dj));
      const double v = dist.mimic_multiplier * d.close_velocity;
      d.distal_motor[f]->setPositionTarget(0.0, 0.0);
      d.distal_motor[f]->setVelocityTarget(std::min(v, std::max(0.0, dist.upper_rad - q) / kJointTimeConstantS), 1.0);
      d.distal_motor[f]->setMaxAppliedImpulse(std::min(d.close_torque[f], dist.effort_nm) * dt_s);
      continue;
    }
    // Distal slaved to the proximal through its mimic relation, position plus feed-forward,
    // holding at most kDistalHoldTorques closing torques while closing (engine.hpp).
    const double prox_vel = mb.getJointVel(Impl::mbLinkOfJoint(d.proximal_joint[f]));
    const double hold_nm = d.closing ? std::min(kDistalHoldTorques * d.close_torque[f], dist.effort_nm) : dist.effort_nm;
    d.distal_motor[f]->setPositionTarget(d.mimicTarget(dj), kp_joint);
    d.distal_motor[f]->setVelocityTarget(dist.mimic_multiplier * prox_vel, 1.0);
    d.distal_motor[f]->setMaxAppliedImpulse(hold_nm * dt_s);
  }
}

btMultiBody* HandInstance::body() const { return impl_->body.get(); }

std::vector<const btCollisionObject*> HandInstance::linkColliders() const {
  std::vector<const btCollisionObject*> out;
  for (int l = kMountLinks; l < impl_->body->getNumLinks(); ++l)
    if (const btCollisionObject* c = impl_->body->getLink(l).m_collider) out.push_back(c);
  return out;
}

btTransform HandInstance::palmTransform() const { return impl_->modelLinkWorld(0); }

btVector3 HandInstance::palmCentre() const { return palmTransform().getOrigin(); }

double HandInstance::proximalAngle(int finger) const {
  return impl_->body->getJointPos(Impl::mbLinkOfJoint(impl_->proximal_joint.at(finger)));
}

double HandInstance::distalAngle(int finger) const {
  return impl_->body->getJointPos(Impl::mbLinkOfJoint(impl_->distal_joint.at(finger)));
}

// hand_model.hpp: joints[i] has child links[i + 1].
btTransform HandInstance::distalTransform(int finger) const { return impl_->modelLinkWorld(impl_->distal_joint.at(finger) + 1); }

double HandInstance::spreadAngle() const {
  return impl_->body->getJointPos(Impl::mbLinkOfJoint(impl_->spread_joint[0]));
}

std::vector<std::pair<std::string, btTransform>> HandInstance::linkTransforms() const {
  std::vector<std::pair<std::string, btTransform>> out;
  for (std::size_t i = 0; i < impl_->model.links.size(); ++i)
    out.emplace_back(impl_->model.links[i].name, impl_->modelLinkWorld(static_cast<int>(i)));
  return out;
}

FingerSegment HandInstance::segmentOfLink(int multibody_link) const {
  if (multibody_link < 0 || multibody_link >= static_cast<int>(impl_->link_segment.size())) return FingerSegment::Other;
  return impl_->link_segment[static_cast<std::size_t>(multibody_link)];
}

int HandInstance::fingerOfLink(int multibody_link) const {
  if (multibody_link < 0 || multibody_link >= static_cast<int>(impl_->link_finger.size())) return -1;
  return impl_->link_finger[multibody_link];
}

}  // namespace gripsim::physics
