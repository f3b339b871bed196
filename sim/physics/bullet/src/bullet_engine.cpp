// The Bullet engine behind the trial protocol (engine.hpp): the scene (table, friction law), the
// object as a compound of convex hulls and the hand as a Featherstone multibody on its mount.
#include <cmath>
#include <limits>
#include <memory>

#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include "gripsim/physics/bullet/bullet_math.hpp"
#include "gripsim/physics/bullet/hand_instance.hpp"
#include "gripsim/physics/bullet/object_body.hpp"
#include "gripsim/physics/bullet/scene.hpp"
#include "gripsim/physics/engine.hpp"

namespace gripsim::physics {
namespace {

// A contact point farther apart than this (m) is not a touch (Bullet keeps manifold points up
// to its contact breaking threshold).
constexpr double kTouchDistanceM = 0.002;

class BulletEngine final : public Engine {
public:
  explicit BulletEngine(const EngineSetup& s)
      : model_(*s.hand),
        joints_(findBarrettJoints(model_, s.geometry)),  // throws before any body is in a world
        scene_(std::make_unique<Scene>(SceneSettings{s.time_step_s, s.solver_iterations, s.gravity_mps2})),
        object_(std::make_unique<ObjectBody>(*s.object)) {
    scene_->addObject(*object_);
    hand_ = std::make_unique<HandInstance>(scene_->world(), model_, s.geometry);
    // The friction law (scene.hpp): each hand link against the object and against the table.
    for (const btCollisionObject* link : hand_->linkColliders()) {
      scene_->setPairFriction(*link, *object_->body(), {s.mu, s.pad_torsion_m});
      scene_->setTableFriction(*link);
    }
  }
  // Bodies leave the world before they, and then the world, are freed.
  ~BulletEngine() override {
    for (auto& g : guides_)
      if (g) scene_->world().removeMultiBodyConstraint(g.get()), g.reset();
    hand_.reset();
    scene_->removeObject(*object_);
    object_.reset();
    scene_.reset();
  }

  void setSolverIterations(int iterations) override { scene_->setSolverIterations(iterations); }

  void step(const Vec3& load_n, const Vec3& load_nm) override {
    hand_->preStep(scene_->settings().time_step_s);
    // Bullet clears applied loads after every step.
    if (const btVector3 f = toBt(load_n); !f.isZero()) object_->body()->applyCentralForce(f);
    if (const btVector3 t = toBt(load_nm); !t.isZero()) object_->body()->applyTorque(t);
    scene_->step();
  }
  long steps() const override { return scene_->steps(); }
  StepProfile stepProfile() const override { return scene_->profile(); }
  double timeStepS() const override { return scene_->settings().time_step_s; }
  Transform tableTransform() const override { return fromBt(scene_->table().getWorldTransform()); }

  Transform objectTransform() const override { return fromBt(object_->body()->getWorldTransform()); }
  Transform objectContourFrame() const override { return fromBt(object_->contourFrame()); }
  Vec3 objectLinearVelocity() const override { return fromBt(object_->body()->getLinearVelocity()); }
  Vec3 objectAngularVelocity() const override { return fromBt(object_->body()->getAngularVelocity()); }
  void setObjectLinearVelocity(const Vec3& v) override { object_->body()->setLinearVelocity(toBt(v)); }

  void placePalm(const Vec3& centre_m, double yaw_rad, double spread_rad,
                 const std::array<double, 3>& proximal_rad) override {
    hand_->placePalm(toBt(centre_m), yaw_rad, spread_rad, proximal_rad);
  }
  void setPalmTarget(const Vec3& centre_m, double yaw_rad, const Vec3& velocity_mps) override {
    hand_->setPalmTarget(toBt(centre_m), yaw_rad, toBt(velocity_mps));
  }
  void closeFingers(double velocity_radps, const std::array<double, 3>& torque_nm) override {
    hand_->closeFingers(velocity_radps, torque_nm);
  }
  void breakAway(int finger) override { hand_->breakAway(finger); }
  bool brokenAway(int finger) const override { return hand_->brokenAway(finger); }

