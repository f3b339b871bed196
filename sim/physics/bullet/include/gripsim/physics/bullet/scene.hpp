// The Bullet world of one trial (docs/design.md §Friction): gravity, a table whose top is z = 0,
// the object on it, SI units inside (millimetres are converted once, at this boundary).
#pragma once

#include <memory>

#include "gripsim/physics/bullet/object_body.hpp"
#include "gripsim/physics/engine.hpp"

class btBroadphaseInterface;
class btCollisionDispatcher;
class btCollisionObject;
class btCollisionShape;
class btDefaultCollisionConfiguration;
class btMultiBodyConstraintSolver;
class btMultiBodyDynamicsWorld;
class btRigidBody;

namespace gripsim::physics {

// The share of the previous step's impulse a multibody contact or drive row starts from
// (Bullet's default; 1 over-shoots on contacts that are closing).
constexpr double kArticulatedWarmstartingFactor = 0.85;

struct SceneSettings {
  double time_step_s = kDefaultTimeStepS;
  int solver_iterations = kDefaultSolverIterations;
  double gravity_mps2 = kGravityMps2;
};

// Friction law of every scene (engine.hpp). Bullet multiplies the two bodies' coefficients by
// default; gripsim installs a combine rule instead: a contact with a hand link takes the other
// body's coefficient, exactly (any mu, no cap), and table contacts always use kTableFriction.
// Other pairs take the smaller coefficient. Hand contacts take the other body's spinning
// coefficient (padTorsionM); table contacts none.
// Installs the combine rules (idempotent, thread-safe; every Scene calls it).
void installFrictionRule();
// The coefficients the installed rules give a contact between a and b.
double combinedFriction(const btCollisionObject& a, const btCollisionObject& b);
double combinedSpinningFriction(const btCollisionObject& a, const btCollisionObject& b);
// Marks a collision object as using its own friction against everything (the table).
void setFixedFriction(btCollisionObject& o, double friction);
// Marks a collision object as a hand link: its contacts take the other body's coefficients.
void setHandLink(btCollisionObject& o);

class Scene {
public:
  explicit Scene(const SceneSettings& settings);
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  btMultiBodyDynamicsWorld& world() { return *world_; }
  const SceneSettings& settings() const { return settings_; }

  // Puts the object's body into the world (the scene does not own it).
  void addObject(ObjectBody& object);
  void removeObject(ObjectBody& object);
  void addRigidBody(btRigidBody& body);
  void removeRigidBody(btRigidBody& body);

  // Solver effort where it matters: few iterations while nothing touches the hand.
  void setSolverIterations(int iterations);
  // One fixed time step.
  void step();
  long steps() const { return steps_; }
  // Accumulated while step profiling is on (step_profile.hpp); zero otherwise.
  const StepProfile& profile() const { return profile_; }
  double timeS() const { return steps_ * settings_.time_step_s; }
  const btRigidBody& table() const { return *table_; }

private:
  SceneSettings settings_;
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btMultiBodyConstraintSolver> solver_;
  std::unique_ptr<btMultiBodyDynamicsWorld> world_;
  std::unique_ptr<btCollisionShape> table_shape_;
  std::unique_ptr<btRigidBody> table_;
  long steps_ = 0;
  StepProfile profile_;
};

}  // namespace gripsim::physics
