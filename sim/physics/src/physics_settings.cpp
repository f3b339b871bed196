// The physics settings' table of keys (physics_settings.hpp): ranges and validation.
#include "gripsim/physics/physics_settings.hpp"

#include <cmath>
#include <sstream>

namespace gripsim::physics {

const char* engineName(EngineKind e) { return e == EngineKind::Mujoco ? "mujoco" : "bullet"; }

std::optional<EngineKind> parseEngine(std::string_view name) {
  if (name == "bullet") return EngineKind::Bullet;
  if (name == "mujoco") return EngineKind::Mujoco;
  return std::nullopt;
}

bool ValueRange::contains(double v) const {
  return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
}

std::string ValueRange::text() const {
  std::ostringstream o;
  o << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
  return o.str();
}

const PhysicsField* findPhysicsField(std::string_view name) {
  for (const auto& f : physicsFields())
    if (name == f.name) return &f;
  return nullptr;
}

std::string PhysicsSettings::validate() const {
  for (const auto& f : physicsFields()) {
    if (!f.range) continue;
    double v = 0;
    if (const auto* d = std::get_if<double PhysicsSettings::*>(&f.member)) v = this->**d;
    else if (const auto* i = std::get_if<int PhysicsSettings::*>(&f.member)) v = this->**i;
    else continue;
    if (!f.range->contains(v)) return f.problem ? f.problem : std::string(f.name) + " must be in " + f.range->text();
  }
  return "";
}

}  // namespace gripsim::physics
