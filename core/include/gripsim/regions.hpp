// Grasping regions (thesis 2.1, docs/design.md §Regions): straight segments fitted to runs of
// contour samples whose curvature changes slowly, with a minimum length and bounded turning.
#pragma once

#include <string>
#include <vector>

#include "gripsim/contour.hpp"
#include "gripsim/error.hpp"

namespace gripsim {

struct RegionParams {
  double sample_spacing_mm = 1.0;      // contour resampling step
  double curvature_window_mm = 10.0;   // local curvature = turning over this arc length
  double max_curvature_rate = 0.04;    // rad per mm: a faster change of curvature breaks a run
  double max_turning_rad = 0.35;       // accumulated turning of one region (about 20 deg)
  double max_abs_curvature = 0.6;      // rad per window: sharper points never join a region
  double min_region_mm = 6.0;          // shortest usable region (finger contact zone)
  double fit_tolerance_mm = 0.3;       // a run's segment extends over neighbouring samples this close to it
  // The first parameter out of its range; empty() when all are valid.
  ParamProblem validate() const;
};

struct Region {
  int index = 0;                // position along the contour, counter-clockwise from 0
  Vec2 a_mm{0, 0}, b_mm{0, 0};  // segment end points, a before b counter-clockwise
  Vec2 inward_normal{0, 0};     // unit, pointing into the object
  double curvature = 0;         // average sample curvature (rho), concave > 0
  double length_mm() const { return (b_mm - a_mm).norm(); }
};

std::vector<Region> extractRegions(const Contour& c, const RegionParams& params = {});

}  // namespace gripsim
