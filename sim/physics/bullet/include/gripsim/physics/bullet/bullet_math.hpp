// The Bullet adapter's boundary: the physics' own math (rigid.hpp) to and from LinearMath's.
// Every conversion copies the scalars as they are: both are single precision.
#pragma once

#include <type_traits>

#include <LinearMath/btTransform.h>

#include "gripsim/physics/rigid.hpp"

namespace gripsim::physics {

// Bullet is linked in single precision (sim/CMakeLists.txt) and the protocol's geometry is in
// its operations (rigid.hpp): linking bullet-float64 means Real becomes double too, a change
// of every result.
static_assert(std::is_same_v<btScalar, Real>, "physics::Real must be Bullet's btScalar");

inline btVector3 toBt(const Vec3& v) { return btVector3(v[0], v[1], v[2]); }
inline Vec3 fromBt(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }

inline btMatrix3x3 toBt(const Rotation& r) {
  const auto& m = r.m;
  return btMatrix3x3(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2));
}
inline Rotation fromBt(const btMatrix3x3& b) {
  Rotation::Matrix m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = b[r][c];
  return Rotation(m);
}

inline btTransform toBt(const Transform& t) { return btTransform(toBt(t.rotation), toBt(t.translation)); }
inline Transform fromBt(const btTransform& t) { return Transform(fromBt(t.getBasis()), fromBt(t.getOrigin())); }

inline btQuaternion toBt(const Quat& q) { return btQuaternion(q.x, q.y, q.z, q.w); }
inline Quat fromBt(const btQuaternion& q) { return {q.x(), q.y(), q.z(), q.w()}; }

}  // namespace gripsim::physics
