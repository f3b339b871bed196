// Small planar helpers shared by the core. Lengths in mm, angles in radians.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "gripsim/units.hpp"

namespace gripsim {

using Vec2 = Eigen::Vector2d;

// Lengths, counts and moments equal within this fraction are ties, decided the same way in
// every pose: above the rounding of a moved outline and of coordinates written to six digits.
constexpr double kRelativeTolerance = 1e-6;

// Nearest integer, halves (within the tolerance) rounded down: a length that is an exact
// multiple of half a step (a 300.5 mm perimeter in 1 mm samples, a 2.5-sample window) gives
// the same count whatever the rounding of the pose it was measured in.
inline long roundCount(double x) {
  return static_cast<long>(std::ceil(x - 0.5 - kRelativeTolerance * std::max(1.0, std::abs(x))));
}

// z-component of the 3D cross product: > 0 when b is counter-clockwise from a.
inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Rotates v counter-clockwise by 90 degrees.
inline Vec2 perpLeft(const Vec2& v) { return {-v.y(), v.x()}; }

inline Vec2 rotate(const Vec2& v, double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

inline Vec2 unitFromAngle(double angle_rad) { return {std::cos(angle_rad), std::sin(angle_rad)}; }

// Unsigned angle between two non-zero vectors, in [0, pi].
inline double angleBetween(const Vec2& a, const Vec2& b) {
  return std::atan2(std::abs(cross(a, b)), a.dot(b));
}

// Mirror image of p across the line through o with unit direction u.
inline Vec2 reflectAcrossLine(const Vec2& p, const Vec2& o, const Vec2& u) {
  const Vec2 d = p - o;
  return o + 2.0 * d.dot(u) * u - d;
}

}  // namespace gripsim
