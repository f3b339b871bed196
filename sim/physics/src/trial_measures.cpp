// The trial's measures (trial_internal.hpp): the outcome's judgement window, the drive loads,
// the grip's wrench space at the end of the hold, the measures of thesis 7.3.1, the slow ramps
// of runSlipRamp and runWrenchRamp, and the disturbance phase.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "gripsim/error.hpp"
#include "gripsim/physics/trial_fields.hpp"
#include "gripsim/polygon.hpp"
#include "gripsim/units.hpp"
#include "trial_internal.hpp"

namespace gripsim::physics::detail {

// The outcome's inputs at this step, into the judge window's ring.
void TrialRun::sampleJudgeWindow() {
  JudgeSample& js = judge_ring_[static_cast<std::size_t>(judge_next_++ % long(judge_ring_.size()))];
  js.on = fingersTouching();
  const Vec3 obj_up = engine_->objectTransform().rotation.column(2);
  const Vec3 palm_up = engine_->palmTransform().rotation.column(2);
  js.tilt_deg = std::acos(std::clamp<double>(dot(obj_up, palm_up), -1, 1)) * 180 / kPi;
  js.shift_mm = length(objectInPalm() - grasped_in_palm_) / kMmToM;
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
        const Transform& t = links[static_cast<std::size_t>(link)].second;
        const Vec3 axis = t.rotation * model_->joints[static_cast<std::size_t>(link - 1)].axis;
        load[static_cast<std::size_t>(3 * k + c.finger)] +=
            dot(cross(c.point_world - t.translation, -c.normal_force), axis);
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
  auto v3 = [](const Vec3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); };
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
      const Transform& t = links[static_cast<std::size_t>(link)].second;
      WrenchJoint& j = k == 0 ? in.proximal[static_cast<std::size_t>(f)] : in.distal[static_cast<std::size_t>(f)];
      j.origin_m = v3(t.translation);
      j.axis = v3(t.rotation * model_->joints[static_cast<std::size_t>(link - 1)].axis);
    }
  in.com_m = v3(engine_->objectTransform().translation);
  const Rotation palm = engine_->palmTransform().rotation;
  in.plane_x = v3(palm.column(0));
  in.plane_y = v3(palm.column(1));
}

