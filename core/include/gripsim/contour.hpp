// The object seen from above: a closed, simple, counter-clockwise polygon in mm,
// with the features of thesis section 4.1 (area, centroid, inertia axes).
#pragma once

#include <string>
#include <vector>

#include "gripsim/geometry.hpp"

namespace gripsim {

struct Contour {
  std::string name;              // shape name or file it came from
  std::vector<Vec2> vertices;    // mm, counter-clockwise, no repeated closing vertex
  double area_mm2 = 0;           // enclosed area, positive
  Vec2 centroid_mm{0, 0};        // area centroid (the thesis's C)
  double perimeter_mm = 0;
  double major_axis_rad = 0;     // direction of the major principal inertia axis
  double semi_major_mm = 0;      // semi-axes of the ellipse with the same second moments
  double semi_minor_mm = 0;      // (the thesis's l_axis, s_axis)
};

// Builds a contour from raw vertices: drops exact consecutive duplicates, orients it
// counter-clockwise, computes the features. Throws InputError(source, ...) when there are
// fewer than three distinct vertices, a non-finite or absurdly large coordinate, zero area,
// or a self-intersecting outline.
Contour makeContour(std::vector<Vec2> vertices, const std::string& source);

// A rigid copy: rotated by angle_rad about the origin, then translated; mirror flips x
// first. Used by invariance tests and by the stability analysis.
Contour transformContour(const Contour& c, double angle_rad, const Vec2& translation_mm,
                         bool mirror = false);

// A point sampled uniformly along the contour, with its local curvature.
struct ContourSample {
  Vec2 p_mm;
  Vec2 tangent;      // unit, along the counter-clockwise direction
  double arc_mm;     // arc length from the first sample
  double curvature;  // signed turning over the curvature window, rad; concave > 0
};

// Resamples at equal spacing (about spacing_mm) starting from a canonical vertex (the one
// farthest from the centroid), so that rigid motions and mirror images give the same set
// of samples. curvature_window_mm sets the scale of the local curvature: the turning
// angle of the contour between the points half a window before and after the sample.
std::vector<ContourSample> sampleContour(const Contour& c, double spacing_mm,
                                         double curvature_window_mm);

}  // namespace gripsim
