// The MuJoCo adapter behind physics::Engine (docs/design.md §Engines): the trial's table, object
// and Barrett hand as one MJCF model written in memory from the shared descriptions (HandModel
// from the URDF, ObjectModel from the contour's convex pieces; mujoco_mjcf.cpp writes it and
// states MuJoCo's contact model, mujoco_model.cpp compiles it once per object), and the hand's
// drives as controllers evaluated inside step(). SI inside, like the interface.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "gripsim/error.hpp"
#include "gripsim/physics/engine.hpp"
#include "gripsim/physics/hand_model.hpp"
#include "gripsim/physics/object_model.hpp"
#include "gripsim/units.hpp"
#include "mujoco_model.hpp"

namespace gripsim::physics {
namespace {

// ---- The drives. MuJoCo has no velocity-constraint motor like Bullet's; each drive is an
// explicit controller whose gains follow the joint's effective inertia (1 / (M^-1)_ii, armature
// included) so that it is critically damped with its time constant and stable at any step:
// kp = I / tau^2, kd = 2 I / tau, tau never below two steps. Gravity and velocity-product
// forces (qfrc_bias) are fed forward and position servos have integral action (time 4 tau):
// like Bullet's rigid motors they hold their target without a steady error up to their cap.
// The time constants and caps are every engine's (engine.hpp).
constexpr double kMinServoSteps = 2;
constexpr double kIntegralFactor = 4;

// MuJoCo's default handlers print, append to MUJOCO_LOG.TXT in the working directory and exit.
// Warnings are read from mjData instead (a diverged step is the watchdog's unstable trial);
// errors can only be ours (a model that compiled but cannot be simulated) and must not return.
void silentWarning(const char*) {}
[[noreturn]] void fatalError(const char* msg) {
  std::fprintf(stderr, "gripsim: internal error: MuJoCo: %s\n", msg);
  std::fflush(stderr);
  std::_Exit(1);
}
void installHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = silentWarning;
    mju_user_error = fatalError;
  });
}

// A step that is no longer physics: a bad qpos, qvel or qacc (MuJoCo then resets its data), or
// no room left for a contact or constraint row (MuJoCo then drops it). Each counts a warning.
constexpr int kDivergenceWarnings[] = {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC, mjWARN_CONTACTFULL,
                                       mjWARN_CNSTRFULL};

struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

// MuJoCo times its stages (mjData::timer) only through this process-wide callback, in the
// callback's unit: seconds here.
mjtNum profileClockS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// MuJoCo's double-precision state in the interface's Real (rigid.hpp), rounded once here.
Vec3 vec3Of(const mjtNum* v) { return Vec3(Real(v[0]), Real(v[1]), Real(v[2])); }

// A frame from its position and its row-major rotation matrix.
Transform transformOf(const mjtNum* pos, const mjtNum* mat) {
  Rotation::Matrix m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = Real(mat[3 * r + c]);
  return Transform(Rotation(m), vec3Of(pos));
}

class MujocoEngine final : public Engine {
public:
  explicit MujocoEngine(const EngineSetup& setup);

  void setSolverIterations(int iterations) override { m_->opt.iterations = iterations; }
  void step(const Vec3& load_n, const Vec3& load_nm) override;
  long steps() const override { return steps_; }
  StepProfile stepProfile() const override { return profile_; }
  double timeStepS() const override { return m_->opt.timestep; }
  Transform tableTransform() const override;

  Transform objectTransform() const override;
  Transform objectContourFrame() const override { return objectTransform() * body_from_contour_; }
  Vec3 objectLinearVelocity() const override;
  Vec3 objectAngularVelocity() const override;
  void setObjectLinearVelocity(const Vec3& v) override;

