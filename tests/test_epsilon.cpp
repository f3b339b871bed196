// Ferrari-Canny epsilon: analytic cases, force closure, and a brute-force hull reference.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "gripsim/epsilon.hpp"

using namespace gripsim;

namespace {

WrenchSpaceParams params(double mu, double length_mm) {
  WrenchSpaceParams p;
  p.mu = mu;
  p.torque_origin_mm = {0, 0};
  p.characteristic_length_mm = length_mm;
  return p;
}

// A contact on a disk of radius r centred at the origin, at polar angle a.
WrenchContact onDisk(double r, double a) { return {r * unitFromAngle(a), -unitFromAngle(a)}; }

// Independent reference: every plane through three points that has all points on one side
// is a facet; the inner radius is the smallest origin-to-facet distance, 0 when the origin
// is on or outside one of them.
double bruteInnerRadius(const std::vector<Eigen::Vector3d>& w) {
  double best = std::numeric_limits<double>::infinity();
  bool any = false;
  for (std::size_t i = 0; i < w.size(); ++i)
    for (std::size_t j = i + 1; j < w.size(); ++j)
      for (std::size_t k = j + 1; k < w.size(); ++k) {
        Eigen::Vector3d n = (w[j] - w[i]).cross(w[k] - w[i]);
        if (n.norm() < 1e-9) continue;
        n.normalize();
        double lo = 0, hi = 0;
        for (const auto& q : w) {
          const double s = n.dot(q - w[i]);
          lo = std::min(lo, s);
          hi = std::max(hi, s);
        }
        if (lo < -1e-9 && hi > 1e-9) continue;  // points on both sides: not a facet
        const double d = std::abs(n.dot(w[i]));
        const double origin_side = n.dot(-w[i]);
        // Inside means the origin is on the side of the points.
        const bool inside = (hi > 1e-9) ? origin_side > 1e-12 : origin_side < -1e-12;
        if (!inside) return 0.0;
        best = std::min(best, d);
        any = true;
      }
  return any ? best : 0.0;
}

std::vector<Eigen::Vector3d> l1Points(const std::vector<WrenchContact>& cs, const WrenchSpaceParams& p) {
  std::vector<Eigen::Vector3d> w;
  for (const auto& c : cs)
    for (const auto& e : contactEdgeWrenches(c, p)) w.push_back(e);
  return w;
}

}  // namespace

TEST(Epsilon, FrictionlessDiskTripodIsNotForceClosure) {
  // Three frictionless contacts 120 deg apart on a disk all push through the centre: no
  // torque can be resisted, the wrench set is flat and epsilon is exactly zero.
  const std::vector<WrenchContact> cs{onDisk(40, 0), onDisk(40, 2 * kPi / 3), onDisk(40, 4 * kPi / 3)};
  const Epsilon e = ferrariCannyEpsilon(cs, params(0.0, 40));
  EXPECT_EQ(e.l1, 0.0);
  EXPECT_EQ(e.linf, 0.0);
}

TEST(Epsilon, FrictionalDiskTripodMatchesBruteForce) {
  const std::vector<WrenchContact> cs{onDisk(40, 0), onDisk(40, 2 * kPi / 3), onDisk(40, 4 * kPi / 3)};
  const auto p = params(0.4, 40);
  const Epsilon e = ferrariCannyEpsilon(cs, p);
  // The top and bottom facets are the planes torque/L = +-mu: at most mu away.
  EXPECT_GT(e.l1, 0.0);
  EXPECT_LE(e.l1, 0.4 + 1e-12);
  EXPECT_NEAR(e.l1, bruteInnerRadius(l1Points(cs, p)), 1e-9);
  EXPECT_GE(e.linf, e.l1);
}

TEST(Epsilon, AntipodalPairWithoutFrictionIsZero) {
  const std::vector<WrenchContact> cs{onDisk(30, 0), onDisk(30, kPi)};
  const Epsilon e = ferrariCannyEpsilon(cs, params(0.0, 30));
  EXPECT_EQ(e.l1, 0.0);
  EXPECT_EQ(e.linf, 0.0);
}

