// One physics trial of one configuration under one set of conditions (docs/design.md §Trial
// protocol): the contour extruded to a prism on a table, the articulated Barrett hand brought
// down over the configuration's palm pose, closed under torque control, lifted, held, shaken.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "gripsim/configuration.hpp"
#include "gripsim/contour.hpp"
#include "gripsim/physics/physics_settings.hpp"
#include "gripsim/physics/step_profile.hpp"

namespace gripsim::physics {

// The conditions of one trial; every random draw comes from `seed`. Each condition's unit, range
// and help: its row of conditionFields() (trial_fields.hpp); the defaults are these.
struct TrialConditions {
  double mu = 0.5;                     // finger-object friction coefficient (exact, see scene)
  double weight = 1.0;                 // weight index: mass = base_mass_kg * weight
  double pos_error_mm = 0.0;           // spread (std dev) of the palm's xy positioning error
  double yaw_error_deg = 0.0;          // spread (std dev) of the palm's yaw error
  std::uint64_t seed = 1;
};

enum class TrialStatus { Success, Failure, Unstable };
const char* statusName(TrialStatus s);  // "success", "failure", "unstable"

// The graded outcome (docs/design.md §Outcome). Clean: held to the end with the tilt, in-hand
// shift and shove within PhysicsSettings' clean_* limits and every finger on the object. Held:
// lifted and still in the hand (two or more fingers on it) at the end, but not clean. Dropped:
// not held. Unstable: the state became non-finite or exploded. Judged at the end of the shake,
// before the disturbance phase, which measures but never changes it, over the last
// PhysicsSettings::judge_window_s: the window's mean tilt and shift, and a finger on the object
// when it touched it in at least half the window's steps.
enum class TrialOutcome { Clean, Held, Dropped, Unstable };
const char* outcomeName(TrialOutcome o);  // "clean", "held", "dropped", "unstable"
// Clean or held: the object was lifted and still in the hand at the end.
inline bool heldOrClean(TrialOutcome o) { return o == TrialOutcome::Clean || o == TrialOutcome::Held; }

// What one trial measured (thesis 7.3.1), units in the names.
struct TrialResult {
  TrialOutcome outcome = TrialOutcome::Dropped;
  TrialStatus status = TrialStatus::Failure;
  bool success = false;                // outcome clean (or held, PhysicsSettings::success_is_clean false)
  std::string failure_reason;          // why not clean, empty when clean ("dropped during lift", "tilt 23 deg", ...)
  double slip_time_s = -1;             // first time the object moved > 10 mm in the palm, or -1
  double drop_time_s = -1;             // time the object left the hand, or -1
  double com_displacement_grasp_mm = 0;     // object centre shift in the palm frame, closing -> lifted
  double com_displacement_transport_mm = 0; // ... lifted -> end of shake
  double rotation_out_of_plane_deg = 0;     // tilt of the object's vertical axis at the end (judge window's mean)
  double in_hand_shift_mm = 0;              // object centre shift in the palm frame, closing -> end (window's mean)
  double shove_mm = 0;                      // largest object centre shift from its settled pose, approach and closing
  double peak_pad_force_n = 0;              // largest finger normal force (10 ms mean) from the lift on
  // The largest load of a finger's contacts on one of its joints (torque about the joint's
  // axis, 50 ms mean, from the lift on) over what that joint's drive holds (the motor and its
  // ratchet; the distal servo): above 1, something rigid carried the excess.
  double drive_load_ratio = 0;
  bool jam = false;                         // drive_load_ratio above 1.25
  // The disturbance phase (NaN when off, or the object was not held): the smallest over 8
  // in-plane directions of the largest force at the centre of mass resisted before the object
  // moved 5 mm or 5 deg in the hand, and the smaller of the two senses for a torque about the
  // vertical axis. A value at the ramp's cap (kDisturb* in trial_internal.hpp) means "at least".
  double resisted_force_n = std::numeric_limits<double>::quiet_NaN();
  double resisted_torque_nmm = std::numeric_limits<double>::quiet_NaN();
  // The grip's wrench space at the end of the hold, before the shake (grip_wrench.hpp): an
  // LP over the contacts of the hold's last steps (those of the latest step with the
  // most fingers on, within its last 0.1 s), each in an 8-facet friction cone at the trial's
  // mu, each finger's joints balanced by its drives as they act (each proximal motor pushing
  // its closing torque, its ratchet holding up to as much again only under a load that pushes
  // the object into that finger; the distal servo within its hold either way), the object's
  // weight balanced in full 3D. NaN when it could not be computed, with the reason in
  // wrench_note.
  double wrench_force_n = std::numeric_limits<double>::quiet_NaN();     // smallest of 16 in-plane directions at the centre of mass
  double wrench_torque_nmm = std::numeric_limits<double>::quiet_NaN();  // weaker sense, about the palm's normal
  double wrench_weakest_deg = std::numeric_limits<double>::quiet_NaN(); // wrench_force_n's direction, from the palm's x towards its y axis
  double grip_force_n = std::numeric_limits<double>::quiet_NaN();       // sum of the normal forces, the hold's last 0.1 s mean
  // wrench_force_n / (mu grip_force_n): about 1 for a grip limited by friction on pads at their
  // closing force; below 1 where a drive gives way first.
  double wrench_force_ratio = std::numeric_limits<double>::quiet_NaN();
  std::string wrench_note;                  // empty when the LPs were solved; else why NaN
  // Per finger [F1, F2, F3]. Slide and error are NaN for a finger not on the object after closing.
  std::array<double, 3> finger_slide_mm{};  // each contact's travel along the object's side
  std::array<double, 3> contact_force_n{};  // mean normal force per finger while held (hold and shake; the lift if it fell then)
  std::array<double, 3> contact_error_mm{}; // landed contact (after closing, contour frame) vs planned contact, in the plane
  std::array<double, 3> pad_force_estimate_n{};  // the finger's closing torque over its pad's lever at the end
  double applied_palm_offset_mm = 0;        // the positioning error actually drawn
  double applied_yaw_offset_deg = 0;
  long steps = 0;                           // simulated steps
  double simulated_s = 0;
  std::string unstable_reason;              // non-finite state, energy blow-up ... with its step
  double object_height_mm = 0;              // the prism simulated: its height (mm) and mass (kg, at the
  double object_mass_kg = 0;                // trial's weight index); 0 in a trial that never started
  // Wall time of each phase (s): set-up (world, hand, object), settle, approach, close, lift,
  // hold, shake, disturb. Not part of the measures: it differs from run to run.
  std::array<double, 8> phase_wall_s{};
  // The engine's step profile of each phase (zero unless enableStepProfiling(); step_profile.hpp).
  std::array<StepProfile, 8> phase_profile{};
};
// Names of the phases of TrialResult::phase_wall_s, in order.
const std::array<const char*, 8>& trialPhaseNames();

// A key moment of the trial, for renderers: every body's pose when it happened.
struct BodyPose {
  std::string name;                    // "table", "object", a hand link name
  std::array<double, 16> world_from_body_mm;  // column-major 4x4, translation in mm
};
struct TrialMoment {
  std::string name;                    // "before_closing", "closed", "lifted", "end"
  double time_s = 0;
  std::vector<BodyPose> bodies;
  std::vector<std::array<double, 6>> contacts;  // world point (mm) and normal force vector (N)
};
using MomentObserver = std::function<void(const TrialMoment&)>;

// Faults a test can inject into a running trial, to check that the non-finite watchdog
// catches them in every phase (tests/test_trial_watchdog.cpp). Campaigns never set them.
struct TrialFaults {
  long nan_object_velocity_at_step = -1;  // after this step, the object's velocity becomes NaN
  int flicker_finger = -1;  // this finger's contacts vanish in the last step before the judgement
};

// Where the trial puts the hand for a configuration, without a positioning error: a pose a
// robot can execute. The object frame is the contour's: x and y the input outline's axes (mm in
// the contour, m here), z up from the face the prism stands on (the table top), the prism
// between z = 0 and physics.object_height_mm. The palm frame is the URDF's `palm` link (origin at
// the palm centre on the palm face, +y towards the thumb, z out of the back of the hand): the
// hand approaches from above with the palm's z axis vertical, its face (-z) down onto the
// object's top, turned by the configuration's yaw about the vertical.
struct GraspPose {
  std::array<double, 16> object_from_palm_m{};  // column-major 4x4 homogeneous transform, metres
  double palm_x_mm = 0, palm_y_mm = 0;           // the palm centre in the object frame
  double palm_z_mm = 0;                          // the grasp height: palm face above the table
  double yaw_rad = 0;                            // the palm's x axis from the object's x axis
  double spread_rad = 0;                         // f1_spread (f2_spread mimics it)
  std::array<double, 3> preshape_rad{};          // proximal joints F1, F2, F3 as the hand comes down
  // Proximal joints with the pads (the URDF's collision meshes) on the planned contacts.
  std::array<double, 3> closing_rad{};
  // The trial's planar model of the same (its closing guides' target): it takes the pad for a
  // flat face, which the rounded pad overshoots by up to 2 mm: about 0.03 rad more closed.
  std::array<double, 3> planned_rad{};
  // Every joint of the URDF by name (mimic joints by their relation, fixed joints 0), rad.
  std::vector<std::pair<std::string, double>> preshape_joints, closing_joints;
};
// The hand of physics.hand_urdf (default models/barrett/barrett.urdf) over the prism of
// physics.object_height_mm; runTrial shares the computation (the trial adds its drawn error).
GraspPose graspPose(const Contour& contour, const Configuration& config, const PhysicsSettings& physics);

TrialResult runTrial(const Contour& contour, const Configuration& config,
                     const TrialConditions& conditions, const PhysicsSettings& physics,
                     const MomentObserver& observer = {}, const TrialFaults& faults = {});

// The friction law through the hand: the trial's settle, approach, close, lift and hold, then
// a force at the object's centre of mass ramped slowly along `direction` until the object has
// slid 2 mm against the fingers' distal links (their mean). Down and up are the world's; the
// in-plane directions are the palm's x axis, along which a grip whose contact normals lie along
// the palm's y axis (two fingers against the thumb) can resist only by friction. Coulomb, with
// one friction cone per contact, predicts that the friction the contacts carry (the weight
// and the load together) slides at mu times the fingers' total normal force.
enum class SlipDirection { Down, Up, PalmPlusX, PalmMinusX };
const char* slipDirectionName(SlipDirection d);  // "down", "up", "palm +x", "palm -x"
struct SlipRampResult {
  TrialResult trial;                  // the trial up to the ramp (outcome not judged)
  bool held = false;                  // the object was in the hand when the ramp began
  double load_n = std::numeric_limits<double>::quiet_NaN();          // the ramped force when it slid
  double slip_load_n = std::numeric_limits<double>::quiet_NaN();     // the friction then carried: |weight + load|
  double normal_force_n = std::numeric_limits<double>::quiet_NaN();  // sum over fingers, 10 ms mean just before
  double coulomb_n = std::numeric_limits<double>::quiet_NaN();       // mu * normal_force_n
  // In-plane ramps (runWrenchRamp): the wrench LP's limit along the ramp's direction, from the
  // same run's hold (TrialResult::wrench_force_n's LP for that one direction: each motor pushing
  // its closing torque, a ratchet holding more only when the load pushes into its finger).
  double predicted_n = std::numeric_limits<double>::quiet_NaN();
  // Three alternative bounds, for comparison: the same drives with each push exactly its closing
  // torque (no tolerance), every joint's load within its drive's hold in either sense (the LP's
  // first version: any finger may push with what its ratchet holds), and every joint within the
  // finger's closing torque alone in either sense.
  double predicted_exact_n = std::numeric_limits<double>::quiet_NaN();
  double predicted_hold_n = std::numeric_limits<double>::quiet_NaN();
  double predicted_motor_n = std::numeric_limits<double>::quiet_NaN();
};
SlipRampResult runSlipRamp(const Contour& contour, const Configuration& config, const TrialConditions& conditions,
                           const PhysicsSettings& physics, SlipDirection direction = SlipDirection::Down);
// The wrench LP's validation (docs/design.md §Wrench space): the same ramp (20 N/s at the centre
// of mass, from the end of the hold, no shake, until the object has slid 2 mm against the distal
// links) along the LP's in-plane direction `direction` of 16 (angle 2 pi direction / 16 from the
// palm's x axis towards its y axis); load_n is the ramped force when it slid, predicted_n the
// LP's.
SlipRampResult runWrenchRamp(const Contour& contour, const Configuration& config, const TrialConditions& conditions,
                             const PhysicsSettings& physics, int direction);

}  // namespace gripsim::physics
