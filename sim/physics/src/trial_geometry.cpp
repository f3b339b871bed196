// The trial's pose geometry (trial_internal.hpp): the shared hand and partition caches, the
// fingers' contact angles, the grasp height and the pre-shape, and graspPose, the pose a robot
// executes.
#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

#include "gripsim/error.hpp"
#include "gripsim/polygon.hpp"
#include "gripsim/units.hpp"
#include "trial_internal.hpp"

namespace gripsim::physics {
namespace detail {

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
  const std::vector<Transform> frames = linkFramesInPalm(model, 0, {});
  std::array<double, 3> out{};
  for (int f = 0; f < 3; ++f) {
    const HandModel::Joint& j = model.joints[model.jointIndex(kProximalJointNames[f])];
    out[f] = (frames[model.linkIndex(j.parent)] * j.origin).translation.z() / kMmToM;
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

std::array<double, 16> columnMajorMm(const Transform& t) {
  std::array<double, 16> m{};
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) m[c * 4 + r] = t.rotation.m(r, c);
  for (int r = 0; r < 3; ++r) m[12 + r] = t.translation[r] / kMmToM;
  m[15] = 1;
  return m;
}

// Whether finger f's links, at the grasp pose with these proximal angles, come within
// kPreshapeClearanceMm of the object. The prism stands on the table and the hand comes straight
// down, so a link meets it exactly when the part of the link's hull below the object's top,
// seen from above, overlaps the outline: that shadow against each convex piece.
bool fingerOverObject(const HandModel& model, double spread_rad, int finger, const std::array<double, 3>& proximal_rad,
                      const Transform& palm, double height_mm, const std::vector<std::vector<Vec2>>& pieces_mm) {
  const std::vector<Transform> frames = linkFramesInPalm(model, spread_rad, proximal_rad);
  const double top_m = (height_mm + kPreshapeClearanceMm) * kMmToM;
  for (const char* joint : {kProximalJointNames[finger], kDistalJointNames[finger]}) {
    const int link_index = model.linkIndex(model.joints[model.jointIndex(joint)].child);
    const HandModel::Link& link = model.links[link_index];
    if (!link.collision) continue;
    const Transform t = palm * frames[link_index] * link.collision_origin;
    std::vector<Vec3> v;
    for (const auto& p : link.collision->vertices_m) v.push_back(t * Vec3(p[0], p[1], p[2]));
    std::vector<Vec2> shadow_mm;
    auto add = [&](const Vec3& p) { shadow_mm.emplace_back(p.x() / kMmToM, p.y() / kMmToM); };
    for (const Vec3& p : v)
      if (p.z() <= top_m) add(p);
    for (const auto& tri : link.collision->triangles)
      for (int e = 0; e < 3; ++e) {
        const Vec3 &a = v[tri[e]], &b = v[tri[(e + 1) % 3]];
        if ((a.z() - top_m) * (b.z() - top_m) < 0) add(a + (b - a) * Real((top_m - a.z()) / (b.z() - a.z())));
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
                                  const Transform& palm, double height_mm,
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
    const Transform t = linkFramesInPalm(model, cfg.spread_rad, angles)[link_index] * link.collision_origin;
    double best = -std::numeric_limits<double>::infinity();
    for (const auto& p : link.collision->vertices_m) {
      const Vec3 v = t * Vec3(p[0], p[1], p[2]);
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
}  // namespace detail

using namespace detail;

GraspPose graspPose(const Contour& contour, const Configuration& config, const PhysicsSettings& physics) {
  const std::shared_ptr<const HandModel> model =
      cachedHand(physics.hand_urdf.empty() ? defaultHandUrdf() : physics.hand_urdf);
  const BarrettGeometry geometry;
  GraspPose pose;
  std::array<double, 3> planned{};
  const double z_mm = graspHeightFor(*model, geometry, config, physics.object_height_mm, &planned);
  const Vec3 centre_m(Real(config.palm.centre_mm.x() * kMmToM), Real(config.palm.centre_mm.y() * kMmToM),
                      Real(z_mm * kMmToM));
  const Transform palm(Quat::axisAngle(Vec3(0, 0, 1), Real(config.palm.yaw_rad)), centre_m);
  pose.preshape_rad = preshapeFor(*model, config.spread_rad, planned, palm, physics.object_height_mm,
                                  cachedPartition(contour));
  pose.planned_rad = planned;
  for (int f = 0; f < 3; ++f) pose.closing_rad[f] = padContactAngle(*model, geometry, config, f, planned);
  pose.palm_x_mm = config.palm.centre_mm.x();
  pose.palm_y_mm = config.palm.centre_mm.y();
  pose.palm_z_mm = z_mm;
  pose.yaw_rad = config.palm.yaw_rad;
  pose.spread_rad = config.spread_rad;
  // In double precision (the Transform above is the trial's own, in the engines' Real).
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

}  // namespace gripsim::physics
