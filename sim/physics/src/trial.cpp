// One physics trial (docs/design.md §Trial protocol): settle, approach, close under
// torque control, lift, hold, shake; every measure of thesis 7.3.1 recorded on the way. The
// protocol is engine-neutral: it runs on any Engine (engine.hpp; PhysicsSettings::engine).
#include "gripsim/physics/trial.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <random>
#include <sstream>

#include "gripsim/error.hpp"
#include "gripsim/physics/engine.hpp"
#include "gripsim/physics/grip_wrench.hpp"
#include "gripsim/physics/hand_model.hpp"
#include "gripsim/physics/object_model.hpp"
#include "gripsim/physics/trial_fields.hpp"
#include "gripsim/polygon.hpp"
#include "gripsim/units.hpp"

namespace gripsim::physics {

const char* statusName(TrialStatus s) {
  switch (s) {
    case TrialStatus::Success: return "success";
    case TrialStatus::Failure: return "failure";
    case TrialStatus::Unstable: return "unstable";
  }
  return "unknown";
}

const char* outcomeName(TrialOutcome o) {
  switch (o) {
    case TrialOutcome::Clean: return "clean";
    case TrialOutcome::Held: return "held";
    case TrialOutcome::Dropped: return "dropped";
    case TrialOutcome::Unstable: return "unstable";
  }
  return "unknown";
}

const std::array<const char*, 8>& trialPhaseNames() {
  static const std::array<const char*, 8> names = {"setup", "settle", "approach", "close",
                                                   "lift",  "hold",   "shake",    "disturb"};
  return names;
}

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kRigid = std::numeric_limits<double>::infinity();  // Engine::setProximalBounds
const btVector3 kAtRest(0, 0, 0);  // a palm target's feed-forward velocity

// Protocol constants (s, mm, rad/s): short phases keep a trial near 1.7 simulated seconds
// (hold 0.5 s; the disturbance phase adds up to 4.2 s).
constexpr double kSettleS = 0.02;            // the object is placed at rest: a few steps suffice
constexpr double kApproachHeightMm = 40;     // the open hand starts this far above the grasp height
constexpr double kApproachS = 0.12;
constexpr double kApproachRestS = 0.04;
constexpr double kCloseMinS = 0.1, kCloseMaxS = 1.2;
constexpr double kStallRad = 0.01, kStallS = 0.04;  // all proximal joints moved less than this, this long
constexpr double kLiftS = 0.4;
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

// The parsed hand is immutable and shared by every trial of the process.
std::shared_ptr<const HandModel> cachedHand(const std::string& urdf) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const HandModel>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[urdf];
  if (!slot) slot = std::make_shared<const HandModel>(loadHandModel(urdf));
  return slot;
}

// The convex partition of the last contour this thread used (a campaign runs many trials of
// one shape in a row; the partition of a 300-vertex outline costs milliseconds).
const std::vector<std::vector<Vec2>>& cachedPartition(const Contour& c) {
  thread_local std::vector<Vec2> key;
  thread_local std::vector<std::vector<Vec2>> pieces;
  if (key != c.vertices || pieces.empty()) {
    pieces = collisionPieces(c.vertices, ObjectModel{}.outline_tolerance_mm);
    key = c.vertices;
  }
  return pieces;
}

// Palm-frame z (mm) of each finger's proximal axis: the URDF joint chain from the palm at
// q = 0 (spread joints turn about the palm normal and leave it unchanged).
std::array<double, 3> knuckleHeightsMm(const HandModel& model) {
  const std::vector<btTransform> frames = linkFramesInPalm(model, 0, {});
  std::array<double, 3> out{};
  for (int f = 0; f < 3; ++f) {
    const HandModel::Joint& j = model.joints[model.jointIndex(kProximalJointNames[f])];
    out[f] = (frames[model.linkIndex(j.parent)] * j.origin).getOrigin().z() / kMmToM;
  }
  return out;
}

// Proximal angle at which finger f's pad meets its planned contact, from the planar finger
// kinematics (docs/design.md §Barrett geometry); clamped to the joint range.
double contactProximalAngle(const BarrettGeometry& g, const Configuration& cfg, int f) {
  const FingerLine line = fingerLine(g, f, cfg.spread_rad);
  const Vec2 c = cfg.palm.toPalm(cfg.contacts_mm[f]);
  // The pad surface lies pad_thickness ahead of the link axis, along the push.
  const double reach = g.pad_thickness_mm - (c - line.knuckle_mm).dot(line.push);
  double lo = 0, hi = g.proximal_max_rad;  // tipReach falls as the finger closes
  if (reach >= g.tipReach(lo)) return lo;
  if (reach <= g.tipReach(hi)) return hi;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g.tipReach(mid) > reach ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Depth of the pad's middle below the proximal axis (mm) at proximal angle q.
double padDepthMm(const BarrettGeometry& g, double q) {
  return g.proximal_mm * std::sin(q) + g.distal_mm * std::sin(q + g.distal_offset_rad + g.distal_coupling * q);
}

std::array<double, 16> columnMajorMm(const btTransform& t) {
  std::array<double, 16> m{};
  const btMatrix3x3& b = t.getBasis();
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) m[c * 4 + r] = b[r][c];
  for (int r = 0; r < 3; ++r) m[12 + r] = t.getOrigin()[r] / kMmToM;
  m[15] = 1;
  return m;
}

// Whether finger f's links, at the grasp pose with these proximal angles, come within
// kPreshapeClearanceMm of the object. The prism stands on the table and the hand comes straight
// down, so a link meets it exactly when the part of the link's hull below the object's top,
// seen from above, overlaps the outline: that shadow against each convex piece.
bool fingerOverObject(const HandModel& model, double spread_rad, int finger, const std::array<double, 3>& proximal_rad,
                      const btTransform& palm, double height_mm, const std::vector<std::vector<Vec2>>& pieces_mm) {
  const std::vector<btTransform> frames = linkFramesInPalm(model, spread_rad, proximal_rad);
  const double top_m = (height_mm + kPreshapeClearanceMm) * kMmToM;
  for (const char* joint : {kProximalJointNames[finger], kDistalJointNames[finger]}) {
    const int link_index = model.linkIndex(model.joints[model.jointIndex(joint)].child);
    const HandModel::Link& link = model.links[link_index];
    if (!link.collision) continue;
    const btTransform t = palm * frames[link_index] * link.collision_origin;
    std::vector<btVector3> v;
    for (const auto& p : link.collision->vertices_m) v.push_back(t * btVector3(p[0], p[1], p[2]));
    std::vector<Vec2> shadow_mm;
    auto add = [&](const btVector3& p) { shadow_mm.emplace_back(p.x() / kMmToM, p.y() / kMmToM); };
    for (const btVector3& p : v)
      if (p.z() <= top_m) add(p);
    for (const auto& tri : link.collision->triangles)
      for (int e = 0; e < 3; ++e) {
        const btVector3 &a = v[tri[e]], &b = v[tri[(e + 1) % 3]];
        if ((a.z() - top_m) * (b.z() - top_m) < 0) add(a + (b - a) * ((top_m - a.z()) / (b.z() - a.z())));
      }
    if (shadow_mm.empty()) continue;
    const std::vector<Vec2> shadow = convexHull(shadow_mm);
    for (const auto& piece : pieces_mm)
      if (convexPolygonsWithin(shadow, piece, kPreshapeClearanceMm)) return true;
  }
  return false;
}

