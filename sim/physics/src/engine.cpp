// The engine of a trial by its kind (engine.hpp).
#include "gripsim/physics/engine.hpp"

#include "gripsim/error.hpp"

namespace gripsim::physics {

std::unique_ptr<Engine> makeEngine(EngineKind kind, const EngineSetup& setup) {
  switch (kind) {
    case EngineKind::Bullet: return makeBulletEngine(setup);
    case EngineKind::Mujoco: break;
  }
  throw InputError("physics settings", std::string("engine ") + engineName(kind) + " is not in this build yet");
}

}  // namespace gripsim::physics