  // A joint-limit constraint per proximal joint, created on first use; its impulse cap is the
  // torque times the step (Bullet's default, 100 N s, when rigid).
  void setProximalBounds(int finger, double lower_rad, double upper_rad, double max_torque_nm) override {
    auto& g = guides_.at(static_cast<std::size_t>(finger));
    if (!g) {
      // hand_instance.hpp: multibody link 3 + i is model link i, the child of joint i - 1.
      g = std::make_unique<btMultiBodyJointLimitConstraint>(hand_->body(), 4 + joints_.proximal[finger],
                                                            btScalar(lower_rad), btScalar(upper_rad));
      rigid_impulse_[finger] = g->getMaxAppliedImpulse();
      scene_->world().addMultiBodyConstraint(g.get());
    }
    g->setLowerBound(btScalar(lower_rad));
    g->setUpperBound(btScalar(upper_rad));
    g->setMaxAppliedImpulse(std::isfinite(max_torque_nm) ? btScalar(max_torque_nm * timeStepS())
                                                         : rigid_impulse_[finger]);
  }

  double proximalAngle(int finger) const override { return hand_->proximalAngle(finger); }
  double distalAngle(int finger) const override { return hand_->distalAngle(finger); }
  Transform palmTransform() const override { return fromBt(hand_->palmTransform()); }
  Transform distalTransform(int finger) const override { return fromBt(hand_->distalTransform(finger)); }
  std::vector<std::pair<std::string, Transform>> linkTransforms() const override {
    std::vector<std::pair<std::string, Transform>> out;
    for (const auto& [name, t] : hand_->linkTransforms()) out.emplace_back(name, fromBt(t));
    return out;
  }

  // Bullet's manifold points with a positive impulse; impulse / dt is the force (split impulse
  // is off on the multibody path, so it includes the penetration push-out: docs/libraries.md
  // §Bullet contact forces).
  std::vector<HandContact> handContacts() const override {
    std::vector<HandContact> out;
    auto* disp = static_cast<btCollisionDispatcher*>(scene_->world().getDispatcher());
    const btCollisionObject* obj = object_->body();
    const double dt = timeStepS();
    for (int i = 0; i < disp->getNumManifolds(); ++i) {
      const btPersistentManifold* m = disp->getManifoldByIndexInternal(i);
      const bool obj_is_a = m->getBody0() == obj;
      if (!obj_is_a && m->getBody1() != obj) continue;
      const auto* col = btMultiBodyLinkCollider::upcast(obj_is_a ? m->getBody1() : m->getBody0());
      if (!col || col->m_multiBody != hand_->body()) continue;
      const int finger = hand_->fingerOfLink(col->m_link);
      if (finger < 0) continue;
      for (int k = 0; k < m->getNumContacts(); ++k) {
        const btManifoldPoint& p = m->getContactPoint(k);
        if (p.getDistance() > btScalar(kTouchDistanceM) || p.getAppliedImpulse() <= 0) continue;
        // The normal points from B to A: the force on the object pushes it away from the finger.
        const double n = p.getAppliedImpulse() / dt;
        const btVector3 dir = obj_is_a ? p.m_normalWorldOnB : -p.m_normalWorldOnB;
        out.push_back({finger, hand_->segmentOfLink(col->m_link),
                       fromBt(obj_is_a ? p.getPositionWorldOnA() : p.getPositionWorldOnB()),
                       fromBt(dir * btScalar(n)), n});
      }
    }
    return out;
  }

private:
  const HandModel& model_;
  BarrettJoints joints_;
  std::unique_ptr<Scene> scene_;
  std::unique_ptr<ObjectBody> object_;
  std::unique_ptr<HandInstance> hand_;
  std::array<std::unique_ptr<btMultiBodyJointLimitConstraint>, 3> guides_;
  std::array<btScalar, 3> rigid_impulse_{};
};

}  // namespace

std::unique_ptr<Engine> makeBulletEngine(const EngineSetup& setup) { return std::make_unique<BulletEngine>(setup); }

}  // namespace gripsim::physics
