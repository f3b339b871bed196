// The trial protocol's private parts, shared by its sources and by no other room: the
// protocol's constants, the pose geometry (trial_geometry.cpp) and the TrialRun that runs one
// trial, its phases in trial.cpp and its measures, wrench space, ramps and disturbance phase in
// trial_measures.cpp.
#pragma once

#include <array>
#include <chrono>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "gripsim/physics/engine.hpp"
#include "gripsim/physics/grip_wrench.hpp"
#include "gripsim/physics/hand_model.hpp"
#include "gripsim/physics/object_model.hpp"
#include "gripsim/physics/trial.hpp"

namespace gripsim::physics::detail {

using Clock = std::chrono::steady_clock;
constexpr double kRigid = std::numeric_limits<double>::infinity();  // Engine::setProximalBounds
const Vec3 kAtRest = Vec3::Zero();  // a palm target's feed-forward velocity

// Protocol constants (s, mm, rad/s): short phases keep a trial near 1.5 simulated seconds
// (with PhysicsSettings' lift 0.4 s and hold 0.25 s; the disturbance phase adds up to 4.2 s).
constexpr double kSettleS = 0.02;            // the object is placed at rest: a few steps suffice
constexpr double kApproachHeightMm = 40;     // the open hand starts this far above the grasp height
constexpr double kApproachS = 0.12;
constexpr double kApproachRestS = 0.04;
constexpr double kCloseMinS = 0.1, kCloseMaxS = 1.2;
constexpr double kStallRad = 0.01, kStallS = 0.04;  // all proximal joints moved less than this, this long
constexpr double kSlipMm = 10;               // TrialResult::slip_time_s
constexpr double kDropMm = 40;               // object this far from its grasped pose in the palm: dropped
constexpr double kLostContactS = 0.1;        // or no finger touching it this long: dropped
constexpr double kMaxSpeedMps = 20, kMaxSpinRadps = 500;  // beyond: the state has exploded
constexpr double kRatchetBacklashRad = 0.005;  // the ratchet catches this far below the stall angle (0.6 mm at the pad)
// The ratchet resists opening with at most this many times the finger's closing torque, so
// a stalled finger gives way at twice its active pad force. A worm drive holds more than
// that, but a stronger ratchet locks in the squeeze of the contacts' penetration correction:
// at 3 the brick's steady pad forces were 25-50 % above what the motor torques imply
// (test_trial BoundedForcesFollowTheMotorTorques), at 1 within 1 %; an unbounded one gave
// hundreds of newtons.
constexpr double kRatchetTorqueFactor = 1.0;
// A finger within this of its ratchet's angle is on the catch (the wrench LP's drives): a tenth
// of the backlash. At the end of a hold a finger is either there (Bullet: within 1e-5 rad;
// MuJoCo's catch, a stiff servo, lets it sink up to about 1e-3 rad) or clear of it by 2e-3 rad
// or more (it closed further after the catch was set).
constexpr double kOnCatchRad = 0.1 * kRatchetBacklashRad;
constexpr double kForceWindowS = 0.01;       // peak_pad_force_n is a mean over this window
// The jam rule (TrialResult::drive_load_ratio): a finger's contacts load one of its joints beyond
// what that joint's drive can hold, i.e. the force came from something rigid (a joint limit, the
// palm, penetration correction). Loads are means over kDriveLoadWindowS, so that a one-step
// impulse of the penetration correction is no jam; kJamRatio leaves room for the solver's
// tolerance on a drive's bound.
constexpr double kDriveLoadWindowS = 0.05;
constexpr double kJamRatio = 1.25;
// The grip's wrench space (TrialResult::wrench_force_n) is taken over the hold's last
// kWrenchWindowS: the grip force its mean, the contacts those of the latest step with the most
// fingers on the object (one step's contact set can miss a finger that touches).
constexpr double kWrenchWindowS = 0.1;
// The disturbance phase: force and torque ramps at the centre of mass, each until the object
// moved kDisturbMoveMm or kDisturbTurnDeg in the palm frame, or the ramp reached its cap;
// between two ramps the grip rests kDisturbRestS unloaded, for the fingers to close again.
constexpr double kDisturbForceCapN = 80, kDisturbForceRateNps = 250;
constexpr double kDisturbTorqueCapNmm = 4000, kDisturbTorqueRateNmmps = 12500;
constexpr double kDisturbMoveMm = 5, kDisturbTurnDeg = 5;
// The load reported is the last one before those limits were crossed; it includes what the
// object's inertia took while it accelerated from the slip's onset (up to about 8 N at
// 250 N/s for a 0.3 kg object). A report that the load was resisted "at its onset" (the
// last step within 1 mm) was tried and dropped: the ratchets' backlash lets the object
// travel about 1 mm under almost no load.
constexpr double kDisturbRestS = 0.1;
constexpr int kDisturbDirections = 8;
constexpr int kIdleSolverIterations = 5;
constexpr double kMinLeverMm = 10;           // a pad almost level with its knuckle
constexpr double kMinThumbShare = 0.25;      // the thumb closes even at a 90 deg spread
constexpr double kGuideOvershootRad = 0.15;  // paced closing runs this far past the plan
// The open fingers are pre-shaped this far short of their planned contact angle: closing
// then takes a fraction of the time from fully open, and the pads still come down clear of
// the object's sides (about 25 mm outside the contact for these link lengths).
constexpr double kPreshapeRad = 0.2;
// A thin or fan-shaped outline can lie under such a pre-shaped finger (MPEG-7 fork-1, device0-2),
// which then comes down onto the object's top and pins it to the table. Such a finger opens on
// by this step until its links at the grasp pose clear the object by the clearance.
constexpr double kPreshapeStepRad = 0.05;
constexpr double kPreshapeClearanceMm = 3;  // both collision margins (1 mm each) and 1 mm more
constexpr double kMinPadHeightMm = 15;      // the deepest pad's middle above the table
constexpr double kTopClearanceMm = 8;        // knuckles stay this far above the object's top

// ---- The pose geometry (trial_geometry.cpp) ----

// The parsed hand is immutable and shared by every trial of the process.
std::shared_ptr<const HandModel> cachedHand(const std::string& urdf);

// The convex partition of the last contour this thread used (a campaign runs many trials of
// one shape in a row; the partition of a 300-vertex outline costs milliseconds).
const std::vector<std::vector<Vec2>>& cachedPartition(const Contour& c);

// Palm-frame z (mm) of each finger's proximal axis: the URDF joint chain from the palm at
// q = 0 (spread joints turn about the palm normal and leave it unchanged).
std::array<double, 3> knuckleHeightsMm(const HandModel& model);

// Proximal angle at which finger f's pad meets its planned contact, from the planar finger
// kinematics (docs/design.md §Barrett geometry); clamped to the joint range.
double contactProximalAngle(const BarrettGeometry& g, const Configuration& cfg, int f);

// Depth of the pad's middle below the proximal axis (mm) at proximal angle q.
double padDepthMm(const BarrettGeometry& g, double q);

std::array<double, 16> columnMajorMm(const Transform& t);

// Whether finger f's links, at the grasp pose with these proximal angles, come within
// kPreshapeClearanceMm of the object. The prism stands on the table and the hand comes straight
// down, so a link meets it exactly when the part of the link's hull below the object's top,
// seen from above, overlaps the outline: that shadow against each convex piece.
bool fingerOverObject(const HandModel& model, double spread_rad, int finger, const std::array<double, 3>& proximal_rad,
                      const Transform& palm, double height_mm, const std::vector<std::vector<Vec2>>& pieces_mm);

// Grasp height (palm frame's origin above the table, mm), from each finger's closing angle at
// its planned contact (*planned_rad): the pads' middles centred on the prism's mid-height, but
// the deepest pad no lower than kMinPadHeightMm (the fingertip reaches beyond it) and the
// knuckles clear of the object's top.
double graspHeightFor(const HandModel& model, const BarrettGeometry& geometry, const Configuration& config,
                      double object_height_mm, std::array<double, 3>* planned_rad);

// The pre-shape: each finger kPreshapeRad short of its planned angle, opened on while its links
// at the grasp pose `palm` (world from palm) would come down onto the object.
std::array<double, 3> preshapeFor(const HandModel& model, double spread_rad, const std::array<double, 3>& planned_rad,
                                  const Transform& palm, double height_mm,
                                  const std::vector<std::vector<Vec2>>& pieces_mm);

int fingerCount(const std::array<bool, 3>& on);

// ---- One trial ----

class TrialRun {
public:
  TrialRun(const Contour& contour, const Configuration& config, const TrialConditions& cond,
           const PhysicsSettings& physics, const MomentObserver& observer, const TrialFaults& faults)
      : contour_(contour), config_(config), cond_(cond), physics_(physics), observer_(observer), faults_(faults) {}

