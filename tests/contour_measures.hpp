// Shared by the input-reader tests: measures of a loaded outline to check its scale.
#pragma once

#include <algorithm>
#include <cmath>

#include "gripsim/contour.hpp"

namespace gripsim::testing {

// The longer side of the outline's axis-aligned bounding box, mm.
inline double longestSide(const Contour& c) {
  double min_x = INFINITY, max_x = -INFINITY, min_y = INFINITY, max_y = -INFINITY;
  for (const auto& p : c.vertices) {
    min_x = std::min(min_x, p.x()), max_x = std::max(max_x, p.x());
    min_y = std::min(min_y, p.y()), max_y = std::max(max_y, p.y());
  }
  return std::max(max_x - min_x, max_y - min_y);
}

}  // namespace gripsim::testing