  void placePalm(const Vec3& centre_m, double yaw_rad, double spread_rad,
                 const std::array<double, 3>& proximal_rad) override;
  void setPalmTarget(const Vec3& centre_m, double yaw_rad, const Vec3& velocity_mps) override;
  void closeFingers(double velocity_radps, const std::array<double, 3>& torque_nm) override;
  void breakAway(int finger) override { broken_away_.at(finger) = closing_; }
  bool brokenAway(int finger) const override { return broken_away_.at(finger); }
  void setProximalBounds(int finger, double lower_rad, double upper_rad, double max_torque_nm) override;

  double proximalAngle(int finger) const override { return q(proximal_.at(finger)); }
  double distalAngle(int finger) const override { return q(distal_.at(finger)); }
  Transform palmTransform() const override { return bodyPose(link_body_[0]); }
  Transform distalTransform(int finger) const override;
  std::vector<std::pair<std::string, Transform>> linkTransforms() const override;
  std::vector<HandContact> handContacts() const override;

private:
  // A driven joint: its model joint (-1 for the mount), MuJoCo joint, qpos and dof addresses.
  struct Joint {
    int model = -1, id = 0, qpos = 0, dof = 0;
    double lower = 0, upper = 0, effort = 0;  // URDF limits and effort
    double mimic_multiplier = 1, mimic_offset = 0;
  };
  // A finger's bounds beyond its URDF limits (setProximalBounds): held by the joint's limit
  // constraint (its range) up to max_torque; overloaded, the limit is released and the bound
  // pushes back with max_torque until the joint is within it again, as Bullet's limit
  // constraint with its impulse capped does.
  struct Bounds {
    double lower = -std::numeric_limits<double>::infinity(), upper = std::numeric_limits<double>::infinity();
    double max_torque = std::numeric_limits<double>::infinity();
    bool overloaded = false;
  };

  void findJoints();
  Joint joint(const std::string& mjcf_name, int model_joint) const;
  double q(const Joint& j) const { return d_->qpos[j.qpos]; }
  double qd(const Joint& j) const { return d_->qvel[j.dof]; }
  Transform bodyPose(int body) const { return transformOf(d_->xpos + 3 * body, d_->xmat + 9 * body); }
  bool diverged() const;

  // One step: mj_step1, the controllers and the load, mj_step2, the new state's link poses.
  void advance(const Vec3& load_n, const Vec3& load_nm);
  // The controllers, once per step after mj_step1 (state-derived quantities are current).
  void control();
  double servoTimeConstant(double tau) const { return std::max(tau, kMinServoSteps * m_->opt.timestep); }
  double inertia(const Joint& j) const;
  // Position servo to target (feed-forward velocity target_vel), at most cap; integral: its state.
  double servo(const Joint& j, double target, double target_vel, double cap, double tau, double* integral) const;
  // Torque-limited velocity drive at speed up to upper, at most cap: its reference angle *ref
  // runs ahead at speed but never more than cap / kp ahead of the joint, so the drive stalls
  // with exactly cap against an obstacle.
  double drive(const Joint& j, double speed, double upper, double cap, double tau, double* ref) const;
  // The joint's range for its bounds: the bounds within the URDF range, or the URDF range alone
  // while an overloaded bound pushes by itself.
  void setRange(int finger);
  // After a step: a finite bound whose limit carried more than its strength is overloaded, and
  // one whose joint is back within it holds by its limit again.
  void updateBounds();
  // An overloaded bound's push (control()), max_torque towards the bound; 0 otherwise.
  double overloadPush(int finger) const;

  const HandModel& hand_;
  StepProfile profile_;  // while step profiling is on
  BarrettJoints joints_;
  MujocoModel m_;
  std::unique_ptr<mjData, DataDeleter> d_;
  long steps_ = 0;
  bool diverged_ = false;

  // The scene's indices.
  int object_body_ = -1, object_qpos_ = 0, object_dof_ = 0;
  Transform body_from_contour_;
  std::vector<int> link_body_;   // model link -> MuJoCo body
  std::vector<int> geom_link_;   // MuJoCo geom -> model link, or -1
  std::vector<bool> geom_object_;  // MuJoCo geom -> an object piece
  std::vector<int> link_finger_;   // model link -> finger, or -1
  std::vector<FingerSegment> link_segment_;

