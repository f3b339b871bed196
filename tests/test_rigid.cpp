// The physics' own math (rigid.hpp) against Bullet's LinearMath, bit for bit: every operation
// on random inputs gives exactly the floats Bullet's gives (the trials' results depend on it),
// and the Bullet adapter's conversions (bullet_math.hpp) copy them unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "gripsim/physics/bullet/bullet_math.hpp"
#include "gripsim/physics/rigid.hpp"

using namespace gripsim::physics;

namespace {

// The same float, bit for bit (a NaN equals itself).
bool same(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

::testing::AssertionResult sameVec(const Vec3& mine, const btVector3& bt) {
  for (int i = 0; i < 3; ++i)
    if (!same(mine[i], bt[i]))
      return ::testing::AssertionFailure() << "element " << i << ": " << mine[i] << " vs Bullet's " << bt[i];
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult sameRotation(const Rotation& mine, const btMatrix3x3& bt) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (!same(mine.m(r, c), bt[r][c]))
        return ::testing::AssertionFailure() << "(" << r << ", " << c << "): " << mine.m(r, c) << " vs " << bt[r][c];
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult sameTransform(const Transform& mine, const btTransform& bt) {
  if (auto r = sameRotation(mine.rotation, bt.getBasis()); !r) return r;
  return sameVec(mine.translation, bt.getOrigin());
}

::testing::AssertionResult sameQuat(const Quat& mine, const btQuaternion& bt) {
  const float a[4] = {mine.x, mine.y, mine.z, mine.w}, b[4] = {bt.x(), bt.y(), bt.z(), bt.w()};
  for (int i = 0; i < 4; ++i)
    if (!same(a[i], b[i])) return ::testing::AssertionFailure() << "element " << i << ": " << a[i] << " vs " << b[i];
  return ::testing::AssertionSuccess();
}

struct Random {
  std::mt19937 rng{20240229};
  float number(float scale = 1) { return std::uniform_real_distribution<float>(-scale, scale)(rng); }
  Vec3 vec(float scale = 1) { return Vec3(number(scale), number(scale), number(scale)); }
  Quat quat() {  // not quite unit, as a quaternion built from rounded numbers is
    return {number(), number(), number(), number()};
  }
  Transform transform() { return Transform(quat(), vec(0.5f)); }
};

constexpr int kCases = 2000;

}  // namespace

TEST(Rigid, VectorOperationsAreBulletsBitForBit) {
  Random r;
  for (int i = 0; i < kCases; ++i) {
    const Vec3 a = r.vec(), b = r.vec(2);
    const float s = r.number(10);
    ASSERT_TRUE(same(dot(a, b), toBt(a).dot(toBt(b))));
    ASSERT_TRUE(same(length(a), toBt(a).length()));
    ASSERT_TRUE(sameVec(cross(a, b), toBt(a).cross(toBt(b))));
    ASSERT_TRUE(sameVec(divided(a, s), toBt(a) / s));
    ASSERT_TRUE(sameVec(normalized(b), toBt(b).normalized()));
    ASSERT_TRUE(sameVec(a + b * s, toBt(a) + toBt(b) * s));
    ASSERT_TRUE(sameVec(a - b, toBt(a) - toBt(b)));
  }
}

TEST(Rigid, RotationsAndQuaternionsAreBulletsBitForBit) {
  Random r;
  for (int i = 0; i < kCases; ++i) {
    const Quat q = r.quat(), p = r.quat();
    const Vec3 axis = r.vec(), v = r.vec(3);
    const float angle = r.number(7);
    ASSERT_TRUE(sameQuat(Quat::axisAngle(axis, angle), btQuaternion(toBt(axis), angle)));
    ASSERT_TRUE(sameQuat(q * p, toBt(q) * toBt(p)));
    ASSERT_TRUE(sameQuat(q.inverse(), toBt(q).inverse()));
    ASSERT_TRUE(same(q.angleShortestPath(), toBt(q).getAngleShortestPath()));
    const Rotation R(q), S(p);
    ASSERT_TRUE(sameRotation(R, btMatrix3x3(toBt(q))));
    ASSERT_TRUE(sameVec(R * v, btMatrix3x3(toBt(q)) * toBt(v)));
    ASSERT_TRUE(sameRotation(R * S, btMatrix3x3(toBt(q)) * btMatrix3x3(toBt(p))));
    ASSERT_TRUE(sameRotation(R.transposed(), btMatrix3x3(toBt(q)).transpose()));
    btQuaternion back;
    btMatrix3x3(toBt(q)).getRotation(back);
    ASSERT_TRUE(sameQuat(R.quat(), back));
    // A general matrix takes every branch of the matrix-to-quaternion method.
    Rotation::Matrix m;
    for (int k = 0; k < 9; ++k) m(k / 3, k % 3) = r.number();
    btMatrix3x3(toBt(Rotation(m))).getRotation(back);
    ASSERT_TRUE(sameQuat(Rotation(m).quat(), back));
  }
}

TEST(Rigid, TransformsAreBulletsBitForBit) {
  Random r;
  for (int i = 0; i < kCases; ++i) {
    const Transform a = r.transform(), b = r.transform();
    const Vec3 v = r.vec(2);
    ASSERT_TRUE(sameVec(a * v, toBt(a) * toBt(v)));
    ASSERT_TRUE(sameTransform(a * b, toBt(a) * toBt(b)));
    ASSERT_TRUE(sameTransform(a.inverse(), toBt(a).inverse()));
    ASSERT_TRUE(sameTransform(a.inverse() * b, toBt(a).inverse() * toBt(b)));
    ASSERT_TRUE(sameTransform(Transform(Quat{1, 2, 3, 4}, v), btTransform(btQuaternion(1, 2, 3, 4), toBt(v))));
  }
}

TEST(Rigid, NonFiniteValuesPassThroughAsBulletsDo) {
  const float nan = std::nanf("");
  const Vec3 v(nan, 0, 0);
  EXPECT_TRUE(same(length(v), toBt(v).length()));
  EXPECT_TRUE(same(Quat{0, 0, 0, nan}.angleShortestPath(), btQuaternion(0, 0, 0, nan).getAngleShortestPath()));
}

TEST(Rigid, BulletConversionsCopyEveryFloat) {
  Random r;
  for (int i = 0; i < 100; ++i) {
    const Transform t = r.transform();
    ASSERT_TRUE(sameTransform(t, toBt(t)));
    ASSERT_TRUE(sameTransform(fromBt(toBt(t)), toBt(t)));
    const Quat q = r.quat();
    ASSERT_TRUE(sameQuat(fromBt(toBt(q)), toBt(q)));
  }
  EXPECT_TRUE(sameTransform(Transform(), btTransform::getIdentity()));
}
