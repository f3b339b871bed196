#include "gripsim/proportion.hpp"

#include <algorithm>
#include <cmath>

namespace gripsim {

Proportion wilsonInterval(int successes, int trials, double z) {
  Proportion out;
  out.successes = successes;
  out.trials = trials;
  if (trials <= 0) return out;
  const double n = trials, p = double(successes) / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z / (1 + z2 / n) * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n));
  out.p = p;
  out.lo = std::max(0.0, centre - half);
  out.hi = std::min(1.0, centre + half);
  return out;
}

}  // namespace gripsim
