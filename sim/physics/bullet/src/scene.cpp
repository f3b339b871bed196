// The Bullet world of a trial (docs/design.md §Friction, docs/libraries.md §Bullet's solver):
// world, solver, table, friction law.
#include "gripsim/physics/bullet/scene.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <functional>
#include <mutex>
#include <vector>

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <LinearMath/btQuickprof.h>

#include "gripsim/physics/bullet/bullet_math.hpp"
#include "gripsim/physics/step_profile.hpp"

namespace gripsim::physics {
namespace {

// The scene stepping on this thread: Bullet's combine callbacks, process-wide and called with
// the two bodies only, read that scene's pair friction (campaigns step one scene per thread).
thread_local const Scene* t_stepping = nullptr;

// A pair without an assignment, or a contact made outside a scene's step.
PairFriction unassigned(const btCollisionObject& a, const btCollisionObject& b) {
  return {std::min(a.getFriction(), b.getFriction()), 0};
}

PairFriction steppingPairFriction(const btCollisionObject* a, const btCollisionObject* b) {
  return t_stepping ? t_stepping->pairFriction(*a, *b) : unassigned(*a, *b);
}
btScalar frictionRule(const btCollisionObject* a, const btCollisionObject* b) {
  return btScalar(steppingPairFriction(a, b).friction);
}
btScalar spinningRule(const btCollisionObject* a, const btCollisionObject* b) {
  return btScalar(steppingPairFriction(a, b).spinning_m);
}

void installFrictionRule() {
  static std::once_flag once;
  std::call_once(once, [] {
    gCalculateCombinedFrictionCallback = &frictionRule;
    gCalculateCombinedSpinningFrictionCallback = &spinningRule;
  });
}

// While alive, the scene is the one stepping on this thread.
class Stepping {
public:
  explicit Stepping(const Scene* s) : previous_(t_stepping) { t_stepping = s; }
  ~Stepping() { t_stepping = previous_; }
  Stepping(const Stepping&) = delete;
  Stepping& operator=(const Stepping&) = delete;

private:
  const Scene* previous_;
};

std::pair<const btCollisionObject*, const btCollisionObject*> pairKey(const btCollisionObject& a,
                                                                     const btCollisionObject& b) {
  return std::less<const btCollisionObject*>()(&a, &b) ? std::make_pair(&a, &b) : std::make_pair(&b, &a);
}

// The step profile (step_profile.hpp) from Bullet's own profile zones (BT_PROFILE, compiled
// into Debian's libBullet): each step's zones are timed on the stepping thread, and the
// outermost zone of each kind counts (zones nest, and a kind's inner zones are part of it).
enum class Kind { None, Collision, Constraints, Solver };
Kind zoneKind(const char* name) {
  if (std::strcmp(name, "performDiscreteCollisionDetection") == 0) return Kind::Collision;
  if (std::strstr(name, "solveGroupCacheFriendlySetup") || std::strstr(name, "convertContacts") ||
      std::strstr(name, "convertMultiBodyContact"))
    return Kind::Constraints;
  if (std::strstr(name, "solveGroupCacheFriendlyIterations") || std::strstr(name, "solveGroupCacheFriendlyFinish"))
    return Kind::Solver;
  return Kind::None;
}

struct ZoneClock {
  using Clock = std::chrono::steady_clock;
  struct Open {
    Kind kind;
    bool counted;  // the outermost open zone of its kind
    Clock::time_point t0;
  };
  std::vector<Open> open;
  std::array<int, 4> depth{};  // open zones per kind
  std::array<double, 4> seconds{};
};
thread_local ZoneClock t_zones;

void enterZone(const char* name) {
  const Kind k = zoneKind(name);
  const bool counted = k != Kind::None && t_zones.depth[static_cast<int>(k)]++ == 0;
  t_zones.open.push_back({k, counted, ZoneClock::Clock::now()});
}

void leaveZone() {
  if (t_zones.open.empty()) return;
  const ZoneClock::Open z = t_zones.open.back();
  t_zones.open.pop_back();
  if (z.kind == Kind::None) return;
  --t_zones.depth[static_cast<int>(z.kind)];
  if (z.counted)
    t_zones.seconds[static_cast<int>(z.kind)] +=
        std::chrono::duration<double>(ZoneClock::Clock::now() - z.t0).count();
}

}  // namespace

void enableBulletProfiling() {
  btSetCustomEnterProfileZoneFunc(&enterZone);
  btSetCustomLeaveProfileZoneFunc(&leaveZone);
}

void Scene::setPairFriction(const btCollisionObject& a, const btCollisionObject& b, const PairFriction& f) {
  pair_friction_[pairKey(a, b)] = f;
}

void Scene::setTableFriction(const btCollisionObject& o) { setPairFriction(*table_, o, {kTableFriction, 0}); }

PairFriction Scene::pairFriction(const btCollisionObject& a, const btCollisionObject& b) const {
  const auto it = pair_friction_.find(pairKey(a, b));
  return it != pair_friction_.end() ? it->second : unassigned(a, b);
}

Scene::Scene(const SceneSettings& settings) : settings_(settings) {
  installFrictionRule();
  config_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btMultiBodyConstraintSolver>();
  world_ = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(),
                                                      config_.get());
  world_->setGravity(btVector3(0, 0, btScalar(-settings_.gravity_mps2)));
  world_->getSolverInfo().m_numIterations = settings_.solver_iterations;
  // The contact solve (measured in results/fidelity/, why in docs/libraries.md §Bullet's solver):
  // - SOLVER_USE_ARTICULATED_WARMSTARTING: the multibody solver starts each step's contact
  //   and drive rows from the previous step's impulses (scaled by the factor); without it they
  //   restart from zero every step, and 50 iterations leave the force sharing between the
  //   fingers, which rigid contacts do not make unique, to chance.
  // - The implicit friction cone (SOLVER_DISABLE_IMPLICIT_CONE_FRICTION clear): the two
  //   friction directions are limited together, |f| <= mu N, and only in this mode does
  //   Bullet 3.24's multibody solver solve the spinning-friction rows (the pad's torsion);
  //   with the flag set they are built and ignored.
  world_->getSolverInfo().m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_SIMD | SOLVER_USE_2_FRICTION_DIRECTIONS |
                                         SOLVER_USE_ARTICULATED_WARMSTARTING;
  world_->getSolverInfo().m_articulatedWarmstartingFactor = btScalar(kArticulatedWarmstartingFactor);