// Grasp height (palm frame's origin above the table, mm), from each finger's closing angle at
// its planned contact (*planned_rad): the pads' middles centred on the prism's mid-height, but
// the deepest pad no lower than kMinPadHeightMm (the fingertip reaches beyond it) and the
// knuckles clear of the object's top.
double graspHeightFor(const HandModel& model, const BarrettGeometry& geometry, const Configuration& config,
                      double object_height_mm, std::array<double, 3>* planned_rad) {
  const auto knuckle_z = knuckleHeightsMm(model);
  double lowest_mm = std::numeric_limits<double>::infinity(), highest_mm = -lowest_mm, z_min_mm = 0;
  for (int f = 0; f < 3; ++f) {
    (*planned_rad)[f] = contactProximalAngle(geometry, config, f);
    const double pad_below_palm_mm = padDepthMm(geometry, (*planned_rad)[f]) - knuckle_z[f];
    lowest_mm = std::min(lowest_mm, -pad_below_palm_mm);
    highest_mm = std::max(highest_mm, -pad_below_palm_mm);
    z_min_mm = std::max({z_min_mm, object_height_mm + kTopClearanceMm - knuckle_z[f],
                         kMinPadHeightMm + pad_below_palm_mm});
  }
  return std::max(object_height_mm / 2 - (lowest_mm + highest_mm) / 2, z_min_mm);
}

// The pre-shape: each finger kPreshapeRad short of its planned angle, opened on while its links
// at the grasp pose `palm` (world from palm) would come down onto the object.
std::array<double, 3> preshapeFor(const HandModel& model, double spread_rad, const std::array<double, 3>& planned_rad,
                                  const btTransform& palm, double height_mm,
                                  const std::vector<std::vector<Vec2>>& pieces_mm) {
  std::array<double, 3> preshape{};
  for (int f = 0; f < 3; ++f) {
    preshape[f] = std::max(0.0, planned_rad[f] - kPreshapeRad);
    while (preshape[f] > 0 && fingerOverObject(model, spread_rad, f, preshape, palm, height_mm, pieces_mm))
      preshape[f] = std::max(0.0, preshape[f] - kPreshapeStepRad);
  }
  return preshape;
}

int fingerCount(const std::array<bool, 3>& on) { return int(on[0]) + int(on[1]) + int(on[2]); }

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
  double ramp(const btVector3& direction, bool torque, bool* ok);
  void breakAwayBlockedFingers(const std::vector<std::array<double, 6>>& history, long window);

  bool stepOrStop();
  // One step; load_n and load_nm: a force and torque on the object's centre of mass.
  void step(const btVector3& load_n = btVector3(0, 0, 0), const btVector3& load_nm = btVector3(0, 0, 0));
  bool unstable();
  bool dropped(double since_s);
  std::array<bool, 3> fingersTouching() const;
  btVector3 objectInPalm() const;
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
  btVector3 above_m_, grasp_m_, lifted_m_;  // palm targets: approach start, grasp, lifted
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
  btVector3 grasped_in_palm_;           // object centre in the palm frame at "closed"
  std::array<btVector3, 3> closed_contact_obj_{};  // per finger, object contour frame, m
  std::array<btVector3, 3> last_contact_obj_{};
  std::array<bool, 3> touched_at_close_{};
  std::array<double, 3> force_sum_{};
  long force_steps_ = 0;
  std::vector<std::array<double, 3>> force_window_;  // ring of the last kForceWindowS of finger forces
  std::array<double, 3> force_window_sum_{};
  long force_window_next_ = 0;
  std::array<double, 3> peak_force_n_{};             // largest window mean per finger, from the lift on
  btVector3 settled_m_;                              // object centre after settling, world
  bool watch_shove_ = false;                         // approach and closing: shove_mm is tracked
  bool held_ = false;          // from the lift on: contact forces are averaged, drops watched
  bool gone_ = false;          // the object has left the hand
  int drop_phase_ = 0;         // index into trialPhaseNames() of the phase it left in
  double close_end_s_ = 0;     // the fingers stalled: the lift starts
  btVector3 lifted_in_palm_;   // object centre in the palm frame at "lifted"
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

// Torques whose pad forces balance in the plan (thesis 2.3's force directions): F1 and F2 push
// equally at the spread angle to the thumb line, so the thumb must push 2 cos(spread) times
// as hard; each force is its torque over the pad's depth below the knuckle (the lever of a
// horizontal push). At spread 0 this is thumb_torque = 2 finger_torque (docs/toolchain.md §Bullet
// drives); unbalanced torques shove a light object across the table before the ratchets engage.
std::array<double, 3> TrialRun::closingTorques(const std::array<double, 3>& planned_rad) const {
  std::array<double, 3> lever_mm{};
  for (int f = 0; f < 3; ++f) lever_mm[f] = std::max(kMinLeverMm, padDepthMm(geometry_, planned_rad[f]));
  const double ref_mm = std::max(lever_mm[0], lever_mm[1]);
  const double f1_f2_n = physics_.finger_torque_nm / (ref_mm * kMmToM);  // each of F1, F2
  const double thumb_ratio = physics_.thumb_torque_nm / (2 * physics_.finger_torque_nm);
  const double thumb_n = f1_f2_n * 2 * std::cos(config_.spread_rad) * thumb_ratio;
  return {f1_f2_n * lever_mm[0] * kMmToM, f1_f2_n * lever_mm[1] * kMmToM,
          std::max(kMinThumbShare * physics_.finger_torque_nm, thumb_n * lever_mm[2] * kMmToM)};
}

void TrialRun::startGuides(const std::array<double, 3>& planned_rad, double velocity_radps) {
  std::array<double, 3> travel{};
  for (int f = 0; f < 3; ++f) {
    guide_start_rad_[f] = engine_->proximalAngle(f);
    travel[f] = std::max(0.0, planned_rad[f] + kGuideOvershootRad - guide_start_rad_[f]);
  }
  const double slowest = std::max(1e-9, *std::max_element(travel.begin(), travel.end()));
  for (int f = 0; f < 3; ++f) {
    const HandModel::Joint& j = model_->joints[model_->jointIndex(kProximalJointNames[f])];
    joint_lower_rad_[f] = j.lower_rad;
    joint_upper_rad_[f] = j.upper_rad;
    guide_rate_radps_[f] = velocity_radps * travel[f] / slowest;
    engine_->setProximalBounds(f, joint_lower_rad_[f], engine_->proximalAngle(f), kRigid);
  }
  guides_ = true;
}

// At the stall the guides become ratchets, engaged once: a ratchet that kept following the
// angle locked in every squeeze of the lift and the shake (pad forces 25-80 % above the
// motors' in a 5 s hold, test_trial BoundedForcesFollowTheMotorTorques).
void TrialRun::engageRatchets() {
  ratchet_ = true;
  for (int f = 0; f < 3; ++f) {
    ratchet_catch_rad_[f] = engine_->proximalAngle(f) - kRatchetBacklashRad;
    engine_->setProximalBounds(f, ratchet_catch_rad_[f], joint_upper_rad_[f], kRatchetTorqueFactor * torque_nm_[f]);
  }
}

