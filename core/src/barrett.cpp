#include "gripsim/barrett.hpp"
#include "gripsim/error.hpp"

#include <algorithm>
#include <functional>

namespace gripsim {

double BarrettGeometry::tipReach(double proximal_rad) const {
  const double distal_abs = proximal_rad + distal_offset_rad + distal_coupling * proximal_rad;
  return proximal_mm * std::cos(proximal_rad) + distal_mm * std::cos(distal_abs);
}

namespace {
// The extreme reach over the proximal range: a 1-degree scan, then golden section around the
// best sample (the reach is smooth), so that it costs microseconds, not a fine scan.
template <typename Better>
double extremeReach(const BarrettGeometry& h, Better better) {
  const int steps = std::max(1, static_cast<int>(std::ceil(h.proximal_max_rad / (kPi / 180))));
  const double step = h.proximal_max_rad / steps;
  int best_i = 0;
  for (int i = 1; i <= steps; ++i)
    if (better(h.tipReach(i * step), h.tipReach(best_i * step))) best_i = i;
  double lo = std::max(0.0, (best_i - 1) * step), hi = std::min(h.proximal_max_rad, (best_i + 1) * step);
  const double gr = 0.5 * (std::sqrt(5.0) - 1);
  for (int it = 0; it < 40; ++it) {
    const double a = hi - gr * (hi - lo), b = lo + gr * (hi - lo);
    if (better(h.tipReach(a), h.tipReach(b))) hi = b; else lo = a;
  }
  double best = h.tipReach(best_i * step);
  for (double q : {lo, hi, 0.5 * (lo + hi)})
    if (better(h.tipReach(q), best)) best = h.tipReach(q);
  return best;
}
}  // namespace

double BarrettGeometry::minReach() const { return extremeReach(*this, std::less<double>()); }
double BarrettGeometry::maxReach() const { return extremeReach(*this, std::greater<double>()); }

FingerLine fingerLine(const BarrettGeometry& hand, int finger, double spread_rad) {
  GRIPSIM_DEMAND(finger >= 0 && finger <= 2);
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
