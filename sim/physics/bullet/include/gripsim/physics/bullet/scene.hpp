// The Bullet world of one trial (docs/design.md §Friction): gravity, a table whose top is z = 0,
// the object on it, SI units inside (millimetres are converted once, at this boundary).
#pragma once

#include <map>
#include <memory>
#include <utility>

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

// Friction law of every scene (engine.hpp), assigned per pair of bodies as MuJoCo's explicit
// contact pairs are (Bullet would multiply the two bodies' own coefficients): the object and a
// hand link take the trial's mu exactly (any mu, no cap) and the pad's torsion (padTorsionM);
// the table and a body touching it kTableFriction, no torsion (addObject and
// setTableFriction). A pair without an assignment takes the smaller of the two bodies' own
// coefficients, no torsion.
struct PairFriction {
  double friction = 0;
  double spinning_m = 0;  // torsional coefficient (m): torque about the normal <= it times N
};

class Scene {
public:
  explicit Scene(const SceneSettings& settings);
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  btMultiBodyDynamicsWorld& world() { return *world_; }
  const SceneSettings& settings() const { return settings_; }

  // Puts the object's body into the world (the scene does not own it); its contacts with the
  // table take the table's friction.
  void addObject(ObjectBody& object);
  void removeObject(ObjectBody& object);
  void addRigidBody(btRigidBody& body);
  void removeRigidBody(btRigidBody& body);

  // The friction of every contact between a and b (either order) made from the next step on.
  void setPairFriction(const btCollisionObject& a, const btCollisionObject& b, const PairFriction& f);
  // Contacts between o and the table take kTableFriction, no torsion.
  void setTableFriction(const btCollisionObject& o);
  // What a contact between a and b takes.
  PairFriction pairFriction(const btCollisionObject& a, const btCollisionObject& b) const;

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
  // Keyed by the pair's objects, the lower address first.
  std::map<std::pair<const btCollisionObject*, const btCollisionObject*>, PairFriction> pair_friction_;
  long steps_ = 0;
  StepProfile profile_;
};

}  // namespace gripsim::physics