void TrialRun::advanceGuides(double closing_s) {
  if (!guides_ || ratchet_) return;
  for (int f = 0; f < 3; ++f)
    engine_->setProximalBounds(f, joint_lower_rad_[f],
                               std::min(joint_upper_rad_[f], guide_start_rad_[f] + guide_rate_radps_[f] * closing_s),
                               kRigid);
}

btVector3 TrialRun::objectInPalm() const {
  return engine_->palmTransform().inverse() * engine_->objectTransform().getOrigin();
}

void TrialRun::moment(const std::string& name) {
  if (!observer_) return;
  TrialMoment m;
  m.name = name;
  m.time_s = engine_->timeS();
  m.bodies.push_back({"table", columnMajorMm(engine_->tableTransform())});
  m.bodies.push_back({"object", columnMajorMm(engine_->objectContourFrame())});
  for (const auto& [link, t] : engine_->linkTransforms()) m.bodies.push_back({link, columnMajorMm(t)});
  for (const auto& c : last_contacts_)
    m.contacts.push_back({c.point_world.x() / kMmToM, c.point_world.y() / kMmToM, c.point_world.z() / kMmToM,
                          c.normal_force.x(), c.normal_force.y(), c.normal_force.z()});
  observer_(m);
}

bool TrialRun::unstable() {
  const btVector3 p = engine_->objectTransform().getOrigin(), v = engine_->objectLinearVelocity(),
                  w = engine_->objectAngularVelocity();
  const btVector3 palm = engine_->palmTransform().getOrigin();
  std::ostringstream why;
  if (!std::isfinite(p.length2() + v.length2() + w.length2() + palm.length2()))
    why << "non-finite object or palm state";
  else if (v.length() > kMaxSpeedMps)
    why << "object speed " << v.length() << " m/s";
  else if (w.length() > kMaxSpinRadps)
    why << "object spin " << w.length() << " rad/s";
  else if (std::abs(p.x()) > 2 || std::abs(p.y()) > 2 || p.z() < -0.1 || p.z() > 2)
    why << "object left the scene";
  else
    for (int f = 0; f < 3; ++f)
      if (!std::isfinite(engine_->proximalAngle(f))) why << "non-finite finger angle";
  if (why.str().empty()) return false;
  r_.outcome = TrialOutcome::Unstable;
  r_.status = TrialStatus::Unstable;
  r_.success = false;
  r_.unstable_reason = why.str() + " during " + trialPhaseNames()[static_cast<std::size_t>(phase_)] + " at step " +
                       std::to_string(engine_->steps());
  return true;
}

void TrialRun::step(const btVector3& load_n, const btVector3& load_nm) {
  advanceGuides(engine_->timeS() + dt_ - close_start_s_);
  engine_->step(load_n, load_nm);
  if (engine_->steps() == faults_.nan_object_velocity_at_step)
    engine_->setObjectLinearVelocity(btVector3(btScalar(kNaN), 0, 0));
  last_contacts_ = engine_->handContacts();
  // Each finger's contact: the force-weighted centre of its contact points, object frame.
  std::array<double, 3> force{};
  std::array<btVector3, 3> centre{btVector3(0, 0, 0), btVector3(0, 0, 0), btVector3(0, 0, 0)};
  const btTransform contour_from_world = engine_->objectContourFrame().inverse();
  for (const auto& c : last_contacts_) {
    force[c.finger] += c.normal_n;
    centre[c.finger] += contour_from_world * c.point_world * btScalar(c.normal_n);
  }
  for (int f = 0; f < 3; ++f)
    if (force[f] > 0) {
      last_contact_obj_[f] = centre[f] / btScalar(force[f]);
    }
  if (!last_contacts_.empty()) last_touch_s_ = engine_->timeS();
  if (held_) {
    for (int f = 0; f < 3; ++f) force_sum_[f] += force[f];
    ++force_steps_;
    // The window mean of each finger's force (a step's impulse alone is noisy).
    auto& slot = force_window_[static_cast<std::size_t>(force_window_next_++ % long(force_window_.size()))];
    for (int f = 0; f < 3; ++f) {
      force_window_sum_[f] += force[f] - slot[f];
      slot[f] = force[f];
      if (force_window_next_ >= long(force_window_.size()))
        peak_force_n_[f] = std::max(peak_force_n_[f], force_window_sum_[f] / double(force_window_.size()));
    }
  }
  if (held_) {
    sampleJudgeWindow();
    sampleDriveLoads();
  }
  if (watch_shove_)
    r_.shove_mm = std::max(r_.shove_mm, double((engine_->objectTransform().getOrigin() - settled_m_).length()) / kMmToM);
}

// The outcome's inputs at this step, into the judge window's ring.
void TrialRun::sampleJudgeWindow() {
  JudgeSample& js = judge_ring_[static_cast<std::size_t>(judge_next_++ % long(judge_ring_.size()))];
  js.on = fingersTouching();
  const btVector3 obj_up = engine_->objectTransform().getBasis().getColumn(2);
  const btVector3 palm_up = engine_->palmTransform().getBasis().getColumn(2);
  js.tilt_deg = std::acos(std::clamp<double>(obj_up.dot(palm_up), -1, 1)) * 180 / kPi;
  js.shift_mm = (objectInPalm() - grasped_in_palm_).length() / kMmToM;
}

// Each finger's contacts' torque on its proximal and distal joints at this step (the force on
// the finger about the joint's axis: the transpose of the finger's Jacobian at each contact),
// into the drive-load window's ring: {proximal F1..F3, distal F1..F3}, N m.
void TrialRun::sampleDriveLoads() {
  std::array<double, 6> load{};
  if (!last_contacts_.empty()) {
    const auto links = engine_->linkTransforms();
    for (const auto& c : last_contacts_) {
      // A URDF joint's frame is its child link's frame; the axis is in it. A distal contact
      // loads both joints, a proximal one the proximal joint only, any other link (a
      // knuckle) neither.
      if (c.segment == FingerSegment::Other) continue;
      for (int k = 0; k < (c.segment == FingerSegment::Distal ? 2 : 1); ++k) {
        const int link = k == 0 ? proximal_link_[c.finger] : distal_link_[c.finger];
        const btTransform& t = links[static_cast<std::size_t>(link)].second;
        const btVector3 axis = t.getBasis() * model_->joints[static_cast<std::size_t>(link - 1)].axis;
        load[static_cast<std::size_t>(3 * k + c.finger)] +=
            (c.point_world - t.getOrigin()).cross(-c.normal_force).dot(axis);
      }
    }
  }
  auto& slot = load_ring_[static_cast<std::size_t>(load_next_++ % long(load_ring_.size()))];
  for (std::size_t i = 0; i < 6; ++i) {
    load_sum_[i] += load[i] - slot[i];
    slot[i] = load[i];
  }
  if (load_next_ < long(load_ring_.size())) return;
  for (int f = 0; f < 3; ++f) {
    // What the joint's drive holds against opening: the proximal motor's torque and its
    // ratchet's; the distal servo kDistalHoldTorques closing torques, once broken away one.
    const double proximal_hold = proximalHoldNm(f);
    const double distal_hold = distalHoldNm(f);
    const double n = double(load_ring_.size());
    const double ratio = std::max(std::abs(load_sum_[static_cast<std::size_t>(f)]) / n / proximal_hold,
                                  std::abs(load_sum_[static_cast<std::size_t>(3 + f)]) / n / distal_hold);
    r_.drive_load_ratio = std::max(r_.drive_load_ratio, ratio);
  }
}

