// One physics trial of one configuration under one set of conditions (DESIGN 5): the
// contour extruded to a prism on a table, the articulated Barrett hand brought down over
// the configuration's palm pose, closed under torque control, lifted, held, shaken.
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

namespace gripsim::physics {

// The conditions of one trial; every random draw comes from `seed`.
struct TrialConditions {
  double mu = 0.5;                     // finger-object friction coefficient (exact, see scene)
  double weight = 1.0;                 // weight index: mass = base_mass_kg * weight
  double pos_error_mm = 0.0;           // spread (std dev) of the palm's xy positioning error
  double yaw_error_deg = 0.0;          // spread (std dev) of the palm's yaw error
  std::uint64_t seed = 1;
};

enum class TrialStatus { Success, Failure, Unstable };
const char* statusName(TrialStatus s);  // "success", "failure", "unstable"

// The graded outcome (DESIGN 5). Clean: held to the end with the tilt, in-hand shift and
// shove within PhysicsSettings' clean_* limits and every finger on the object. Held: lifted
// and still in the hand (two or more fingers on it) at the end, but not clean. Dropped: not
// held. Unstable: the state became non-finite or exploded. Judged at the end of the shake,
// before the disturbance phase, which measures but never changes it.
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
  double rotation_out_of_plane_deg = 0;     // tilt of the object's vertical axis at the end
  double in_hand_shift_mm = 0;              // object centre shift in the palm frame, closing -> end
  double shove_mm = 0;                      // largest object centre shift from its settled pose, approach and closing
  double peak_pad_force_n = 0;              // largest finger normal force (10 ms mean) from the lift on
  bool jam = false;                         // a finger's peak force above three times its estimate
  // The disturbance phase (NaN when off, or the object was not held): the smallest over 8
  // in-plane directions of the largest force at the centre of mass resisted before the object
  // moved 5 mm or 5 deg in the hand, and the smaller of the two senses for a torque about the
  // vertical axis. A value at the ramp's cap (kDisturb* in trial.cpp) means "at least".
  double resisted_force_n = std::numeric_limits<double>::quiet_NaN();
  double resisted_torque_nmm = std::numeric_limits<double>::quiet_NaN();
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
};

TrialResult runTrial(const Contour& contour, const Configuration& config,
                     const TrialConditions& conditions, const PhysicsSettings& physics,
                     const MomentObserver& observer = {}, const TrialFaults& faults = {});

// The friction law through the hand (issue 13): the trial's settle, approach, close, lift
// and hold, then a downward force at the object's centre of mass ramped slowly until the
// object has slid 2 mm against the fingers' distal links (their mean). Coulomb predicts a slip load (weight plus the force)
// of mu times the fingers' total normal force.
struct SlipRampResult {
  TrialResult trial;                  // the trial up to the ramp (outcome not judged)
  bool held = false;                  // the object was in the hand when the ramp began
  double slip_load_n = std::numeric_limits<double>::quiet_NaN();     // weight + force when it slid
  double normal_force_n = std::numeric_limits<double>::quiet_NaN();  // sum over fingers, 10 ms mean just before
  double coulomb_n = std::numeric_limits<double>::quiet_NaN();       // mu * normal_force_n
};
SlipRampResult runSlipRamp(const Contour& contour, const Configuration& config, const TrialConditions& conditions,
                           const PhysicsSettings& physics);

}  // namespace gripsim::physics