  // The hand's joints and drives.
  std::array<Joint, 4> mount_{};  // x, y, z, yaw
  std::array<Joint, 2> spread_{};
  std::array<Joint, 3> proximal_{}, distal_{};
  std::array<double, 4> mount_target_{}, mount_velocity_{}, mount_integral_{};
  std::array<double, 2> spread_integral_{};
  std::array<double, 3> proximal_integral_{}, distal_integral_{}, proximal_ref_{}, distal_ref_{};
  double spread_target_ = 0;
  std::array<double, 3> open_rad_{};
  bool closing_ = false;
  double close_velocity_ = 0;
  std::array<double, 3> close_torque_{};
  std::array<bool, 3> broken_away_{};
  std::array<Bounds, 3> bounds_{};
  mutable std::vector<mjtNum> unit_, column_;  // scratch for the effective inertias
};

const HandModel& handOf(const EngineSetup& s) {
  GRIPSIM_DEMAND(s.hand && s.object);
  return *s.hand;
}

// The description is checked against the planner's hand before anything is compiled.
MujocoEngine::MujocoEngine(const EngineSetup& setup)
    : hand_(handOf(setup)), joints_(findBarrettJoints(hand_, setup.geometry)) {
  installHandlers();
  const auto& mp = setup.object->mass;
  // As ObjectBody's: at rest on the table, contour frame = world frame.
  const Transform world_from_body(
      Quat::axisAngle(Vec3(0, 0, 1), Real(mp.principal_angle_rad)),
      Vec3(Real(mp.centre_mm.x() * kMmToM), Real(mp.centre_mm.y() * kMmToM), Real(mp.centre_mm.z() * kMmToM)));
  body_from_contour_ = world_from_body.inverse();

  m_ = sceneModel(setup, hand_, body_from_contour_);
  d_.reset(mj_makeData(m_.get()));
  GRIPSIM_DEMAND(d_ != nullptr);

  object_body_ = mj_name2id(m_.get(), mjOBJ_BODY, "object");
  const int object_joint = mj_name2id(m_.get(), mjOBJ_JOINT, "object");
  GRIPSIM_DEMAND(object_body_ >= 0 && object_joint >= 0);
  object_qpos_ = m_->jnt_qposadr[object_joint];
  object_dof_ = m_->jnt_dofadr[object_joint];
  for (std::size_t i = 0; i < hand_.links.size(); ++i)
    link_body_.push_back(mj_name2id(m_.get(), mjOBJ_BODY, ("link" + std::to_string(i)).c_str()));
  geom_link_.assign(static_cast<std::size_t>(m_->ngeom), -1);
  geom_object_.assign(static_cast<std::size_t>(m_->ngeom), false);
  for (int g = 0; g < m_->ngeom; ++g) {
    const int body = m_->geom_bodyid[g];
    geom_object_[g] = body == object_body_;
    for (std::size_t i = 0; i < link_body_.size(); ++i)
      if (link_body_[i] == body) geom_link_[g] = static_cast<int>(i);
  }
  const char* mount_names[4] = {"mount_x", "mount_y", "mount_z", "mount_yaw"};
  for (int k = 0; k < 4; ++k) {
    mount_[k] = joint(mount_names[k], -1);
    mount_[k].effort = k < 3 ? kMountForceN : kMountTorqueNm;
  }
  findJoints();
  unit_.assign(static_cast<std::size_t>(m_->nv), 0);
  column_.assign(static_cast<std::size_t>(m_->nv), 0);
  placePalm(Vec3::Zero(), 0.0, 0.0, {});
}

