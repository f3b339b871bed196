// The physics settings shared by every trial of a campaign, and their one table of keys
// (physicsFields): the campaign file's `physics:` keys, Campaign::canonical() and validate()
// are all generated from it, so a new setting is a member here plus one row of the table.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace gripsim::physics {

// The physics engine of a trial: Bullet is the default, MuJoCo the cross-check. Each one's
// name, description and factory are its row of the registry (engine.hpp engineRegistry()),
// which these read.
enum class EngineKind { Bullet, Mujoco };
const char* engineName(EngineKind e);                   // "bullet", "mujoco"
std::optional<EngineKind> parseEngine(std::string_view name);  // nullopt for another name
std::string engineChoices();                            // "bullet or mujoco", for messages
// "physics engine of the trial: bullet (<its description>) or mujoco (<its description>)"
const std::string& engineHelp();

// The solver's defaults, from the convergence study (docs/design.md §Fidelity): every default of
// a time step or an iteration count (PhysicsSettings, EngineSetup, the Bullet SceneSettings) is
// these.
inline constexpr double kDefaultTimeStepS = 0.002;
inline constexpr int kDefaultSolverIterations = 50;

// Each member's meaning, unit and valid range: its row in physicsFields() below.
struct PhysicsSettings {
  double object_height_mm = 50.0;
  double base_mass_kg = 0.3;
  double time_step_s = kDefaultTimeStepS;
  int solver_iterations = kDefaultSolverIterations;
  double lift_mm = 100.0;
  double lift_s = 0.4;
  double hold_s = 0.25;
  double shake_accel_mps2 = 5.0;
  double shake_frequency_hz = 3.0;
  double finger_torque_nm = 1.0;
  double thumb_torque_nm = 2.0;
  double close_velocity_radps = 2.5;
  double pad_patch_radius_mm = 6.0;
  // The graded outcome (trial.hpp TrialOutcome): a held trial is clean within these.
  double clean_tilt_deg = 15.0;
  double clean_shift_mm = 10.0;
  double clean_shove_mm = 10.0;
  double judge_window_s = 0.2;
  bool success_is_clean = true;  // success = clean; false: success = held or clean
  bool disturbance = true;       // the in-plane disturbance phase after the hold
  std::string hand_urdf;
  EngineKind engine = EngineKind::Bullet;
  std::string validate() const;  // empty when valid; else the first field out of its range
};

// A valid range of a number: lo to hi, each end open or closed.
struct ValueRange {
  double lo = 0, hi = 0;
  bool lo_open = false, hi_open = false;

  static constexpr ValueRange closed(double lo, double hi) { return {lo, hi, false, false}; }
  static constexpr ValueRange leftOpen(double lo, double hi) { return {lo, hi, true, false}; }  // (lo, hi]
  static constexpr ValueRange positive() { return {0, std::numeric_limits<double>::infinity(), true, true}; }
  bool contains(double v) const;  // never for NaN or an infinity
  std::string text() const;       // "(0, 1000]"
};

// One key of PhysicsSettings.
struct PhysicsField {
  using Member = std::variant<double PhysicsSettings::*, int PhysicsSettings::*, bool PhysicsSettings::*,
                              std::string PhysicsSettings::*, EngineKind PhysicsSettings::*>;
  const char* name;                 // the campaign file's key, unit in the name
  const char* description;          // one line, with the unit
  Member member;                    // the value; a std::string member is a file path
  // For numbers (not for a bool, a path or the engine); an integer below its lo is refused where it is written.
  std::optional<ValueRange> range;
  const char* problem = nullptr;    // validate()'s message out of range; nullptr: "<name> must be in <range>"
};

