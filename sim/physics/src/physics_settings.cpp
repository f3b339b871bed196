// The physics settings' table of keys (physics_settings.hpp): ranges and validation.
#include "gripsim/physics/physics_settings.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace gripsim::physics {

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

std::string setFieldFromText(PhysicsSettings& p, const PhysicsField& f, std::string_view text) {
  const std::string t(text);
  if (const auto* d = std::get_if<double PhysicsSettings::*>(&f.member)) {
    char* end = nullptr;
    const double x = std::strtod(t.c_str(), &end);
    if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(x)) return "expected a number";
    p.*(*d) = x;
  } else if (const auto* i = std::get_if<int PhysicsSettings::*>(&f.member)) {
    int x = 0;
    const auto [at, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
    if (t.empty() || ec != std::errc() || at != t.data() + t.size()) return "expected an integer";
    p.*(*i) = x;
  } else if (const auto* b = std::get_if<bool PhysicsSettings::*>(&f.member)) {
    if (t == "true" || t == "yes") p.*(*b) = true;
    else if (t == "false" || t == "no") p.*(*b) = false;
    else return "expected true or false";
  } else if (const auto* e = std::get_if<EngineKind PhysicsSettings::*>(&f.member)) {
    const auto kind = parseEngine(t);
    if (!kind) return "expected " + engineChoices() + ", got '" + t + "'";
    p.*(*e) = *kind;
  } else {
    if (t.empty()) return "expected a non-empty path";
    p.*std::get<std::string PhysicsSettings::*>(f.member) = t;
  }
  return "";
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