TEST(Epsilon, AntipodalPairWithFrictionAnalytic) {
  // Edge wrenches (-1, m, m), (-1, -m, -m), (1, m, -m), (1, -m, m) with L = r: a disphenoid
  // centred on the origin whose four congruent faces are m / sqrt(m^2 + 2) away.
  for (double mu : {0.1, 0.4, 1.0}) {
    const std::vector<WrenchContact> cs{onDisk(30, 0.3), onDisk(30, 0.3 + kPi)};
    const auto p = params(mu, 30);
    const Epsilon e = ferrariCannyEpsilon(cs, p);
    EXPECT_NEAR(e.l1, mu / std::sqrt(mu * mu + 2), 1e-12) << "mu " << mu;
    // Linf: the Minkowski sum of the two truncated cones, checked against brute force.
    std::vector<Eigen::Vector3d> sums{Eigen::Vector3d::Zero()};
    for (const auto& c : cs) {
      auto next = sums;
      for (const auto& s : sums)
        for (const auto& w : contactEdgeWrenches(c, p)) next.push_back(s + w);
      sums = next;
    }
    EXPECT_NEAR(e.linf, bruteInnerRadius(sums), 1e-9) << "mu " << mu;
    EXPECT_GT(e.linf, e.l1);
  }
}

TEST(Epsilon, AntipodalPairTorqueScalesWithCharacteristicLength) {
  // Doubling L halves the torque coordinate: the disphenoid with m' = m/2 in z.
  const std::vector<WrenchContact> cs{onDisk(30, 0), onDisk(30, kPi)};
  const auto p = params(0.4, 60);
  EXPECT_NEAR(ferrariCannyEpsilon(cs, p).l1, bruteInnerRadius(l1Points(cs, p)), 1e-9);
}

TEST(Epsilon, ZeroExactlyWhenForceClosureFails) {
  // Random triplets of contacts on a disk: the brute-force hull decides force closure.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(0, 2 * kPi), tilt(-0.3, 0.3);
  int closed = 0, open = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<WrenchContact> cs;
    for (int i = 0; i < 3; ++i) {
      WrenchContact c = onDisk(25, angle(rng));
      c.inward_normal = rotate(c.inward_normal, tilt(rng));  // not a disk any more: torques
      cs.push_back(c);
    }
    const auto p = params(0.3, 25);
    const double reference = bruteInnerRadius(l1Points(cs, p));
    const Epsilon e = ferrariCannyEpsilon(cs, p);
    if (reference == 0.0) {
      EXPECT_EQ(e.l1, 0.0);
      EXPECT_EQ(e.linf, 0.0);
      ++open;
    } else {
      EXPECT_NEAR(e.l1, reference, 1e-9);
      EXPECT_GE(e.linf, e.l1 - 1e-12);
      ++closed;
    }
  }
  EXPECT_GT(closed, 20);
  EXPECT_GT(open, 20);
}

TEST(Epsilon, InvariantUnderRotationAboutTheTorqueOrigin) {
  std::vector<WrenchContact> cs{onDisk(30, 0.1), onDisk(30, 2.2), onDisk(30, 4.0)};
  cs[0].inward_normal = rotate(cs[0].inward_normal, 0.2);
  const auto p = params(0.4, 30);
  const Epsilon a = ferrariCannyEpsilon(cs, p);
  for (auto& c : cs) {
    c.point_mm = rotate(c.point_mm, 1.1);
    c.inward_normal = rotate(c.inward_normal, 1.1);
  }
  const Epsilon b = ferrariCannyEpsilon(cs, p);
  EXPECT_GT(a.l1, 0.0);
  EXPECT_NEAR(a.l1, b.l1, 1e-12);
  EXPECT_NEAR(a.linf, b.linf, 1e-12);
}

TEST(Epsilon, HullInnerRadiusOfUnitCube) {
  std::vector<Eigen::Vector3d> cube;
  for (int i = 0; i < 8; ++i) cube.emplace_back(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
  EXPECT_NEAR(hullInnerRadius(cube), 1.0, 1e-12);
  for (auto& q : cube) q += Eigen::Vector3d(1.0, 0, 0);  // origin now on a face
  EXPECT_EQ(hullInnerRadius(cube), 0.0);
  for (auto& q : cube) q += Eigen::Vector3d(0.5, 0, 0);  // and outside
  EXPECT_EQ(hullInnerRadius(cube), 0.0);
}
