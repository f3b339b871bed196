// The physics settings' table of keys (physics_settings.hpp): its rows, parsing and validation.
#include "gripsim/physics/physics_settings.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <type_traits>

#include "gripsim/physics/engine.hpp"

namespace gripsim::physics {

namespace {

using P = PhysicsSettings;
using R = ValueRange;

// A setting's row: its name (unit last), help (with the unit), member and range.
template <class T>
Field<P> setting(const char* name, std::string help, T P::*member, std::optional<ValueRange> range = std::nullopt,
                 std::string problem = "") {
  Field<P> f;
  if constexpr (std::is_same_v<T, double>) f = realField<P>(name, "", member);
  else if constexpr (std::is_same_v<T, int>) f = integerField<P>(name, member);
  else if constexpr (std::is_same_v<T, bool>) f = booleanField<P>(name, member);
  else f = textField<P>(name, member);
  f.help = std::move(help);
  f.range = range;
  f.problem = std::move(problem);
  return f;
}

std::vector<Field<P>> makePhysicsFields() {
  // The two torques share their message (kept from before the table).
  const std::string torques = "finger and thumb torques must be positive";
  std::vector<Field<P>> f = {
      setting("object_height_mm", "extrusion height of the object prism (mm)", &P::object_height_mm, R::leftOpen(0, 1000)),
      setting("base_mass_kg", "object mass at weight index 1, scaled by the trial's weight index (kg)", &P::base_mass_kg,
              R::leftOpen(0, 50)),
      setting("time_step_s", "simulation time step (s)", &P::time_step_s, R::leftOpen(0, 0.01)),
      setting("solver_iterations", "constraint solver iterations per step (count)", &P::solver_iterations,
              R::closed(1, 1000)),
      setting("lift_mm", "height the hand lifts the object after closing (mm)", &P::lift_mm, R::closed(0, 500)),
      // 0.4 s: at 0.3 s (5.5 m/s^2) marginal grips at mu 0.3 dropped on both engines.
      setting("lift_s", "time of the lift, a half-cosine in height: peak acceleration lift pi^2 / (2 T^2) (s)",
              &P::lift_s, R::leftOpen(0, 10)),
      // 0.25 s: on the convergence study's 252 trials every label was the one at 0.5 s, on both
      // engines (and at 0.1 s on Bullet; docs/design.md §Trial protocol). The wrench LP reads
      // its last 0.1 s.
      setting("hold_s", "time the lifted object is held still (s)", &P::hold_s, R::closed(0, 60)),
      setting("shake_accel_mps2", "peak acceleration of the shake after the hold, 0: none (m/s^2)",
              &P::shake_accel_mps2, R::closed(0, 100)),
      setting("shake_frequency_hz", "shake frequency: one cosine cycle along x, then one along y (Hz)",
              &P::shake_frequency_hz, R::leftOpen(0, 50)),
      // F1/F2 get finger_torque_nm (the one with the longer lever exactly); the thumb gets
      // thumb_torque_nm at spread 0, scaled by cos(spread) and the levers so that the planned
      // pad forces balance (trial.cpp); both capped by the URDF effort.
      setting("finger_torque_nm", "proximal motor torque of fingers F1 and F2 (N m)", &P::finger_torque_nm,
              R::positive(), torques),
      setting("thumb_torque_nm", "proximal motor torque of the thumb F3 at spread 0, twice F1/F2 by default (N m)",
              &P::thumb_torque_nm, R::positive(), torques),
      setting("close_velocity_radps", "proximal closing speed before contact, BH8: about 1 s to close (rad/s)",
              &P::close_velocity_radps, R::leftOpen(0, 20)),
      // BH8 rubber pads, about 12 mm wide where they press; 0: no torsional friction.
      setting("pad_patch_radius_mm", "radius of a finger pad's contact patch, for its torsional friction (mm)",
              &P::pad_patch_radius_mm, R::closed(0, 50)),
      setting("clean_tilt_deg", "largest tilt of the object in the hand at the end of a clean trial (deg)",
              &P::clean_tilt_deg, R::closed(0, 180)),
      setting("clean_shift_mm", "largest in-hand shift of the object's centre, closed to end, of a clean trial (mm)",
              &P::clean_shift_mm, R::closed(0, 1000)),
      setting("clean_shove_mm",
              "largest shove of the object by the hand during approach and closing of a clean trial (mm)",
              &P::clean_shove_mm, R::closed(0, 1000)),
      setting("judge_window_s",
              "the outcome's window at the end of the shake: mean tilt and shift, a finger on when touching half of "
              "it (s)",
              &P::judge_window_s, R::closed(0, 5)),
      setting("success_is_clean", "success means the clean outcome (true) or held or clean (false)",
              &P::success_is_clean),
      setting("disturbance", "run the in-plane disturbance phase after the hold (resisted force and torque)",
              &P::disturbance),
      setting("hand_urdf", "hand URDF file (path); empty: models/barrett/barrett.urdf of this build", &P::hand_urdf),
  };
  f.back().path = true;
  // Not on the canonical text's physics line: a campaign's engines (this key, or its
  // top-level `engines: [...]`) are a line of their own, written only when not bullet alone,
  // so that campaigns written before engines existed keep their identity.
  Field<P> engine = enumField<P, EngineKind>(
      "engine", &P::engine, engineName, [](const std::string& t, EngineKind* e) {
        const auto kind = parseEngine(t);
        if (kind) *e = *kind;
        return kind.has_value();
      });
  engine.help = engineHelp();
  for (const auto& e : engineRegistry()) engine.choices.push_back(e.name);
  f.push_back(std::move(engine));
  return f;
}

}  // namespace

const std::vector<Field<PhysicsSettings>>& physicsFields() {
  static const std::vector<Field<PhysicsSettings>> fields = makePhysicsFields();
  return fields;
}

const Field<PhysicsSettings>* findPhysicsField(std::string_view name) {
  return findField(physicsFields(), std::string(name));
}

std::string setFieldFromText(PhysicsSettings& p, const Field<PhysicsSettings>& f, std::string_view text) {
  const std::string t(text);
  switch (f.type) {
    case FieldType::Real: {
      char* end = nullptr;
      const double x = std::strtod(t.c_str(), &end);
      if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(x)) return "expected a number";
      f.set(p, x);
      break;
    }
    case FieldType::Integer: {
      int x = 0;
      const auto [at, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
      if (t.empty() || ec != std::errc() || at != t.data() + t.size()) return "expected an integer";
      f.set(p, static_cast<long long>(x));
      break;
    }
    case FieldType::Boolean:
      if (t == "true" || t == "yes") f.set(p, 1LL);
      else if (t == "false" || t == "no") f.set(p, 0LL);
      else return "expected true or false";
      break;
    case FieldType::Unsigned:
    case FieldType::Text:
      if (!f.choices.empty() && std::find(f.choices.begin(), f.choices.end(), t) == f.choices.end())
        return "expected " + orList(f.choices) + ", got '" + t + "'";
      if (f.path && t.empty()) return "expected a non-empty path";
      f.set(p, t);
      break;
  }
  return "";
}

std::string PhysicsSettings::validate() const {
  for (const auto& f : physicsFields()) {
    if (!f.range || !(f.type == FieldType::Real || f.type == FieldType::Integer)) continue;
    if (!f.range->contains(numberOf(f, *this)))
      return f.problem.empty() ? f.name + " must be in " + f.range->text() : f.problem;
  }
  return "";
}

}  // namespace gripsim::physics
