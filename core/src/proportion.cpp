#include "gripsim/proportion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

double cohenKappa(long both, long first_only, long second_only, long neither) {
  const long items = both + first_only + second_only + neither;
  if (items <= 0) return std::numeric_limits<double>::quiet_NaN();
  const double n = double(items);
  const double po = double(both + neither) / n;
  // The counts' products are exact in a double: one rounding before the division.
  const double pe = (double(both + first_only) * double(both + second_only) +
                     double(neither + second_only) * double(neither + first_only)) /
                    (n * n);
  return pe < 1 ? (po - pe) / (1 - pe) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace gripsim