MujocoEngine::Joint MujocoEngine::joint(const std::string& mjcf_name, int model_joint) const {
  const int id = mj_name2id(m_.get(), mjOBJ_JOINT, mjcf_name.c_str());
  GRIPSIM_DEMAND(id >= 0);
  Joint j;
  j.model = model_joint;
  j.id = id;
  j.qpos = m_->jnt_qposadr[id];
  j.dof = m_->jnt_dofadr[id];
  if (model_joint >= 0) {
    const HandModel::Joint& jt = hand_.joints[static_cast<std::size_t>(model_joint)];
    j.lower = jt.lower_rad;
    j.upper = jt.upper_rad;
    j.effort = jt.effort_nm;
    j.mimic_multiplier = jt.mimic_multiplier;
    j.mimic_offset = jt.mimic_offset_rad;
  }
  return j;
}

// The hand's driven joints in the compiled model, and which finger and segment each link is.
void MujocoEngine::findJoints() {
  auto driven = [&](int j) { return joint("j" + std::to_string(j), j); };
  for (int f = 0; f < 2; ++f) spread_[f] = driven(joints_.spread[f]);
  for (int f = 0; f < 3; ++f) {
    proximal_[f] = driven(joints_.proximal[f]);
    distal_[f] = driven(joints_.distal[f]);
  }
  link_segment_.assign(hand_.links.size(), FingerSegment::Other);
  for (const auto& link : hand_.links) link_finger_.push_back(fingerOfLinkName(link.name));
  link_finger_[0] = -1;  // the palm
  // hand_model.hpp: joints[i] has child links[i + 1].
  for (int f = 0; f < 3; ++f) {
    link_segment_[static_cast<std::size_t>(proximal_[f].model + 1)] = FingerSegment::Proximal;
    link_segment_[static_cast<std::size_t>(distal_[f].model + 1)] = FingerSegment::Distal;
  }
}

Transform MujocoEngine::tableTransform() const { return tableBoxFrame(); }

// A free joint's qpos: the position, then the quaternion w x y z.
Transform MujocoEngine::objectTransform() const {
  const mjtNum* p = d_->qpos + object_qpos_;
  return Transform(Quat{Real(p[4]), Real(p[5]), Real(p[6]), Real(p[3])}, vec3Of(p));
}

// A diverged world (MuJoCo reset its data) reads as a non-finite object: the protocol's
// watchdog reports the trial unstable instead of going on from the reset state.
Vec3 MujocoEngine::objectLinearVelocity() const {
  if (diverged_) return Vec3::Constant(Real(kNaN));
  return vec3Of(d_->qvel + object_dof_);
}

// A free joint's angular velocity is in the body frame.
Vec3 MujocoEngine::objectAngularVelocity() const {
  if (diverged_) return Vec3::Constant(Real(kNaN));
  return objectTransform().rotation * vec3Of(d_->qvel + object_dof_ + 3);
}

void MujocoEngine::setObjectLinearVelocity(const Vec3& v) {
  for (int i = 0; i < 3; ++i) d_->qvel[object_dof_ + i] = v[i];
}

void MujocoEngine::placePalm(const Vec3& centre_m, double yaw_rad, double spread_rad,
                             const std::array<double, 3>& proximal_rad) {
  for (int i = 0; i < m_->nv; ++i) {
    if (i >= object_dof_ && i < object_dof_ + 6) continue;
    d_->qvel[i] = 0;
  }
  setPalmTarget(centre_m, yaw_rad, Vec3::Zero());
  for (int k = 0; k < 4; ++k) d_->qpos[mount_[k].qpos] = mount_target_[k];
  spread_target_ = spread_rad;
  for (int f = 0; f < 2; ++f)
    d_->qpos[spread_[f].qpos] = spread_[f].mimic_multiplier * spread_rad + spread_[f].mimic_offset;
  for (int f = 0; f < 3; ++f) {
    open_rad_[f] = std::clamp(proximal_rad[f], proximal_[f].lower, proximal_[f].upper);
    d_->qpos[proximal_[f].qpos] = open_rad_[f];
    d_->qpos[distal_[f].qpos] = distal_[f].mimic_multiplier * open_rad_[f] + distal_[f].mimic_offset;
  }
  closing_ = false;
  broken_away_ = {};
  mount_integral_ = {};
  spread_integral_ = {};
  proximal_integral_ = {};
  distal_integral_ = {};
  mj_kinematics(m_.get(), d_.get());
}

