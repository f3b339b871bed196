// Shared by the polygon and object-body tests: the checks a convex partition and a
// simplified outline must pass.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "gripsim/polygon.hpp"

namespace gripsim::testing {

// Every piece is convex and counter-clockwise, and the pieces' areas add up to the polygon's.
inline void expectValidPartition(const std::vector<Vec2>& poly) {
  const auto pieces = convexPartition(poly);
  ASSERT_FALSE(pieces.empty());
  double sum = 0;
  for (const auto& piece : pieces) {
    ASSERT_GE(piece.size(), 3u);
    for (std::size_t i = 0; i < piece.size(); ++i) {
      const Vec2& a = piece[i];
      const Vec2& b = piece[(i + 1) % piece.size()];
      const Vec2& c = piece[(i + 2) % piece.size()];
      EXPECT_GE(cross(b - a, c - b), -1e-9 * (b - a).norm() * (c - b).norm())
          << "reflex vertex in a piece";
    }
    EXPECT_GT(polygonArea(piece), 0);
    sum += polygonArea(piece);
  }
  EXPECT_NEAR(sum, polygonArea(poly), 1e-9 * polygonArea(poly));
}

// Every dropped vertex lies within tol_mm of the simplified outline, and the collision
// pieces of the simplified outline still tile it (area within tol_mm times the perimeter).
inline void expectSimplifiedWithin(const std::vector<Vec2>& v, double tol_mm) {
  const auto simple = simplifyOutline(v, tol_mm);
  ASSERT_GE(simple.size(), 3u);
  ASSERT_LE(simple.size(), v.size());
  for (const auto& p : v) {
    double best = 1e9;
    for (std::size_t i = 0; i < simple.size(); ++i) {
      const Vec2 a = simple[i], b = simple[(i + 1) % simple.size()];
      const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      best = std::min(best, (a + t * (b - a) - p).norm());
    }
    EXPECT_LE(best, tol_mm + 1e-9);
  }
  double perimeter_mm = 0, sum = 0;
  for (std::size_t i = 0; i < v.size(); ++i) perimeter_mm += (v[(i + 1) % v.size()] - v[i]).norm();
  for (const auto& piece : collisionPieces(v, tol_mm)) sum += polygonArea(piece);
  EXPECT_NEAR(sum, polygonArea(v), tol_mm * perimeter_mm);
}

}  // namespace gripsim::testing
