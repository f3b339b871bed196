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
#include "trial_internal.hpp"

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

namespace detail {

// Torques whose pad forces balance in the plan (thesis 2.3's force directions): F1 and F2 push
// equally at the spread angle to the thumb line, so the thumb must push 2 cos(spread) times
// as hard; each force is its torque over the pad's depth below the knuckle (the lever of a
// horizontal push). At spread 0 this is thumb_torque = 2 finger_torque (docs/libraries.md §Bullet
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

Vec3 TrialRun::objectInPalm() const {
  return engine_->palmTransform().inverse() * engine_->objectTransform().translation;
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
  const Vec3 p = engine_->objectTransform().translation, v = engine_->objectLinearVelocity(),
             w = engine_->objectAngularVelocity();
  const Vec3 palm = engine_->palmTransform().translation;
  std::ostringstream why;
  if (!std::isfinite(dot(p, p) + dot(v, v) + dot(w, w) + dot(palm, palm)))
    why << "non-finite object or palm state";
  else if (length(v) > kMaxSpeedMps)
    why << "object speed " << length(v) << " m/s";
  else if (length(w) > kMaxSpinRadps)
    why << "object spin " << length(w) << " rad/s";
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

void TrialRun::step(const Vec3& load_n, const Vec3& load_nm) {
  advanceGuides(engine_->timeS() + dt_ - close_start_s_);
  engine_->step(load_n, load_nm);
  if (engine_->steps() == faults_.nan_object_velocity_at_step)
    engine_->setObjectLinearVelocity(Vec3(Real(kNaN), 0, 0));
  last_contacts_ = engine_->handContacts();
  // Each finger's contact: the force-weighted centre of its contact points, object frame.
  std::array<double, 3> force{};
  std::array<Vec3, 3> centre{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  const Transform contour_from_world = engine_->objectContourFrame().inverse();
  for (const auto& c : last_contacts_) {
    force[c.finger] += c.normal_n;
    centre[c.finger] += (contour_from_world * c.point_world) * Real(c.normal_n);
  }
  for (int f = 0; f < 3; ++f)
    if (force[f] > 0) {
      last_contact_obj_[f] = divided(centre[f], Real(force[f]));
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
    r_.shove_mm = std::max(r_.shove_mm, double(length(engine_->objectTransform().translation - settled_m_)) / kMmToM);
}

// After closing: the object has left the hand (too far from its grasped pose in the palm, or
// untouched for a while). Also records the first slip.
bool TrialRun::dropped(double since_s) {
  const double shift_mm = length(objectInPalm() - grasped_in_palm_) / kMmToM;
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
  wrench_in_.torsion_m = setup.pad_torsion_m;  // the wrench LP's contact law is the engines'
  setup.time_step_s = dt_;
  setup.solver_iterations = physics_.solver_iterations;
  setup.gravity_mps2 = kGravityMps2;
  engine_ = makeEngine(physics_.engine, setup);
  for (int f = 0; f < 3; ++f) {  // hand_model.hpp: joints[i] has child links[i + 1]
    proximal_link_[f] = model_->jointIndex(kProximalJointNames[f]) + 1;
    distal_link_[f] = model_->jointIndex(kDistalJointNames[f]) + 1;
    distal_upper_rad_[f] = model_->joints[static_cast<std::size_t>(distal_link_[f] - 1)].upper_rad;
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
  grasp_m_ = Vec3(Real(centre_mm.x() * kMmToM), Real(centre_mm.y() * kMmToM), Real(z_palm_mm * kMmToM));
  above_m_ = grasp_m_ + Vec3(0, 0, Real(kApproachHeightMm * kMmToM));

  const Transform palm(Quat::axisAngle(Vec3(0, 0, 1), Real(yaw_)), grasp_m_);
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
  settled_m_ = engine_->objectTransform().translation;
  watch_shove_ = true;
  return true;
}

// Straight down onto the grasp height, then let the mount come to rest.
bool TrialRun::approach() {
  const long n = steps(kApproachS);
  const Vec3 v = divided(grasp_m_ - above_m_, Real(kApproachS));
  for (long i = 1; i <= n; ++i) {
    engine_->setPalmTarget(above_m_ + (grasp_m_ - above_m_) * Real(double(i) / n), yaw_, v);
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

// Lift by lift_mm in lift_s. Half-cosine profile: no velocity step (a step jerks the
// object out of the grasp); peak acceleration lift * pi^2 / (2 T^2), 3.1 m/s^2 for 100 mm in 0.4 s.
bool TrialRun::lift() {
  close_end_s_ = engine_->timeS();
  last_touch_s_ = std::max(last_touch_s_, close_end_s_);
  held_ = true;
  force_window_.assign(static_cast<std::size_t>(steps(kForceWindowS)), {0.0, 0.0, 0.0});
  judge_ring_.assign(static_cast<std::size_t>(physics_.judge_window_s > 0 ? steps(physics_.judge_window_s) : 1),
                     JudgeSample{});
  load_ring_.assign(static_cast<std::size_t>(steps(kDriveLoadWindowS)), {});
  const double lift_m = physics_.lift_mm * kMmToM, T = physics_.lift_s;
  const long n = physics_.lift_mm > 0 ? steps(T) : 0;
  for (long i = 1; i <= n && !gone_; ++i) {
    const double t = i * dt_;
    const double z = lift_m * (1 - std::cos(kPi * t / T)) / 2;
    const double vz = lift_m * kPi / (2 * T) * std::sin(kPi * t / T);
    engine_->setPalmTarget(grasp_m_ + Vec3(0, 0, Real(z)), yaw_, Vec3(0, 0, Real(vz)));
    if (stepOrStop()) return false;
  }
  lifted_m_ = grasp_m_ + Vec3(0, 0, Real(physics_.lift_mm * kMmToM));
  engine_->setPalmTarget(lifted_m_, yaw_, kAtRest);
  endPhase(4);
  lifted_in_palm_ = objectInPalm();
  r_.com_displacement_grasp_mm = length(lifted_in_palm_ - grasped_in_palm_) / kMmToM;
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
        Vec3 off = Vec3::Zero(), vel = Vec3::Zero();
        off[axis] = Real(amp_m * (1 - std::cos(w * t)));
        vel[axis] = Real(amp_m * w * std::sin(w * t));
        engine_->setPalmTarget(lifted_m_ + off, yaw_, vel);
        if (stepOrStop()) return false;
      }
    engine_->setPalmTarget(lifted_m_, yaw_, kAtRest);
  }
  endPhase(6);
  return true;
}

}  // namespace detail

using detail::TrialRun;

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