void MujocoEngine::setPalmTarget(const Vec3& centre_m, double yaw_rad, const Vec3& velocity_mps) {
  mount_target_ = {centre_m.x(), centre_m.y(), centre_m.z(), yaw_rad};
  mount_velocity_ = {velocity_mps.x(), velocity_mps.y(), velocity_mps.z(), 0.0};
}

void MujocoEngine::closeFingers(double velocity_radps, const std::array<double, 3>& torque_nm) {
  closing_ = true;
  close_velocity_ = velocity_radps;
  for (int f = 0; f < 3; ++f) {
    close_torque_[f] = std::clamp(torque_nm[f], 0.0, proximal_[f].effort);
    proximal_ref_[f] = q(proximal_[f]);
    distal_ref_[f] = q(distal_[f]);
  }
}

// A bound is the joint's range, a limit constraint built by the next step's mj_step1. A soft
// push of the controller's own (kp of the joint's servo) gave the thumb's ratchet 40 N m/rad:
// it had to yield 0.05 rad, 5 mm at the pad, before it held the closing torque, and a wrench
// ramp into the thumb slid at 0.4 of the LP's limit where Bullet's rigid ratchet held 0.9.
void MujocoEngine::setProximalBounds(int finger, double lower_rad, double upper_rad, double max_torque_nm) {
  bounds_.at(finger) = {lower_rad, upper_rad, max_torque_nm, false};
  setRange(finger);
}

void MujocoEngine::setRange(int finger) {
  const Joint& p = proximal_[finger];
  const Bounds& b = bounds_[finger];
  m_->jnt_range[2 * p.id] = b.overloaded ? p.lower : std::max(p.lower, b.lower);
  m_->jnt_range[2 * p.id + 1] = b.overloaded ? p.upper : std::min(p.upper, b.upper);
}

void MujocoEngine::updateBounds() {
  for (int f = 0; f < 3; ++f) {
    Bounds& b = bounds_[f];
    if (std::isinf(b.max_torque)) continue;
    const Joint& p = proximal_[f];
    if (b.overloaded) {
      if (q(p) < b.lower || q(p) > b.upper) continue;
      b.overloaded = false;
    } else {
      // The push of the limit row of the bound's side this step (a row per active side; the URDF
      // limit beyond the bound is not the bound's).
      const bool lower_side = q(p) < 0.5 * (b.lower + b.upper);
      if (lower_side ? !(b.lower > p.lower) : !(b.upper < p.upper)) continue;
      double push = 0;
      for (int i = 0; i < d_->nefc; ++i)
        if (d_->efc_type[i] == mjCNSTR_LIMIT_JOINT && d_->efc_id[i] == p.id) push += d_->efc_force[i];
      if (push <= b.max_torque) continue;
      b.overloaded = true;
    }
    setRange(f);
  }
}

double MujocoEngine::overloadPush(int finger) const {
  const Bounds& b = bounds_[finger];
  if (!b.overloaded) return 0;
  const double qj = q(proximal_[finger]);
  return qj < b.lower ? b.max_torque : qj > b.upper ? -b.max_torque : 0.0;
}

Transform MujocoEngine::distalTransform(int finger) const {
  // hand_model.hpp: joints[i] has child links[i + 1].
  return bodyPose(link_body_[static_cast<std::size_t>(distal_.at(finger).model + 1)]);
}