// The drives' bounds in the wrench LP (grip_wrench.hpp's WrenchJoint). Mechanism, the default:
// each proximal joint is a stalled torque-limited motor pushing its closing torque T, with the
// ratchet behind it (kRatchetBacklashRad below the stall angle, strength kRatchetTorqueFactor T):
// it pushes T, and holds up to (1 + kRatchetTorqueFactor) T only when it is on its catch at the
// end of the hold (within kOnCatchRad), or when the load moves the object into the finger and
// backdrives it onto the catch. The distal joint is a position servo on the mimic relation
// holding kDistalHoldTorques T in either sense; once broken away a torque-limited motor pushing
// T. A push is T within the factor kJamRatio either way, the allowance the jam rule makes for
// the solver's tolerance on a drive's bound (and the links' own weight loads the joints too).
// A joint on its closing limit (within kOnCatchRad: a finger closed onto its stop, as on an
// object turned in the hand) pushes anything up to that, the stop taking the rest: without
// this, such grips, held in the trial, could not balance their weight in the LP.
// MechanismExact, for comparison: the pushes exactly T. Hold (the first version): every
// joint's load within its hold in either sense, as if every finger could push with what its
// ratchet holds. Closing: every joint within T in either sense.
void TrialRun::setWrenchDrives(WrenchDrives drives, GripWrenchInput* in) const {
  for (int f = 0; f < 3; ++f) {
    WrenchJoint& p = in->proximal[static_cast<std::size_t>(f)];
    WrenchJoint& d = in->distal[static_cast<std::size_t>(f)];
    p.push_nm = d.push_nm = kNaN;
    p.ratchet = d.ratchet = false;
    p.at_closing_stop = d.at_closing_stop = false;
    switch (drives) {
      case WrenchDrives::Mechanism:
      case WrenchDrives::MechanismExact:
        p.push_nm = torque_nm_[f];
        p.hold_nm = proximalHoldNm(f);
        p.push_tolerance = drives == WrenchDrives::Mechanism ? kJamRatio : 1.0;
        // A finger already on its catch at the end of the hold holds under any load.
        p.ratchet = engine_->proximalAngle(f) > ratchet_catch_rad_[f] + kOnCatchRad;
        p.at_closing_stop = engine_->proximalAngle(f) > joint_upper_rad_[f] - kOnCatchRad;
        d.at_closing_stop = engine_->distalAngle(f) > distal_upper_rad_[f] - kOnCatchRad;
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

// Measures at the end of the shake (or at the drop), and the graded outcome (trial.hpp).
void TrialRun::measure() {
  r_.com_displacement_transport_mm = length(objectInPalm() - lifted_in_palm_) / kMmToM;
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
        ? length(last_contact_obj_[f] - closed_contact_obj_[f]) / kMmToM : kNaN;
    r_.contact_force_n[f] = force_steps_ > 0 ? force_sum_[f] / force_steps_ : 0;
  }
  measureForces();
  const double rise_mm =
      (engine_->objectTransform().translation.z() / kMmToM) - object_model_.mass.centre_mm.z();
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
  const Vec3 weight(0, 0, Real(-object_model_.mass.mass_kg * kGravityMps2));
  const Vec3 palm_x = engine_->palmTransform().rotation.column(0);
  Vec3 along = direction == SlipDirection::Down ? Vec3(0, 0, -1)
               : direction == SlipDirection::Up ? Vec3(0, 0, 1)
               : direction == SlipDirection::PalmPlusX ? palm_x : Vec3(-palm_x);
  if (wrench_direction >= 0) {
    const double a = 2 * kPi * wrench_direction / double(wrench_in_.directions);
    const Vec3 palm_y = engine_->palmTransform().rotation.column(1);
    along = palm_x * Real(std::cos(a)) + palm_y * Real(std::sin(a));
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
  std::array<Vec3, 3> start{};
  auto centreIn = [&](int f) {
    return engine_->distalTransform(f).inverse() * engine_->objectTransform().translation;
  };
  for (int f = 0; f < 3; ++f) start[f] = centreIn(f);
  auto slid_mm = [&] {
    double sum = 0;
    for (int f = 0; f < 3; ++f)
      if (on[f]) sum += length(centreIn(f) - start[f]) / kMmToM;
    return sum / fingerCount(on);
  };
  const long n = steps(kSlipRampMaxN / kSlipRampRateNps);
  double before_n = 0;  // the window mean of the total normal force one step earlier
  for (long i = 1; i <= n; ++i) {
    const double force_n = kSlipRampMaxN * double(i) / double(n);
    before_n = (force_window_sum_[0] + force_window_sum_[1] + force_window_sum_[2]) / double(force_window_.size());
    step(along * Real(force_n));
    if (unstable()) return;
    if (slid_mm() > kSlipRampMm) {
      out->load_n = kSlipRampMaxN * double(i - 1) / double(n);
      out->slip_load_n = length(weight + along * Real(out->load_n));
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
      force = std::min(force, ramp(Vec3(Real(std::cos(a)), Real(std::sin(a)), 0), false, &ok));
    }
    for (double sense : {1.0, -1.0})
      if (ok) torque = std::min(torque, ramp(Vec3(0, 0, Real(sense)), true, &ok));
    if (!ok) return false;
    r_.resisted_force_n = force;
    r_.resisted_torque_nmm = torque;
  }
  endPhase(7);
  return true;
}

double TrialRun::ramp(const Vec3& direction, bool torque, bool* ok) {
  for (long i = 0; i < steps(kDisturbRestS); ++i)
    if (stepOrStop()) return *ok = false, 0.0;
  const Transform start = engine_->palmTransform().inverse() * engine_->objectTransform();
  const double cap = torque ? kDisturbTorqueCapNmm : kDisturbForceCapN;
  const double rate = torque ? kDisturbTorqueRateNmmps : kDisturbForceRateNps;
  const long n = steps(cap / rate);
  for (long i = 1; i <= n; ++i) {
    const double load = cap * double(i) / double(n);  // N, or N mm
    const Vec3 v = direction * Real(torque ? load * kMmToM : load), none = Vec3::Zero();
    step(torque ? none : v, torque ? v : none);
    if (unstable()) return *ok = false, 0.0;
    const Transform now = engine_->palmTransform().inverse() * engine_->objectTransform();
    const double moved_mm = length(now.translation - start.translation) / kMmToM;
    const double turned_deg = (start.quat().inverse() * now.quat()).angleShortestPath() * 180 / kPi;
    if (moved_mm > kDisturbMoveMm || turned_deg > kDisturbTurnDeg) return cap * double(i - 1) / double(n);
  }
  return cap;
}

}  // namespace gripsim::physics::detail
