// Small planar helpers shared by the core. Lengths in mm, angles in radians.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace gripsim {

using Vec2 = Eigen::Vector2d;

constexpr double kPi = 3.14159265358979323846;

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