std::vector<std::pair<std::string, Transform>> MujocoEngine::linkTransforms() const {
  std::vector<std::pair<std::string, Transform>> out;
  for (std::size_t i = 0; i < hand_.links.size(); ++i) out.emplace_back(hand_.links[i].name, bodyPose(link_body_[i]));
  return out;
}

// The contact frame's normal points from geom1 to geom2 and a positive normal force pushes them
// apart: on geom2 along the normal, on geom1 against it. The point is MuJoCo's, in the overlap of
// the two surfaces grown by the pair's margin: within a margin (1 mm) of the object's mesh,
// where Bullet's lies on its margin.
std::vector<HandContact> MujocoEngine::handContacts() const {
  std::vector<HandContact> out;
  if (diverged_) return out;
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    if (c.exclude != 0 || c.efc_address < 0) continue;
    const bool object_first = geom_object_[c.geom1];
    const int link = object_first ? geom_link_[c.geom2] : geom_link_[c.geom1];
    if (link < 0 || (!object_first && !geom_object_[c.geom2])) continue;
    const int finger = link_finger_[static_cast<std::size_t>(link)];
    if (finger < 0) continue;
    mjtNum f[6];
    mj_contactForce(m_.get(), d_.get(), i, f);
    if (!(f[0] > 0)) continue;
    const Vec3 normal = vec3Of(c.frame);
    const Vec3 away = object_first ? normal : Vec3(-normal);  // from the object towards the finger
    out.push_back({finger, link_segment_[static_cast<std::size_t>(link)], vec3Of(c.pos), -away * Real(f[0]),
                   double(f[0])});
  }
  return out;
}

bool MujocoEngine::diverged() const {
  for (int w : kDivergenceWarnings)
    if (d_->warning[w].number > 0) return true;
  return false;
}

void MujocoEngine::step(const Vec3& load_n, const Vec3& load_nm) {
  ++steps_;
  if (diverged_) return;  // the data were reset: nothing left to simulate
  if (!stepProfilingEnabled()) {
    advance(load_n, load_nm);
    return;
  }
  // MuJoCo's timers accumulate over the data's life: this step's share is the difference.
  const mjTimerStat* timer = d_->timer;
  const auto make = [timer] { return timer[mjTIMER_POS_MAKE].duration + timer[mjTIMER_POS_PROJECT].duration; };
  const double t0 = profileClockS(), collision0 = timer[mjTIMER_POS_COLLISION].duration, make0 = make(),
               solve0 = timer[mjTIMER_CONSTRAINT].duration;
  advance(load_n, load_nm);
  profile_.step_s += profileClockS() - t0;
  profile_.collision_s += timer[mjTIMER_POS_COLLISION].duration - collision0;
  profile_.constraints_s += make() - make0;
  profile_.solver_s += timer[mjTIMER_CONSTRAINT].duration - solve0;
  ++profile_.steps;
  profile_.contacts += d_->ncon;
  profile_.rows += d_->nefc;
}

void MujocoEngine::advance(const Vec3& load_n, const Vec3& load_nm) {
  mj_step1(m_.get(), d_.get());
  control();
  mjtNum* xfrc = d_->xfrc_applied + 6 * object_body_;
  for (int i = 0; i < 3; ++i) {
    xfrc[i] = load_n[i];
    xfrc[3 + i] = load_nm[i];
  }
  mj_step2(m_.get(), d_.get());
  updateBounds();
  diverged_ = diverged();
  mj_kinematics(m_.get(), d_.get());  // link poses of the new state for the accessors
}

// Effective inertia of a joint: 1 / (M^-1)_ii, the inertia it shows when every other joint is
// free (the smallest, so the one that bounds the servo's stability).
double MujocoEngine::inertia(const Joint& j) const {
  const auto i = static_cast<std::size_t>(j.dof);
  unit_[i] = 1;
  mj_solveM(m_.get(), d_.get(), column_.data(), unit_.data(), 1);
  unit_[i] = 0;
  return 1.0 / column_[i];
}

