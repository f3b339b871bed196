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
  // The object's own height when its source has one (a mesh: its extent along the up axis),
  // mm; 0 when it has none (outlines, contour files, images). Not part of the selection.
  double height_mm = 0;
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

// The outline's own frame (docs/design.md §Pose invariance): origin at the area centroid,
// orientation and handedness fixed by the complex area moments c_n = integral of z^n dA (z about
// the centroid), so that any rotation, translation or mirror image of an outline has the same
// canonical outline up to rounding. toCanonical(p) = R(angle) M (p - origin), M flipping y when
// mirror.
struct CanonicalFrame {
  Vec2 origin_mm{0, 0};
  double angle_rad = 0;
  bool mirror = false;
  Vec2 dirToCanonical(const Vec2& d) const { return rotate(mirror ? Vec2(d.x(), -d.y()) : d, angle_rad); }
  Vec2 dirFromCanonical(const Vec2& d) const {
    const Vec2 r = rotate(d, -angle_rad);
    return mirror ? Vec2(r.x(), -r.y()) : r;
  }
  Vec2 toCanonical(const Vec2& p) const { return dirToCanonical(p - origin_mm); }
  Vec2 fromCanonical(const Vec2& q) const { return origin_mm + dirFromCanonical(q); }
};

// The lowest order n >= 2 whose moment is above rounding (relative to the area times the
// largest radius to the n) makes c_n real and positive; the n rotations and two handednesses
// this leaves are told apart by the other moments up to order 16, compared lexicographically
// at the same relative precision; exact ties are symmetries of the outline, any of them will
// do. Outlines without such a moment (a regular polygon of over 16 sides) put their farthest
// vertex on +x.
CanonicalFrame canonicalFrame(const Contour& c);

// The outline in its canonical frame, counter-clockwise, starting at its farthest vertex from
// the centroid (ties by larger x, then larger y).
Contour canonicalContour(const Contour& c, const CanonicalFrame& frame);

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