  TrialResult run();
  SlipRampResult runSlipRamp(SlipDirection direction);
  SlipRampResult runWrenchRamp(int direction);

private:
  // The protocol, phase by phase; a phase returns false when the trial stopped in it (unstable).
  void checkInputs() const;
  void setUp();
  bool settle();
  bool approach();
  bool close();
  bool lift();
  bool hold();
  bool shake();
  void measure();
  void measureForces();
  bool disturb();
  // The slow ramp of runSlipRamp along `direction`, or, when wrench_direction >= 0
  // (runWrenchRamp), along the wrench LP's in-plane direction of that index (palm frame).
  void slipRamp(SlipDirection direction, int wrench_direction, SlipRampResult* out);
  // One ramp of the disturbance phase: force (N) along `direction`, or torque (N mm) about it.
  // Returns the load resisted; false in `ok` when the trial became unstable.
  double ramp(const Vec3& direction, bool torque, bool* ok);
  void breakAwayBlockedFingers(const std::vector<std::array<double, 6>>& history, long window);

  bool stepOrStop();
  // One step; load_n and load_nm: a force and torque on the object's centre of mass.
  void step(const Vec3& load_n = Vec3::Zero(), const Vec3& load_nm = Vec3::Zero());
  bool unstable();
  bool dropped(double since_s);
  std::array<bool, 3> fingersTouching() const;
  Vec3 objectInPalm() const;
  void moment(const std::string& name);
  long steps(double s) const;
  void endPhase(int index);
  TrialResult finish();

