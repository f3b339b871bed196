// The physics' own small math (docs/design.md §Units): vectors, rotations, quaternions and
// rigid transforms on Eigen, in SI, the types of the Engine interface and of the trial
// protocol's geometry, so that neither speaks an engine's types.
//
// In single precision, with every product, sum and root in the order Bullet's LinearMath takes
// them (scalar, no SSE in its API on this platform): the protocol's geometry was computed in
// those operations, so the trials' results do not change by a bit (tests/test_rigid.cpp checks
// each operation against Bullet's on random inputs). Eigen's own dot(), norm(), matrix product
// and v / s associate or round differently (v / s divides where Bullet multiplies by 1 / s):
// use the functions here for them. Element-wise sums, differences and scalar products are
// Eigen's and exact either way.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace gripsim::physics {

using Real = float;
using Vec3 = Eigen::Matrix<Real, 3, 1>;

inline Real dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return Vec3(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]);
}
inline Real length(const Vec3& v) { return std::sqrt(dot(v, v)); }
// v scaled by 1 / s.
inline Vec3 divided(const Vec3& v, Real s) { return v * (Real(1) / s); }
inline Vec3 normalized(const Vec3& v) { return divided(v, length(v)); }

// A rotation as a unit quaternion.
struct Quat {
  Real x = 0, y = 0, z = 0, w = 1;

  // The rotation by angle_rad about axis (any length but zero).
  static Quat axisAngle(const Vec3& axis, Real angle_rad) {
    const Real s = std::sin(angle_rad * Real(0.5)) / length(axis);
    return {axis[0] * s, axis[1] * s, axis[2] * s, std::cos(angle_rad * Real(0.5))};
  }
  Quat inverse() const { return {-x, -y, -z, w}; }
  // The rotation's angle, in [0, pi] for a unit quaternion (rad).
  Real angleShortestPath() const {
    const Real c = std::clamp(w >= 0 ? w : -w, Real(-1), Real(1));
    return Real(2) * std::acos(c);
  }
};

inline Quat operator*(const Quat& a, const Quat& b) {
  return {a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y, a.w * b.y + a.y * b.w + a.z * b.x - a.x * b.z,
          a.w * b.z + a.z * b.w + a.x * b.y - a.y * b.x, a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
}

// A rotation matrix. Its products are its own (rows times columns, summed in index order), not
// Eigen's; the matrix m is there to read and to fill.
struct Rotation {
  using Matrix = Eigen::Matrix<Real, 3, 3>;
  Matrix m = Matrix::Identity();

  Rotation() = default;
  explicit Rotation(const Matrix& matrix) : m(matrix) {}
  // The matrix of a quaternion of any length but zero.
  explicit Rotation(const Quat& q) {
    const Real s = Real(2) / (q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    const Real xs = q.x * s, ys = q.y * s, zs = q.z * s;
    const Real wx = q.w * xs, wy = q.w * ys, wz = q.w * zs;
    const Real xx = q.x * xs, xy = q.x * ys, xz = q.x * zs;
    const Real yy = q.y * ys, yz = q.y * zs, zz = q.z * zs;
    m << Real(1) - (yy + zz), xy - wz, xz + wy, xy + wz, Real(1) - (xx + zz), yz - wx, xz - wy, yz + wx,
        Real(1) - (xx + yy);
  }

  Vec3 column(int c) const { return m.col(c); }
  Rotation transposed() const { return Rotation(Matrix(m.transpose())); }
  // The quaternion of the rotation (Shepperd's method).
  Quat quat() const {
    Real t[4];
    const Real trace = m(0, 0) + m(1, 1) + m(2, 2);
    if (trace > Real(0)) {
      Real s = std::sqrt(trace + Real(1));
      t[3] = s * Real(0.5);
      s = Real(0.5) / s;
      t[0] = (m(2, 1) - m(1, 2)) * s;
      t[1] = (m(0, 2) - m(2, 0)) * s;
      t[2] = (m(1, 0) - m(0, 1)) * s;
    } else {
      const int i = m(0, 0) < m(1, 1) ? (m(1, 1) < m(2, 2) ? 2 : 1) : (m(0, 0) < m(2, 2) ? 2 : 0);
      const int j = (i + 1) % 3, k = (i + 2) % 3;
      Real s = std::sqrt(m(i, i) - m(j, j) - m(k, k) + Real(1));
      t[i] = s * Real(0.5);
      s = Real(0.5) / s;
      t[3] = (m(k, j) - m(j, k)) * s;
      t[j] = (m(j, i) + m(i, j)) * s;
      t[k] = (m(k, i) + m(i, k)) * s;
    }
    return {t[0], t[1], t[2], t[3]};
  }
};

inline Vec3 operator*(const Rotation& r, const Vec3& v) {
  const auto& m = r.m;
  return Vec3(m(0, 0) * v[0] + m(0, 1) * v[1] + m(0, 2) * v[2], m(1, 0) * v[0] + m(1, 1) * v[1] + m(1, 2) * v[2],
              m(2, 0) * v[0] + m(2, 1) * v[1] + m(2, 2) * v[2]);
}

inline Rotation operator*(const Rotation& a, const Rotation& b) {
  Rotation::Matrix out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out(i, j) = a.m(i, 0) * b.m(0, j) + a.m(i, 1) * b.m(1, j) + a.m(i, 2) * b.m(2, j);
  return Rotation(out);
}

// A rigid transform: x -> rotation * x + translation. The identity by default.
struct Transform {
  Rotation rotation;
  Vec3 translation = Vec3::Zero();

  Transform() = default;
  Transform(const Rotation& r, const Vec3& t) : rotation(r), translation(t) {}
  Transform(const Quat& q, const Vec3& t) : rotation(q), translation(t) {}

  Transform inverse() const {
    const Rotation inv = rotation.transposed();
    return {inv, inv * Vec3(-translation)};
  }
  Quat quat() const { return rotation.quat(); }
};

inline Vec3 operator*(const Transform& t, const Vec3& v) { return t.rotation * v + t.translation; }
inline Transform operator*(const Transform& a, const Transform& b) {
  return {a.rotation * b.rotation, a * b.translation};
}

}  // namespace gripsim::physics
