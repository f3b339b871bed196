// The engine of a trial by its kind (engine.hpp).
#include "gripsim/physics/engine.hpp"

namespace gripsim::physics {

std::unique_ptr<Engine> makeEngine(EngineKind kind, const EngineSetup& setup) {
  return kind == EngineKind::Mujoco ? makeMujocoEngine(setup) : makeBulletEngine(setup);
}

}  // namespace gripsim::physics