double TrialRun::proximalHoldNm(int f) const { return (1 + kRatchetTorqueFactor) * torque_nm_[f]; }
double TrialRun::distalHoldNm(int f) const {
  return (engine_->brokenAway(f) ? 1 : kDistalHoldTorques) * torque_nm_[f];
}

// One step of the hold's last kWrenchWindowS: its total normal force into the grip force's
// mean; its contacts, the hand's joint axes and the object's pose when no later step of the
// window has had fewer fingers on the object.
void TrialRun::sampleWrench() {
  double total = 0;
  for (const auto& c : last_contacts_) total += c.normal_n;
  grip_force_sum_ += total;
  ++grip_force_steps_;
  const int fingers = fingerCount(fingersTouching());
  if (fingers < wrench_fingers_ || last_contacts_.empty()) return;
  wrench_fingers_ = fingers;
  GripWrenchInput& in = wrench_in_;
  auto v3 = [](const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); };
  in.contacts.clear();
  for (const auto& c : last_contacts_) {
    if (!(c.normal_n > 0)) continue;
    WrenchContact w;
    w.finger = c.finger;
    w.segment = c.segment;
    w.point_m = v3(c.point_world);
    w.normal = v3(c.normal_force) / c.normal_n;
    in.contacts.push_back(w);
  }
  const auto links = engine_->linkTransforms();
  for (int f = 0; f < 3; ++f)
    for (int k = 0; k < 2; ++k) {
      // As sampleDriveLoads: a URDF joint's frame is its child link's frame; the axis is in it.
      const int link = k == 0 ? proximal_link_[f] : distal_link_[f];
      const btTransform& t = links[static_cast<std::size_t>(link)].second;
      WrenchJoint& j = k == 0 ? in.proximal[static_cast<std::size_t>(f)] : in.distal[static_cast<std::size_t>(f)];
      j.origin_m = v3(t.getOrigin());
      j.axis = v3(t.getBasis() * model_->joints[static_cast<std::size_t>(link - 1)].axis);
    }
  in.com_m = v3(engine_->objectTransform().getOrigin());
  const btMatrix3x3 palm = engine_->palmTransform().getBasis();
  in.plane_x = v3(palm.getColumn(0));
  in.plane_y = v3(palm.getColumn(1));
}

// The drives' bounds in the wrench LP (grip_wrench.hpp's WrenchJoint). Mechanism, the default:
// each proximal joint is a stalled torque-limited motor pushing its closing torque T, with the
// ratchet behind it (kRatchetBacklashRad below the stall angle, strength kRatchetTorqueFactor T):
// it pushes T, and holds up to (1 + kRatchetTorqueFactor) T only when it is on its catch at the
// end of the hold (within kOnCatchRad), or when the load moves the object into the finger and
// backdrives it onto the catch. The distal joint is a position servo on the mimic relation
// holding kDistalHoldTorques T in either sense; once broken away a torque-limited motor pushing
// T. A push is T within the factor kJamRatio either way, the allowance the jam rule makes for
// the solver's tolerance on a drive's bound (and the links' own weight loads the joints too);
// MechanismExact, for comparison, the pushes exactly T. Hold (the first version): every joint's load within
// its hold in either sense, as if every finger could push with what its ratchet holds. Closing:
// every joint within T in either sense.
void TrialRun::setWrenchDrives(WrenchDrives drives, GripWrenchInput* in) const {
  for (int f = 0; f < 3; ++f) {
    WrenchJoint& p = in->proximal[static_cast<std::size_t>(f)];
    WrenchJoint& d = in->distal[static_cast<std::size_t>(f)];
    p.push_nm = d.push_nm = kNaN;
    p.ratchet = d.ratchet = false;
    switch (drives) {
      case WrenchDrives::Mechanism:
      case WrenchDrives::MechanismExact:
        p.push_nm = torque_nm_[f];
        p.hold_nm = proximalHoldNm(f);
        p.push_tolerance = drives == WrenchDrives::Mechanism ? kJamRatio : 1.0;
        // A finger already on its catch at the end of the hold holds under any load.
        p.ratchet = engine_->proximalAngle(f) > ratchet_catch_rad_[f] + kOnCatchRad;
        d.hold_nm = distalHoldNm(f);
        if (engine_->brokenAway(f)) {
          d.push_nm = torque_nm_[f];
          d.push_tolerance = p.push_tolerance;
        }
        break;
      case WrenchDrives::Hold:
        p.hold_nm = proximalHoldNm(f);
        d.hold_nm = distalHoldNm(f);
        break;
      case WrenchDrives::Closing:
        p.hold_nm = d.hold_nm = torque_nm_[f];
        break;
    }
  }
}

// The wrench space's LPs at the end of the hold (TrialResult::wrench_force_n).
void TrialRun::measureWrench() {
  if (gone_ || grip_force_steps_ == 0) {
    r_.wrench_note = "the object was not in the hand at the end of the hold";
    return;
  }
  r_.grip_force_n = grip_force_sum_ / double(grip_force_steps_);
  GripWrenchInput& in = wrench_in_;
  in.mass_kg = object_model_.mass.mass_kg;
  in.gravity_mps2 = Eigen::Vector3d(0, 0, -kGravityMps2);
  in.mu = cond_.mu;
  setWrenchDrives(WrenchDrives::Mechanism, &in);
  wrench_ = gripWrench(in);
  const GripWrench& w = wrench_;
  if (w.weakest_direction >= 0 && std::isfinite(w.force_n))
    r_.wrench_weakest_deg = 360.0 * w.weakest_direction / double(in.directions);
  r_.wrench_force_n = w.force_n;
  r_.wrench_torque_nmm = w.torque_nmm;
  r_.wrench_note = w.note;
  const double friction_n = cond_.mu * r_.grip_force_n;
  r_.wrench_force_ratio = friction_n > 0 ? w.force_n / friction_n : kNaN;
  if (!(friction_n > 0) && r_.wrench_note.empty()) r_.wrench_note = "no friction force (mu or grip force 0)";
}

// After closing: the object has left the hand (too far from its grasped pose in the palm, or
// untouched for a while). Also records the first slip.
bool TrialRun::dropped(double since_s) {
  const double shift_mm = (objectInPalm() - grasped_in_palm_).length() / kMmToM;
  if (shift_mm > kSlipMm && r_.slip_time_s < 0) r_.slip_time_s = engine_->timeS();
  const bool gone = shift_mm > kDropMm || engine_->timeS() - std::max(last_touch_s_, since_s) > kLostContactS;
  if (gone && r_.drop_time_s < 0) {
    r_.drop_time_s = engine_->timeS();
    drop_phase_ = phase_;
  }
  return gone;
}