  const Contour& contour_;
  const Configuration& config_;
  const TrialConditions& cond_;
  const PhysicsSettings& physics_;
  const MomentObserver& observer_;
  const TrialFaults& faults_;
  TrialResult r_;
  int phase_ = 1;  // index into trialPhaseNames() of the phase being stepped (set-up steps nothing)
  Clock::time_point t_phase_;  // start of the phase being stepped
  StepProfile profile_mark_;   // the engine's step profile at that start

  std::unique_ptr<Engine> engine_;
  ObjectModel object_model_;
  std::shared_ptr<const HandModel> model_;
  BarrettGeometry geometry_;
  double dt_ = 0;
  std::array<double, 3> planned_rad_{};     // proximal angle of each finger at its planned contact
  double yaw_ = 0;                          // palm yaw, drawn error included
  Vec3 above_m_, grasp_m_, lifted_m_;  // palm targets: approach start, grasp, lifted
  std::vector<HandContact> last_contacts_;
  // The outcome's window (PhysicsSettings::judge_window_s): the last samples before the judgement.
  struct JudgeSample {
    std::array<bool, 3> on{};
    double tilt_deg = 0, shift_mm = 0;
  };
  std::vector<JudgeSample> judge_ring_;
  long judge_next_ = 0;
  void sampleJudgeWindow();
  // The drive-load window: per finger, the contacts' torque about its proximal and distal axes.
  std::vector<std::array<double, 6>> load_ring_;
  std::array<double, 6> load_sum_{};
  long load_next_ = 0;
  std::array<int, 3> proximal_link_{}, distal_link_{};  // indices into Engine::linkTransforms()
  std::array<double, 3> distal_upper_rad_{};            // each distal joint's closing limit
  void sampleDriveLoads();
  // The wrench space's inputs over the hold's last kWrenchWindowS, and its LP at the hold's end.
  double grip_force_sum_ = 0;
  long grip_force_steps_ = 0;
  int wrench_fingers_ = -1;
  GripWrenchInput wrench_in_;
  GripWrench wrench_;
  void sampleWrench();
  void measureWrench();
  enum class WrenchDrives { Mechanism, MechanismExact, Hold, Closing };
  void setWrenchDrives(WrenchDrives drives, GripWrenchInput* in) const;
  double proximalHoldNm(int finger) const;
  double distalHoldNm(int finger) const;
  double last_touch_s_ = 0;
  Vec3 grasped_in_palm_;                // object centre in the palm frame at "closed"
  std::array<Vec3, 3> closed_contact_obj_{};  // per finger, object contour frame, m
  std::array<Vec3, 3> last_contact_obj_{};
  std::array<bool, 3> touched_at_close_{};
  std::array<double, 3> force_sum_{};
  long force_steps_ = 0;
  std::vector<std::array<double, 3>> force_window_;  // ring of the last kForceWindowS of finger forces
  std::array<double, 3> force_window_sum_{};
  long force_window_next_ = 0;
  std::array<double, 3> peak_force_n_{};             // largest window mean per finger, from the lift on
  Vec3 settled_m_;                                   // object centre after settling, world
  bool watch_shove_ = false;                         // approach and closing: shove_mm is tracked
  bool held_ = false;          // from the lift on: contact forces are averaged, drops watched
  bool gone_ = false;          // the object has left the hand
  int drop_phase_ = 0;         // index into trialPhaseNames() of the phase it left in
  double close_end_s_ = 0;     // the fingers stalled: the lift starts
  Vec3 lifted_in_palm_;   // object centre in the palm frame at "lifted"
  // Bounds on each proximal joint (Engine::setProximalBounds), driven by the trial. While closing, its upper bound
  // paces the fingers so that all three reach their planned contact angles together (the
  // real hand is commanded per finger; a finger arriving early would push a light object off
  // the table before the others touch it). At the stall its lower bound is set just below the
  // angle (a ratchet, of bounded strength): the real hand's worm drives are not backdrivable,
  // so a stalled finger can still close under its torque but not open; without it the thumb
  // yields to F1 + F2 and the object is rolled out of the grasp.
  std::array<double, 3> guide_rate_radps_{}, guide_start_rad_{}, joint_lower_rad_{}, joint_upper_rad_{}, torque_nm_{};
  std::array<double, 3> ratchet_catch_rad_{};  // each proximal ratchet's angle (engageRatchets)
  bool guides_ = false, ratchet_ = false;
  double close_start_s_ = 0;
  void startGuides(const std::array<double, 3>& planned_rad, double velocity_radps);
  std::array<double, 3> closingTorques(const std::array<double, 3>& planned_rad) const;
  void advanceGuides(double closing_s);
  void engageRatchets();
};

}  // namespace gripsim::physics::detail