double MujocoEngine::servo(const Joint& j, double target, double target_vel, double cap, double tau,
                           double* integral) const {
  const double I = inertia(j), kp = I / (tau * tau), kd = 2 * I / tau;
  const double error = target - q(j);
  *integral = std::clamp(*integral + kp * error * m_->opt.timestep / (kIntegralFactor * tau), -cap, cap);
  return std::clamp(d_->qfrc_bias[j.dof] + kp * error + kd * (target_vel - qd(j)) + *integral, -cap, cap);
}

double MujocoEngine::drive(const Joint& j, double speed, double upper, double cap, double tau, double* ref) const {
  const double I = inertia(j), kp = I / (tau * tau), kd = 2 * I / tau;
  const double qj = q(j);
  *ref = std::clamp(std::min(*ref + speed * m_->opt.timestep, upper), qj - cap / kp, qj + cap / kp);
  const double v = *ref < upper ? speed : 0.0;
  return std::clamp(d_->qfrc_bias[j.dof] + kp * (*ref - qj) + kd * (v - qd(j)), -cap, cap);
}

// Every drive of the hand, as HandInstance::preStep (bullet/src/hand_instance.cpp) drives Bullet's.
void MujocoEngine::control() {
  std::fill(d_->qfrc_applied, d_->qfrc_applied + m_->nv, 0.0);
  const double tau_mount = servoTimeConstant(kMountTimeConstantS), tau_joint = servoTimeConstant(kJointTimeConstantS);
  for (int k = 0; k < 4; ++k)
    d_->qfrc_applied[mount_[k].dof] = servo(mount_[k], mount_target_[k], mount_velocity_[k], mount_[k].effort,
                                            tau_mount, &mount_integral_[k]);
  for (int f = 0; f < 2; ++f) {
    const Joint& s = spread_[f];
    d_->qfrc_applied[s.dof] = servo(s, s.mimic_multiplier * spread_target_ + s.mimic_offset, 0.0, s.effort, tau_joint,
                                    &spread_integral_[f]);
  }
  for (int f = 0; f < 3; ++f) {
    const Joint& p = proximal_[f];
    const Joint& dj = distal_[f];
    double u = overloadPush(f);  // a bound that holds is the joint's range
    // Closing: a torque-limited velocity drive that stalls at contact; open: a position servo
    // on the pre-shape.
    if (closing_)
      u += drive(p, close_velocity_, p.upper, close_torque_[f], tau_joint, &proximal_ref_[f]);
    else
      u += servo(p, open_rad_[f], 0.0, p.effort, tau_joint, &proximal_integral_[f]);
    d_->qfrc_applied[p.dof] = u;
    if (broken_away_[f]) {
      // After the TorqueSwitch: the distal link's own velocity drive at the coupled speed.
      d_->qfrc_applied[dj.dof] = drive(dj, dj.mimic_multiplier * close_velocity_, dj.upper,
                                       std::min(close_torque_[f], dj.effort), tau_joint, &distal_ref_[f]);
      continue;
    }
    // The distal joint follows its proximal one through the URDF mimic relation; while closing
    // it holds at most twice the closing torque (the non-backdrivable drive, as Bullet's).
    const double hold = closing_ ? std::min(kDistalHoldTorques * close_torque_[f], dj.effort) : dj.effort;
    d_->qfrc_applied[dj.dof] = servo(dj, dj.mimic_multiplier * q(p) + dj.mimic_offset, dj.mimic_multiplier * qd(p),
                                     hold, tau_joint, &distal_integral_[f]);
  }
}

}  // namespace

std::unique_ptr<Engine> makeMujocoEngine(const EngineSetup& setup) { return std::make_unique<MujocoEngine>(setup); }

void enableMujocoProfiling() { mjcb_time = &profileClockS; }

}  // namespace gripsim::physics