// The one place the world is stepped: one step, then the watchdog; true when the trial stops
// there (unstable). Once the object is held it also watches for the drop that ends the phases.
bool TrialRun::stepOrStop() {
  step();
  if (unstable()) return true;
  if (held_) gone_ = dropped(close_end_s_);
  return false;
}

long TrialRun::steps(double s) const { return std::max(1L, std::lround(s / dt_)); }

void TrialRun::endPhase(int index) {
  const auto now = Clock::now();
  r_.phase_wall_s[index] = std::chrono::duration<double>(now - t_phase_).count();
  t_phase_ = now;
  const StepProfile profile = engine_->stepProfile();
  r_.phase_profile[index] = profile - profile_mark_;
  profile_mark_ = profile;
  phase_ = std::min(index + 1, 7);
}

TrialResult TrialRun::finish() {
  r_.steps = engine_->steps();
  r_.simulated_s = engine_->timeS();
  return r_;
}

std::array<bool, 3> TrialRun::fingersTouching() const {
  std::array<bool, 3> on{};
  for (const auto& c : last_contacts_) on[c.finger] = true;
  return on;
}

TrialResult TrialRun::run() {
  const auto t_setup = Clock::now();
  checkInputs();
  setUp();
  t_phase_ = Clock::now();
  r_.phase_wall_s[0] = std::chrono::duration<double>(t_phase_ - t_setup).count();
  if (settle() && approach() && close() && lift() && hold() && shake()) {
    measure();
    disturb();
  }
  return finish();
}

SlipRampResult TrialRun::runSlipRamp(SlipDirection direction) {
  SlipRampResult out;
  checkInputs();
  setUp();
  t_phase_ = Clock::now();
  if (settle() && approach() && close() && lift() && hold()) slipRamp(direction, -1, &out);
  out.trial = finish();
  return out;
}

SlipRampResult TrialRun::runWrenchRamp(int direction) {
  SlipRampResult out;
  checkInputs();
  if (direction < 0 || direction >= GripWrenchInput{}.directions)
    throw InputError("trial", "wrench direction must be in [0, " + std::to_string(GripWrenchInput{}.directions) + ")");
  setUp();
  t_phase_ = Clock::now();
  if (settle() && approach() && close() && lift() && hold()) slipRamp(SlipDirection::PalmPlusX, direction, &out);
  out.trial = finish();
  return out;
}

void TrialRun::checkInputs() const {
  if (const std::string p = physics_.validate(); !p.empty()) throw InputError("physics settings", p);
  if (const ParamProblem p = conditionsProblem(cond_); !p.empty()) throw InputError("trial", p.text());  // trial_fields
}

