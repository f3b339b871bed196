#include "gripsim/barrett.hpp"

#include <cassert>
#include <functional>

namespace gripsim {

double BarrettGeometry::tipReach(double proximal_rad) const {
  const double distal_abs = proximal_rad + distal_offset_rad + distal_coupling * proximal_rad;
  return proximal_mm * std::cos(proximal_rad) + distal_mm * std::cos(distal_abs);
}

namespace {
// The reach over the proximal range, sampled finely enough (0.1 deg) for a sub-0.1 mm extreme.
template <typename Better>
double extremeReach(const BarrettGeometry& h, Better better) {
  constexpr int kSamples = 1400;
  double best = h.tipReach(0);
  for (int i = 1; i <= kSamples; ++i) {
    const double r = h.tipReach(h.proximal_max_rad * i / kSamples);
    if (better(r, best)) best = r;
  }
  return best;
}
}  // namespace

double BarrettGeometry::minReach() const { return extremeReach(*this, std::less<double>()); }
double BarrettGeometry::maxReach() const { return extremeReach(*this, std::greater<double>()); }

FingerLine fingerLine(const BarrettGeometry& hand, int finger, double spread_rad) {
  assert(finger >= 0 && finger <= 2);
  FingerLine f;
  if (finger == kThumb) {
    f.base_mm = {0, 0};
    f.push = {0, -1};
  } else {
    // F1 sits at x < 0 and turns towards +x as the spread opens; F2 is its mirror image.
    const double side = finger == kF1 ? -1.0 : 1.0;
    f.base_mm = {side * hand.spread_axis_offset_mm, 0};
    f.push = {-side * std::sin(spread_rad), std::cos(spread_rad)};
  }
  f.knuckle_mm = f.base_mm - hand.knuckle_offset_mm * f.push;
  return f;
}

}  // namespace gripsim