  // Table: the slab of engine.hpp (a box's margin is inside it).
  table_shape_ = std::make_unique<btBoxShape>(
      btVector3(btScalar(kTableHalfSizeM[0]), btScalar(kTableHalfSizeM[1]), btScalar(kTableHalfSizeM[2])));
  btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, table_shape_.get());
  info.m_startWorldTransform = toBt(tableBoxFrame());
  table_ = std::make_unique<btRigidBody>(info);
  world_->addRigidBody(table_.get());
}

Scene::~Scene() {
  // Bodies the scene does not own must be gone before the world: remove whatever is left.
  for (int i = world_->getNumMultibodies() - 1; i >= 0; --i) {
    btMultiBody* mb = world_->getMultiBody(i);
    world_->removeMultiBody(mb);
  }
  for (int i = world_->getNumCollisionObjects() - 1; i >= 0; --i)
    world_->removeCollisionObject(world_->getCollisionObjectArray()[i]);
}

void Scene::addObject(ObjectBody& object) {
  setTableFriction(*object.body());
  world_->addRigidBody(object.body());
}
void Scene::removeObject(ObjectBody& object) { world_->removeRigidBody(object.body()); }
void Scene::addRigidBody(btRigidBody& body) { world_->addRigidBody(&body); }
void Scene::removeRigidBody(btRigidBody& body) { world_->removeRigidBody(&body); }

void Scene::setSolverIterations(int iterations) { world_->getSolverInfo().m_numIterations = iterations; }

void Scene::step() {
  const Stepping stepping(this);
  // maxSubSteps = 0: exactly one step of time_step_s, no interpolation (deterministic).
  if (!stepProfilingEnabled()) {
    world_->stepSimulation(btScalar(settings_.time_step_s), 0);
    ++steps_;
    return;
  }
  t_zones.seconds = {};
  const auto t0 = std::chrono::steady_clock::now();
  world_->stepSimulation(btScalar(settings_.time_step_s), 0);
  profile_.step_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++steps_;
  profile_.collision_s += t_zones.seconds[static_cast<int>(Kind::Collision)];
  profile_.constraints_s += t_zones.seconds[static_cast<int>(Kind::Constraints)];
  profile_.solver_s += t_zones.seconds[static_cast<int>(Kind::Solver)];
  ++profile_.steps;
  // The rows the solver was given: per contact point a normal row, two friction rows
  // (SOLVER_USE_2_FRICTION_DIRECTIONS) and a spinning row where that friction is on; the
  // multibody constraints' own rows (drives, ratchets, guides).
  for (int i = 0; i < dispatcher_->getNumManifolds(); ++i) {
    const btPersistentManifold* m = dispatcher_->getManifoldByIndexInternal(i);
    for (int c = 0; c < m->getNumContacts(); ++c) {
      ++profile_.contacts;
      profile_.rows += 3 + (m->getContactPoint(c).m_combinedSpinningFriction > 0 ? 1 : 0);
    }
  }
  for (int i = 0; i < world_->getNumMultiBodyConstraints(); ++i)
    profile_.rows += world_->getMultiBodyConstraint(i)->getNumRows();
}

}  // namespace gripsim::physics
