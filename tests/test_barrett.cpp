#include "gripsim/barrett.hpp"

#include <gtest/gtest.h>

using namespace gripsim;

TEST(Barrett, FingerLinesAtZeroSpreadFaceTheThumb) {
  const BarrettGeometry hand;
  const FingerLine f1 = fingerLine(hand, kF1, 0), f2 = fingerLine(hand, kF2, 0), t = fingerLine(hand, kThumb, 0);
  EXPECT_TRUE(f1.base_mm.isApprox(Vec2(-25, 0)));
  EXPECT_TRUE(f2.base_mm.isApprox(Vec2(25, 0)));
  EXPECT_TRUE(f1.push.isApprox(Vec2(0, 1)));
  EXPECT_TRUE(t.push.isApprox(Vec2(0, -1)));
  EXPECT_TRUE(t.knuckle_mm.isApprox(Vec2(0, 50)));
  EXPECT_TRUE(f1.knuckle_mm.isApprox(Vec2(-25, -50)));
}

TEST(Barrett, FingerLinesMeetOnTheThumbLine) {
  const BarrettGeometry hand;
  for (double deg : {10.0, 30.0, 60.0, 89.0}) {
    const double th = deg * kPi / 180;
    const FingerLine f1 = fingerLine(hand, kF1, th), f2 = fingerLine(hand, kF2, th);
    // F1's line reaches x = 0 at y = 25 cot(theta); F2 is its mirror image.
    const double t = 25.0 / f1.push.x();
    const Vec2 meet = f1.base_mm + t * f1.push;
    EXPECT_NEAR(meet.x(), 0, 1e-9);
    EXPECT_NEAR(meet.y(), 25.0 / std::tan(th), 1e-9);
    EXPECT_NEAR(f2.push.x(), -f1.push.x(), 1e-12);
    EXPECT_NEAR(f2.push.y(), f1.push.y(), 1e-12);
  }
}

TEST(Barrett, ReachRangeComesFromTheLinks) {
  const BarrettGeometry hand;
  EXPECT_NEAR(hand.maxReach(), 70 + 56 * std::cos(42 * kPi / 180), 1e-9);
  EXPECT_LT(hand.minReach(), 0);  // a closed finger curls in past its knuckle
  for (int i = 0; i <= 140; ++i) {
    const double r = hand.tipReach(i * kPi / 180);
    EXPECT_GE(r, hand.minReach() - 1e-9);
    EXPECT_LE(r, hand.maxReach() + 1e-9);
  }
}