// The world, the object on the table, the drawn positioning error, and the open hand above
// the grasp pose.
void TrialRun::setUp() {
  model_ = cachedHand(physics_.hand_urdf.empty() ? defaultHandUrdf() : physics_.hand_urdf);
  dt_ = physics_.time_step_s;
  ObjectModel& om = object_model_;
  om.height_mm = physics_.object_height_mm;
  om.mass = prismMassProperties(contour_.vertices, om.height_mm, physics_.base_mass_kg * cond_.weight);
  r_.object_height_mm = om.height_mm;
  r_.object_mass_kg = om.mass.mass_kg;
  om.pieces_mm = cachedPartition(contour_);
  r_.wrench_note = "the trial stopped before the end of the hold";
  EngineSetup setup;
  setup.hand = model_.get();
  setup.geometry = geometry_;
  setup.object = &om;
  setup.mu = cond_.mu;
  setup.pad_torsion_m = padTorsionM(cond_.mu, physics_.pad_patch_radius_mm * kMmToM);
  setup.time_step_s = dt_;
  setup.solver_iterations = physics_.solver_iterations;
  setup.gravity_mps2 = kGravityMps2;
  engine_ = makeEngine(physics_.engine, setup);
  for (int f = 0; f < 3; ++f) {  // hand_model.hpp: joints[i] has child links[i + 1]
    proximal_link_[f] = model_->jointIndex(kProximalJointNames[f]) + 1;
    distal_link_[f] = model_->jointIndex(kDistalJointNames[f]) + 1;
  }

  // Positioning error: every draw comes from the trial's seed, always in the same order.
  std::mt19937_64 rng(cond_.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double ex = normal(rng) * cond_.pos_error_mm, ey = normal(rng) * cond_.pos_error_mm;
  const double eyaw = normal(rng) * cond_.yaw_error_deg * kPi / 180;
  r_.applied_palm_offset_mm = std::hypot(ex, ey);
  r_.applied_yaw_offset_deg = eyaw * 180 / kPi;

  const double z_palm_mm = graspHeightFor(*model_, geometry_, config_, om.height_mm, &planned_rad_);
  const Vec2 centre_mm = config_.palm.centre_mm + Vec2(ex, ey);
  yaw_ = config_.palm.yaw_rad + eyaw;
  grasp_m_ = btVector3(btScalar(centre_mm.x() * kMmToM), btScalar(centre_mm.y() * kMmToM),
                       btScalar(z_palm_mm * kMmToM));
  above_m_ = grasp_m_ + btVector3(0, 0, btScalar(kApproachHeightMm * kMmToM));

  const btTransform palm(btQuaternion(btVector3(0, 0, 1), btScalar(yaw_)), grasp_m_);
  const std::array<double, 3> preshape =
      preshapeFor(*model_, config_.spread_rad, planned_rad_, palm, om.height_mm, om.pieces_mm);
  engine_->placePalm(above_m_, yaw_, config_.spread_rad, preshape);
}

// Settle the object on the table, hand waiting above. Until the fingers close nothing
// touches the hand, and the object merely rests: a few solver iterations do.
bool TrialRun::settle() {
  engine_->setSolverIterations(std::min(kIdleSolverIterations, physics_.solver_iterations));
  for (long i = 0; i < steps(kSettleS); ++i)
    if (stepOrStop()) return false;
  endPhase(1);
  settled_m_ = engine_->objectTransform().getOrigin();
  watch_shove_ = true;
  return true;
}

// Straight down onto the grasp height, then let the mount come to rest.
bool TrialRun::approach() {
  const long n = steps(kApproachS);
  const btVector3 v = (grasp_m_ - above_m_) / btScalar(kApproachS);
  for (long i = 1; i <= n; ++i) {
    engine_->setPalmTarget(above_m_ + (grasp_m_ - above_m_) * btScalar(double(i) / n), yaw_, v);
    if (stepOrStop()) return false;
  }
  engine_->setPalmTarget(grasp_m_, yaw_, kAtRest);
  for (long i = 0; i < steps(kApproachRestS); ++i)
    if (stepOrStop()) return false;
  endPhase(2);
  moment("before_closing");
  return true;
}

// The TorqueSwitch: a finger whose proximal link touches the object and has stopped, while its
// distal link touches nothing, breaks away (hand_model.hpp). Every finger, the thumb too.
void TrialRun::breakAwayBlockedFingers(const std::vector<std::array<double, 6>>& history, long window) {
  std::array<bool, 3> proximal_on{}, distal_on{};
  for (const auto& c : last_contacts_) {
    if (c.segment == FingerSegment::Proximal) proximal_on[c.finger] = true;
    if (c.segment == FingerSegment::Distal) distal_on[c.finger] = true;
  }
  const auto& now = history.back();
  const auto& then = history[history.size() - 1 - static_cast<std::size_t>(window)];
  for (int f = 0; f < 3; ++f)
    if (!engine_->brokenAway(f) && proximal_on[f] && !distal_on[f] && std::abs(now[f] - then[f]) < kStallRad)
      engine_->breakAway(f);
}

// Close under torque control until every finger has stalled, then record where the contacts
// landed (contour frame) against the plan.
bool TrialRun::close() {
  engine_->setSolverIterations(physics_.solver_iterations);
  close_start_s_ = engine_->timeS();
  startGuides(planned_rad_, physics_.close_velocity_radps);
  torque_nm_ = closingTorques(planned_rad_);
  engine_->closeFingers(physics_.close_velocity_radps, torque_nm_);
  // Stalled: every proximal and distal angle has moved less than kStallRad over the last
  // kStallS (joint velocities chatter at contact; the angles settle).
  const long window = steps(kStallS);
  std::vector<std::array<double, 6>> history;
  for (long i = 0; i < steps(kCloseMaxS); ++i) {
    if (stepOrStop()) return false;
    history.push_back({engine_->proximalAngle(0), engine_->proximalAngle(1), engine_->proximalAngle(2),
                       engine_->distalAngle(0), engine_->distalAngle(1), engine_->distalAngle(2)});
    if (static_cast<long>(history.size()) <= window) continue;
    breakAwayBlockedFingers(history, window);
    if (i * dt_ < kCloseMinS) continue;
    const auto& then = history[history.size() - 1 - window];
    bool still = true;
    for (int k = 0; k < 6; ++k) still = still && std::abs(history.back()[k] - then[k]) < kStallRad;
    if (still) break;
  }
  endPhase(3);
  watch_shove_ = false;
  engageRatchets();
  grasped_in_palm_ = objectInPalm();
  touched_at_close_ = fingersTouching();
  for (int f = 0; f < 3; ++f) {
    closed_contact_obj_[f] = last_contact_obj_[f];
    const Vec2 landed(closed_contact_obj_[f].x() / kMmToM, closed_contact_obj_[f].y() / kMmToM);
    r_.contact_error_mm[f] = touched_at_close_[f] ? (landed - config_.contacts_mm[f]).norm() : kNaN;
  }
  moment("closed");
  return true;
}

// Lift by lift_mm at a steady speed. Half-cosine profile: no velocity step (a step jerks the
// object out of the grasp); peak acceleration lift * pi^2 / (2 T^2), 3.1 m/s^2 for 100 mm in 0.4 s.
bool TrialRun::lift() {
  close_end_s_ = engine_->timeS();
  last_touch_s_ = std::max(last_touch_s_, close_end_s_);
  held_ = true;
  force_window_.assign(static_cast<std::size_t>(steps(kForceWindowS)), {0.0, 0.0, 0.0});
  judge_ring_.assign(static_cast<std::size_t>(physics_.judge_window_s > 0 ? steps(physics_.judge_window_s) : 1),
                     JudgeSample{});
  load_ring_.assign(static_cast<std::size_t>(steps(kDriveLoadWindowS)), {});
  const double lift_m = physics_.lift_mm * kMmToM, T = kLiftS;
  const long n = physics_.lift_mm > 0 ? steps(T) : 0;
  for (long i = 1; i <= n && !gone_; ++i) {
    const double t = i * dt_;
    const double z = lift_m * (1 - std::cos(kPi * t / T)) / 2;
    const double vz = lift_m * kPi / (2 * T) * std::sin(kPi * t / T);
    engine_->setPalmTarget(grasp_m_ + btVector3(0, 0, btScalar(z)), yaw_, btVector3(0, 0, btScalar(vz)));
    if (stepOrStop()) return false;
  }
  lifted_m_ = grasp_m_ + btVector3(0, 0, btScalar(physics_.lift_mm * kMmToM));
  engine_->setPalmTarget(lifted_m_, yaw_, kAtRest);
  endPhase(4);
  lifted_in_palm_ = objectInPalm();
  r_.com_displacement_grasp_mm = (lifted_in_palm_ - grasped_in_palm_).length() / kMmToM;
  if (!gone_) moment("lifted");
  return true;
}

// Hold still; the mean contact forces are those of the hold and the shake.
bool TrialRun::hold() {
  if (!gone_) {
    force_sum_ = {};
    force_steps_ = 0;
    const long n = steps(physics_.hold_s), window = std::min(n, steps(kWrenchWindowS));
    for (long i = 0; i < n && !gone_; ++i) {
      if (stepOrStop()) return false;
      if (i >= n - window && !gone_) sampleWrench();
    }
  }
  measureWrench();
  endPhase(5);
  return true;
}

// Shake: one cosine cycle along x, then one along y (peak acceleration stated).
bool TrialRun::shake() {
  if (!gone_ && physics_.shake_accel_mps2 > 0) {
    const double w = 2 * kPi * physics_.shake_frequency_hz;
    const double amp_m = physics_.shake_accel_mps2 / (w * w);
    const long n = steps(1.0 / physics_.shake_frequency_hz);
    for (int axis = 0; axis < 2 && !gone_; ++axis)
      for (long i = 1; i <= n && !gone_; ++i) {
        const double t = i * dt_;
        btVector3 off(0, 0, 0), vel(0, 0, 0);
        off[axis] = btScalar(amp_m * (1 - std::cos(w * t)));
        vel[axis] = btScalar(amp_m * w * std::sin(w * t));
        engine_->setPalmTarget(lifted_m_ + off, yaw_, vel);
        if (stepOrStop()) return false;
      }
    engine_->setPalmTarget(lifted_m_, yaw_, kAtRest);
  }
  endPhase(6);
  return true;
}

// Measures at the end of the shake (or at the drop), and the graded outcome (trial.hpp).
void TrialRun::measure() {
  r_.com_displacement_transport_mm = (objectInPalm() - lifted_in_palm_).length() / kMmToM;
  // Over the judge window: the mean tilt and shift, and a finger on the object when it touched
  // it in at least half the window's steps (one step's contact flicker changes nothing).
  if (faults_.flicker_finger >= 0 && judge_next_ > 0)
    judge_ring_[static_cast<std::size_t>((judge_next_ - 1) % long(judge_ring_.size()))]
        .on[static_cast<std::size_t>(faults_.flicker_finger)] = false;
  const long samples = std::min<long>(judge_next_, long(judge_ring_.size()));
  std::array<long, 3> touching{};
  double tilt_sum = 0, shift_sum = 0;
  for (long i = 0; i < samples; ++i) {
    const JudgeSample& js = judge_ring_[static_cast<std::size_t>(i)];
    for (int f = 0; f < 3; ++f) touching[f] += js.on[f];
    tilt_sum += js.tilt_deg;
    shift_sum += js.shift_mm;
  }
  std::array<bool, 3> on{};
  for (int f = 0; f < 3; ++f) on[f] = samples > 0 && 2 * touching[f] >= samples;
  r_.rotation_out_of_plane_deg = samples > 0 ? tilt_sum / double(samples) : 0;
  r_.in_hand_shift_mm = samples > 0 ? shift_sum / double(samples) : 0;
  for (int f = 0; f < 3; ++f) {
    r_.finger_slide_mm[f] = touched_at_close_[f]
        ? (last_contact_obj_[f] - closed_contact_obj_[f]).length() / kMmToM : kNaN;
    r_.contact_force_n[f] = force_steps_ > 0 ? force_sum_[f] / force_steps_ : 0;
  }
  measureForces();
  const double rise_mm =
      (engine_->objectTransform().getOrigin().z() / kMmToM) - object_model_.mass.centre_mm.z();
  const int fingers_now = fingerCount(on);
  const bool held = !gone_ && fingers_now >= 2 && rise_mm > 0.5 * physics_.lift_mm;
  std::ostringstream why;  // the first reason it is not clean
  if (!held) {
    if (fingerCount(touched_at_close_) == 0) why << "no finger on the object after closing";
    else if (gone_) why << "dropped during " << trialPhaseNames()[std::size_t(drop_phase_)];
    else if (fingers_now < 2) why << "fewer than two fingers on the object at the end";
    else why << "object not lifted";
  } else if (fingers_now < 3) {
    why << "finger F" << (!on[0] ? 1 : !on[1] ? 2 : 3) << " off the object at the end";
  } else if (r_.rotation_out_of_plane_deg > physics_.clean_tilt_deg) {
    why << "tilted " << std::lround(r_.rotation_out_of_plane_deg) << " deg";
  } else if (r_.in_hand_shift_mm > physics_.clean_shift_mm) {
    why << "shifted " << std::lround(r_.in_hand_shift_mm) << " mm in the hand";
  } else if (r_.shove_mm > physics_.clean_shove_mm) {
    why << "shoved " << std::lround(r_.shove_mm) << " mm while closing";
  }
  r_.failure_reason = why.str();
  r_.outcome = !held ? TrialOutcome::Dropped : r_.failure_reason.empty() ? TrialOutcome::Clean : TrialOutcome::Held;
  r_.success = physics_.success_is_clean ? r_.outcome == TrialOutcome::Clean : heldOrClean(r_.outcome);
  r_.status = r_.success ? TrialStatus::Success : TrialStatus::Failure;
  if (r_.success) r_.failure_reason.clear();
  moment("end");
}

// The torque-lever estimate of each finger's pad force (its closing torque over the pad's
// depth below the knuckle at the landed angle, the lever of a horizontal push), the peak pad
// force, and the jam flag from the drive loads (sampleDriveLoads).
void TrialRun::measureForces() {
  for (int f = 0; f < 3; ++f) {
    const double lever_m = std::max(kMinLeverMm, padDepthMm(geometry_, engine_->proximalAngle(f))) * kMmToM;
    r_.pad_force_estimate_n[f] = torque_nm_[f] / lever_m;
    r_.peak_pad_force_n = std::max(r_.peak_pad_force_n, peak_force_n_[f]);
  }
  r_.jam = r_.drive_load_ratio > kJamRatio;
}

// The Coulomb ramp of runSlipRamp (trial.hpp), at kSlipRampRateNps: slow enough that the
// object's inertia adds well under 1 N to the load at which it slides 2 mm.
void TrialRun::slipRamp(SlipDirection direction, int wrench_direction, SlipRampResult* out) {
  constexpr double kSlipRampRateNps = 20, kSlipRampMm = 2, kSlipRampMaxN = 400;
  out->held = !gone_ && fingerCount(fingersTouching()) >= 2;
  if (!out->held) return;
  const btVector3 weight(0, 0, btScalar(-object_model_.mass.mass_kg * kGravityMps2));
  const btVector3 palm_x = engine_->palmTransform().getBasis().getColumn(0);
  btVector3 along = direction == SlipDirection::Down ? btVector3(0, 0, -1)
                    : direction == SlipDirection::Up ? btVector3(0, 0, 1)
                    : direction == SlipDirection::PalmPlusX ? palm_x : -palm_x;
  if (wrench_direction >= 0) {
    const double a = 2 * kPi * wrench_direction / double(wrench_in_.directions);
    const btVector3 palm_y = engine_->palmTransform().getBasis().getColumn(1);
    along = palm_x * btScalar(std::cos(a)) + palm_y * btScalar(std::sin(a));
    if (static_cast<std::size_t>(wrench_direction) < wrench_.direction_force_n.size())
      out->predicted_n = wrench_.direction_force_n[static_cast<std::size_t>(wrench_direction)];
    auto alternative = [&](WrenchDrives drives) {
      GripWrenchInput in = wrench_in_;
      setWrenchDrives(drives, &in);
      const GripWrench w = gripWrench(in);
      return static_cast<std::size_t>(wrench_direction) < w.direction_force_n.size()
                 ? w.direction_force_n[static_cast<std::size_t>(wrench_direction)]
                 : kNaN;
    };
    out->predicted_exact_n = alternative(WrenchDrives::MechanismExact);
    out->predicted_hold_n = alternative(WrenchDrives::Hold);
    out->predicted_motor_n = alternative(WrenchDrives::Closing);
  }
  // Sliding is the object's travel against the pads (the fingers' own give is not a slip):
  // the mean over the touching fingers of its centre's shift in each distal link's frame.
  const std::array<bool, 3> on = fingersTouching();
  std::array<btVector3, 3> start{};
  auto centreIn = [&](int f) {
    return engine_->distalTransform(f).inverse() * engine_->objectTransform().getOrigin();
  };
  for (int f = 0; f < 3; ++f) start[f] = centreIn(f);
  auto slid_mm = [&] {
    double sum = 0;
    for (int f = 0; f < 3; ++f)
      if (on[f]) sum += (centreIn(f) - start[f]).length() / kMmToM;
    return sum / fingerCount(on);
  };
  const long n = steps(kSlipRampMaxN / kSlipRampRateNps);
  double before_n = 0;  // the window mean of the total normal force one step earlier
  for (long i = 1; i <= n; ++i) {
    const double force_n = kSlipRampMaxN * double(i) / double(n);
    before_n = (force_window_sum_[0] + force_window_sum_[1] + force_window_sum_[2]) / double(force_window_.size());
    step(along * btScalar(force_n));
    if (unstable()) return;
    if (slid_mm() > kSlipRampMm) {
      out->load_n = kSlipRampMaxN * double(i - 1) / double(n);
      out->slip_load_n = (weight + along * btScalar(out->load_n)).length();
      out->normal_force_n = before_n;
      out->coulomb_n = cond_.mu * before_n;
      return;
    }
  }
}

// The in-plane disturbance phase (trial.hpp): force ramps in kDisturbDirections directions of
// the grasp plane (the table's plane), then a torque about the vertical axis in both senses.
bool TrialRun::disturb() {
  if (physics_.disturbance && heldOrClean(r_.outcome)) {
    held_ = false;  // the hold's measures are taken; a disturbance may move or drop the object
    bool ok = true;
    double force = kDisturbForceCapN, torque = kDisturbTorqueCapNmm;
    // Opposite directions in turn (0, 180, 45, 225 ... deg): a ramp that slid the object
    // 5 mm is followed by one that pushes it back, so later ramps meet a grip much like the
    // first one (the phase is path dependent; a fresh trial per direction costs 8 times more).
    for (int k = 0; k < kDisturbDirections && ok; ++k) {
      const double a = kPi * (k % 2) + 2 * kPi * (k / 2) / kDisturbDirections;
      force = std::min(force, ramp(btVector3(btScalar(std::cos(a)), btScalar(std::sin(a)), 0), false, &ok));
    }
    for (double sense : {1.0, -1.0})
      if (ok) torque = std::min(torque, ramp(btVector3(0, 0, btScalar(sense)), true, &ok));
    if (!ok) return false;
    r_.resisted_force_n = force;
    r_.resisted_torque_nmm = torque;
  }
  endPhase(7);
  return true;
}

double TrialRun::ramp(const btVector3& direction, bool torque, bool* ok) {
  for (long i = 0; i < steps(kDisturbRestS); ++i)
    if (stepOrStop()) return *ok = false, 0.0;
  const btTransform start = engine_->palmTransform().inverse() * engine_->objectTransform();
  const double cap = torque ? kDisturbTorqueCapNmm : kDisturbForceCapN;
  const double rate = torque ? kDisturbTorqueRateNmmps : kDisturbForceRateNps;
  const long n = steps(cap / rate);
  for (long i = 1; i <= n; ++i) {
    const double load = cap * double(i) / double(n);  // N, or N mm
    const btVector3 v = direction * btScalar(torque ? load * kMmToM : load);
    step(torque ? btVector3(0, 0, 0) : v, torque ? v : btVector3(0, 0, 0));
    if (unstable()) return *ok = false, 0.0;
    const btTransform now = engine_->palmTransform().inverse() * engine_->objectTransform();
    const double moved_mm = (now.getOrigin() - start.getOrigin()).length() / kMmToM;
    const double turned_deg = (start.getRotation().inverse() * now.getRotation()).getAngleShortestPath() * 180 / kPi;
    if (moved_mm > kDisturbMoveMm || turned_deg > kDisturbTurnDeg) return cap * double(i - 1) / double(n);
  }
  return cap;
}

}  // namespace

