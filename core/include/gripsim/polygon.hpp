// Planar polygons (mm): signed area, exact convex partition, outline simplification and the
// mass properties of the prism a contour is extruded to (docs/design.md §Object). Eigen only: the
// physics builds its collision pieces from these, the renderer its caps.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "gripsim/geometry.hpp"

namespace gripsim {

// Signed area (mm^2) of a polygon, positive when counter-clockwise.
double polygonArea(const std::vector<Vec2>& polygon_mm);

// Exact convex partition of a simple counter-clockwise polygon (mm): ear-clipping
// triangulation, then Hertel-Mehlhorn removal of every diagonal whose removal keeps both
// endpoints convex (at most four times the optimal piece count). Collinear vertices are
// dropped first. Each piece is counter-clockwise. Throws InputError("contour", ...) when the
// polygon cannot be triangulated (self-intersecting or degenerate).
std::vector<std::vector<Vec2>> convexPartition(const std::vector<Vec2>& ccw_polygon_mm);

// Douglas-Peucker simplification of a closed outline: every dropped vertex lies within
// tolerance_mm of the kept outline.
std::vector<Vec2> simplifyOutline(const std::vector<Vec2>& polygon_mm, double tolerance_mm);
// The convex pieces of the collision shape: the outline simplified within tolerance_mm
// (noisy silhouettes otherwise give a hundred slivers, and the solver pays for every piece on
// the table), then partitioned exactly; the unsimplified outline if simplifying breaks it.
std::vector<std::vector<Vec2>> collisionPieces(const std::vector<Vec2>& ccw_polygon_mm, double tolerance_mm);

// Convex hull of a planar point set, counter-clockwise, without collinear points (Andrew's
// monotone chain; written here because qhull's set-up costs more than the hull of the few
// dozen points a trial asks for). Fewer than three distinct points come back as they are.
std::vector<Vec2> convexHull(std::vector<Vec2> points);
// Whether two convex counter-clockwise polygons come closer than clearance_mm: no axis
// normal to an edge of either separates them by more than that (separating axis theorem).
bool convexPolygonsWithin(const std::vector<Vec2>& a, const std::vector<Vec2>& b, double clearance_mm);

// Mass properties of a polygon extruded from z = 0 to z = height_mm with uniform density.
struct PrismMassProperties {
  double mass_kg = 0;
  Eigen::Vector3d centre_mm{0, 0, 0};       // centre of mass in the contour frame
  Eigen::Matrix3d inertia_kgmm2;            // about the centre, contour axes
  double principal_angle_rad = 0;           // rotation about z from contour x to body x
  Eigen::Vector3d principal_kgmm2{0, 0, 0}; // moments about the body (principal) axes
};
PrismMassProperties prismMassProperties(const std::vector<Vec2>& polygon_mm, double height_mm,
                                        double mass_kg);

}  // namespace gripsim
