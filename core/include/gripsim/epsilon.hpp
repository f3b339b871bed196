// The Ferrari-Canny epsilon quality (Ferrari and Canny 1992; GraspIt!, Dex-Net) of planar
// grips: the radius of the largest ball around the origin inside the grasp wrench space,
// a baseline to compare the thesis's twelve criteria with.
//
// Planar wrenches are (fx, fy, torque / L) with the torque about the object's centroid and
// L a characteristic length (characteristicLengthMm: the mean equivalent-ellipse semi-axis,
// the same length criterion C5 normalises with), so that all three components are forces.
// Each contact pushes with unit normal force; its Coulomb cone is linearised by its two edge
// forces n +- mu t, which is exact in the plane.
//   L1:   hull of the union of all contacts' edge wrenches (total normal force <= 1).
//   Linf: hull of the Minkowski sum of the contacts' truncated cones conv{0, edges}
//         (each contact's normal force <= 1 independently).
// The epsilon is 0, exactly, when the origin is not strictly inside the hull, i.e. when the
// grip is not in force closure (frictionless grips of three contacts never are in the plane).
//
// Built as the separate library gripsim_quality (core/CMakeLists.txt) because the convex
// hull comes from qhull (libqhull_r), and gripsim_core stays Eigen only.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "gripsim/configuration.hpp"
#include "gripsim/contour.hpp"
#include "gripsim/grasp.hpp"

namespace gripsim {

struct WrenchContact {
  Vec2 point_mm{0, 0};
  Vec2 inward_normal{0, 1};  // unit, into the object
};

struct WrenchSpaceParams {
  double mu = 0.4;                 // friction coefficient of the linearised cones
  Vec2 torque_origin_mm{0, 0};     // usually the object's centroid
  double characteristic_length_mm = 1.0;  // torque scale L, > 0
};

// The two edge wrenches (one when mu = 0) of a contact with unit normal force.
std::vector<Eigen::Vector3d> contactEdgeWrenches(const WrenchContact& c, const WrenchSpaceParams& p);

// Distance from the origin to the nearest facet of the convex hull of points (qhull); 0 when
// the hull is flat or the origin is not strictly inside.
double hullInnerRadius(const std::vector<Eigen::Vector3d>& points);

struct Epsilon {
  double l1 = 0;
  double linf = 0;
};
Epsilon ferrariCannyEpsilon(const std::vector<WrenchContact>& contacts, const WrenchSpaceParams& p);

// Mean of the contour's equivalent-ellipse semi-axes, mm.
double characteristicLengthMm(const Contour& c);

// Epsilon of a grasp's or configuration's contacts and inward normals on the contour, about
// its centroid, with the criterion friction mu.
Epsilon graspEpsilon(const Grasp& g, const Contour& c, double mu);
Epsilon configurationEpsilon(const Configuration& cfg, const Contour& c, double mu);

}  // namespace gripsim