namespace {

// The proximal angle at which finger f's distal link, its collision mesh (the URDF's rounded
// pad), reaches the planned contact along the finger's push: the planar model's angle
// (contactProximalAngle) takes the pad for a flat face pad_thickness_mm ahead of the link axis,
// which the 30 mm pad arc overshoots by up to 2 mm when the distal link leans past vertical.
double padContactAngle(const HandModel& model, const BarrettGeometry& g, const Configuration& cfg, int f,
                       const std::array<double, 3>& planned_rad) {
  const FingerLine line = fingerLine(g, f, cfg.spread_rad);
  const Vec2 c = cfg.palm.toPalm(cfg.contacts_mm[f]);
  const double target_mm = c.dot(line.push);
  const int link_index = model.linkIndex(model.joints[model.jointIndex(kDistalJointNames[f])].child);
  const HandModel::Link& link = model.links[link_index];
  if (!link.collision) return planned_rad[f];
  auto reach = [&](double q) {  // the mesh's farthest point along the push, palm frame, mm
    std::array<double, 3> angles = planned_rad;
    angles[f] = q;
    const btTransform t = linkFramesInPalm(model, cfg.spread_rad, angles)[link_index] * link.collision_origin;
    double best = -std::numeric_limits<double>::infinity();
    for (const auto& p : link.collision->vertices_m) {
      const btVector3 v = t * btVector3(p[0], p[1], p[2]);
      best = std::max(best, (v.x() * line.push.x() + v.y() * line.push.y()) / kMmToM);
    }
    return best;
  };
  double lo = 0, hi = g.proximal_max_rad;  // the reach along the push grows as the finger closes
  if (reach(lo) >= target_mm) return lo;
  if (reach(hi) <= target_mm) return hi;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (reach(mid) < target_mm ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

GraspPose graspPose(const Contour& contour, const Configuration& config, const PhysicsSettings& physics) {
  const std::shared_ptr<const HandModel> model =
      cachedHand(physics.hand_urdf.empty() ? defaultHandUrdf() : physics.hand_urdf);
  const BarrettGeometry geometry;
  GraspPose pose;
  std::array<double, 3> planned{};
  const double z_mm = graspHeightFor(*model, geometry, config, physics.object_height_mm, &planned);
  const btVector3 centre_m(btScalar(config.palm.centre_mm.x() * kMmToM), btScalar(config.palm.centre_mm.y() * kMmToM),
                           btScalar(z_mm * kMmToM));
  const btTransform palm(btQuaternion(btVector3(0, 0, 1), btScalar(config.palm.yaw_rad)), centre_m);
  pose.preshape_rad = preshapeFor(*model, config.spread_rad, planned, palm, physics.object_height_mm,
                                  cachedPartition(contour));
  pose.planned_rad = planned;
  for (int f = 0; f < 3; ++f) pose.closing_rad[f] = padContactAngle(*model, geometry, config, f, planned);
  pose.palm_x_mm = config.palm.centre_mm.x();
  pose.palm_y_mm = config.palm.centre_mm.y();
  pose.palm_z_mm = z_mm;
  pose.yaw_rad = config.palm.yaw_rad;
  pose.spread_rad = config.spread_rad;
  // In double precision (the btTransform above is the trial's own, in Bullet's scalar).
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  pose.object_from_palm_m = {c, s, 0, 0, -s, c, 0, 0, 0, 0, 1, 0,
                             pose.palm_x_mm * kMmToM, pose.palm_y_mm * kMmToM, z_mm * kMmToM, 1};
  const std::vector<double> pre = jointAngles(*model, config.spread_rad, pose.preshape_rad);
  const std::vector<double> closing = jointAngles(*model, config.spread_rad, pose.closing_rad);
  for (std::size_t j = 0; j < model->joints.size(); ++j) {
    pose.preshape_joints.emplace_back(model->joints[j].name, pre[j]);
    pose.closing_joints.emplace_back(model->joints[j].name, closing[j]);
  }
  return pose;
}

TrialResult runTrial(const Contour& contour, const Configuration& config, const TrialConditions& conditions,
                     const PhysicsSettings& physics, const MomentObserver& observer, const TrialFaults& faults) {
  TrialRun run(contour, config, conditions, physics, observer, faults);
  return run.run();
}

SlipRampResult runSlipRamp(const Contour& contour, const Configuration& config, const TrialConditions& conditions,
                           const PhysicsSettings& physics, SlipDirection direction) {
  const MomentObserver none;
  const TrialFaults no_faults;
  TrialRun run(contour, config, conditions, physics, none, no_faults);
  return run.runSlipRamp(direction);
}

SlipRampResult runWrenchRamp(const Contour& contour, const Configuration& config, const TrialConditions& conditions,
                             const PhysicsSettings& physics, int direction) {
  const MomentObserver none;
  const TrialFaults no_faults;
  TrialRun run(contour, config, conditions, physics, none, no_faults);
  return run.runWrenchRamp(direction);
}

const char* slipDirectionName(SlipDirection d) {
  switch (d) {
    case SlipDirection::Down: return "down";
    case SlipDirection::Up: return "up";
    case SlipDirection::PalmPlusX: return "palm +x";
    case SlipDirection::PalmMinusX: return "palm -x";
  }
  return "unknown";
}

}  // namespace gripsim::physics