// Every key, in the order of the canonical text and of validate()'s checks.
inline const std::vector<PhysicsField>& physicsFields() {
  using P = PhysicsSettings;
  using R = ValueRange;
  // The two torques share their message (kept from before the table).
  static const char* const kTorques = "finger and thumb torques must be positive";
  static const std::vector<PhysicsField> fields = {
      {"object_height_mm", "extrusion height of the object prism (mm)", &P::object_height_mm, R::leftOpen(0, 1000)},
      {"base_mass_kg", "object mass at weight index 1, scaled by the trial's weight index (kg)", &P::base_mass_kg,
       R::leftOpen(0, 50)},
      {"time_step_s", "simulation time step (s)", &P::time_step_s, R::leftOpen(0, 0.01)},
      {"solver_iterations", "constraint solver iterations per step (count)", &P::solver_iterations,
       R::closed(1, 1000)},
      {"lift_mm", "height the hand lifts the object after closing (mm)", &P::lift_mm, R::closed(0, 500)},
      // 0.4 s: at 0.3 s (5.5 m/s^2) marginal grips at mu 0.3 dropped on both engines.
      {"lift_s", "time of the lift, a half-cosine in height: peak acceleration lift pi^2 / (2 T^2) (s)", &P::lift_s,
       R::leftOpen(0, 10)},
      // 0.25 s: on the convergence study's 252 trials every label was the one at 0.5 s, on both
      // engines (and at 0.1 s on Bullet; docs/design.md §Trial protocol). The wrench LP reads
      // its last 0.1 s.
      {"hold_s", "time the lifted object is held still (s)", &P::hold_s, R::closed(0, 60)},
      {"shake_accel_mps2", "peak acceleration of the shake after the hold, 0: none (m/s^2)", &P::shake_accel_mps2,
       R::closed(0, 100)},
      {"shake_frequency_hz", "shake frequency: one cosine cycle along x, then one along y (Hz)",
       &P::shake_frequency_hz, R::leftOpen(0, 50)},
      // F1/F2 get finger_torque_nm (the one with the longer lever exactly); the thumb gets
      // thumb_torque_nm at spread 0, scaled by cos(spread) and the levers so that the planned
      // pad forces balance (trial.cpp); both capped by the URDF effort.
      {"finger_torque_nm", "proximal motor torque of fingers F1 and F2 (N m)", &P::finger_torque_nm, R::positive(),
       kTorques},
      {"thumb_torque_nm", "proximal motor torque of the thumb F3 at spread 0, twice F1/F2 by default (N m)",
       &P::thumb_torque_nm, R::positive(), kTorques},
      {"close_velocity_radps", "proximal closing speed before contact, BH8: about 1 s to close (rad/s)",
       &P::close_velocity_radps, R::leftOpen(0, 20)},
      // BH8 rubber pads, about 12 mm wide where they press; 0: no torsional friction.
      {"pad_patch_radius_mm", "radius of a finger pad's contact patch, for its torsional friction (mm)",
       &P::pad_patch_radius_mm, R::closed(0, 50)},
      {"clean_tilt_deg", "largest tilt of the object in the hand at the end of a clean trial (deg)",
       &P::clean_tilt_deg, R::closed(0, 180)},
      {"clean_shift_mm", "largest in-hand shift of the object's centre, closed to end, of a clean trial (mm)",
       &P::clean_shift_mm, R::closed(0, 1000)},
      {"clean_shove_mm", "largest shove of the object by the hand during approach and closing of a clean trial (mm)",
       &P::clean_shove_mm, R::closed(0, 1000)},
      {"judge_window_s",
       "the outcome's window at the end of the shake: mean tilt and shift, a finger on when touching half of it (s)",
       &P::judge_window_s, R::closed(0, 5)},
      {"success_is_clean", "success means the clean outcome (true) or held or clean (false)", &P::success_is_clean,
       std::nullopt},
      {"disturbance", "run the in-plane disturbance phase after the hold (resisted force and torque)",
       &P::disturbance, std::nullopt},
      {"hand_urdf", "hand URDF file (path); empty: models/barrett/barrett.urdf of this build", &P::hand_urdf,
       std::nullopt},
      // Not on the canonical text's physics line: a campaign's engines (this key, or its
      // top-level `engines: [...]`) are a line of their own, written only when not bullet alone,
      // so that campaigns written before engines existed keep their identity.
      {"engine", engineHelp().c_str(), &P::engine, std::nullopt},
  };
  return fields;
}

// The field of that key, or nullptr.
const PhysicsField* findPhysicsField(std::string_view name);

// Sets the field from its text (a number, an integer, true/false, a path, an engine's name);
// the problem when the text is not one ("expected a number"), else empty. Ranges are
// validate()'s. For command lines (--physics KEY=VALUE); campaign files read YAML values.
std::string setFieldFromText(PhysicsSettings& p, const PhysicsField& f, std::string_view text);

}  // namespace gripsim::physics
