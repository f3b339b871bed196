// Barrett BH8 planar kinematics seen from above (thesis 2.3, docs/design.md §Barrett geometry).
// The single source of the hand's dimensions: the URDF and meshes in models/barrett are generated
// from it.
#pragma once

#include <array>

#include "gripsim/geometry.hpp"

namespace gripsim {

struct BarrettGeometry {
  double spread_axis_offset_mm = 25.0;  // F1, F2 spread axes at (-25, 0), (+25, 0) in the palm frame
  double knuckle_offset_mm = 50.0;      // proximal axis 50 mm out from the spread axis (thumb: from the palm centre)
  double proximal_mm = 70.0;            // proximal link, knuckle to distal joint
  double distal_mm = 56.0;              // distal joint to the middle of the pad
  double distal_offset_rad = 42.0 * kPi / 180.0;  // distal angle at proximal 0
  double distal_coupling = 1.0 / 3.0;   // distal angle = offset + coupling * proximal
  double proximal_max_rad = 140.0 * kPi / 180.0;  // proximal joint range [0, max]
  double spread_max_rad = kPi;          // mechanical spread range [0, pi]
  double pad_thickness_mm = 9.5;        // link axis to pad surface

  // Horizontal distance of the fingertip from the knuckle axis, outward positive, for a
  // proximal angle q (0 = finger flat and straight out, closing towards the palm normal).
  double tipReach(double proximal_rad) const;
  // The range of horizontal contact distances from the knuckle a finger can reach over its
  // proximal range (the tip curls back out near the end of the range, so not monotone).
  double minReach() const;
  double maxReach() const;
};

// Palm frame: origin at the palm centre, +y towards the thumb. The thumb F3's knuckle is at
// (0, +50) and it pushes along -y; F1 (x < 0) and F2 (x > 0) push from their spread axes at
// angle spread to +y, towards the thumb line, mirror images of each other.
struct PalmPose {
  Vec2 centre_mm{0, 0};
  double yaw_rad = 0;  // world angle of the palm's +x axis
  Vec2 toWorld(const Vec2& p_palm) const { return centre_mm + rotate(p_palm, yaw_rad); }
  Vec2 dirToWorld(const Vec2& d_palm) const { return rotate(d_palm, yaw_rad); }
  Vec2 toPalm(const Vec2& p_world) const { return rotate(p_world - centre_mm, -yaw_rad); }
};

// Finger index: 0 = F1, 1 = F2, 2 = F3 (thumb).
constexpr int kF1 = 0, kF2 = 1, kThumb = 2;

// The base point of a finger's line in the palm frame (spread axis; palm centre for F3),
// its unit push direction, and its knuckle, for a given spread.
struct FingerLine {
  Vec2 base_mm, push, knuckle_mm;
};
FingerLine fingerLine(const BarrettGeometry& hand, int finger, double spread_rad);

}  // namespace gripsim
