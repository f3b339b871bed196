// The physics settings shared by every trial of a campaign, and their one table of keys
// (physicsFields): the campaign file's `physics:` keys, Campaign::canonical() and validate()
// are all generated from it, so a new setting is a member here plus one row of the table.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gripsim/physics/field.hpp"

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

// Every key, in the order of the canonical text and of validate()'s checks: each its name (unit
// last), type, help with the unit and range (field.hpp).
const std::vector<Field<PhysicsSettings>>& physicsFields();

// The field of that key, or nullptr.
const Field<PhysicsSettings>* findPhysicsField(std::string_view name);

// Sets the field from its text (a number, an integer, true/false, a path, an engine's name);
// the problem when the text is not one ("expected a number"), else empty. Ranges are
// validate()'s. For command lines (--physics KEY=VALUE); campaign files read YAML values.
std::string setFieldFromText(PhysicsSettings& p, const Field<PhysicsSettings>& f, std::string_view text);

}  // namespace gripsim::physics
