// Ferrari-Canny epsilon of planar grips in the (fx, fy, torque / L) wrench space (Ferrari
// and Canny 1992), convex hulls by qhull.
#include "gripsim/epsilon.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Eigenvalues>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace gripsim {

std::vector<Eigen::Vector3d> contactEdgeWrenches(const WrenchContact& c, const WrenchSpaceParams& p) {
  const Vec2 t = perpLeft(c.inward_normal);
  const Vec2 r = c.point_mm - p.torque_origin_mm;
  std::vector<Eigen::Vector3d> w;
  for (double side : {+1.0, -1.0}) {
    const Vec2 f = c.inward_normal + side * p.mu * t;
    w.emplace_back(f.x(), f.y(), cross(r, f) / p.characteristic_length_mm);
    if (p.mu == 0) break;  // both edges are the normal
  }
  return w;
}

double hullInnerRadius(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 4) return 0.0;
  // A flat set has no interior; qhull would refuse it anyway ("initial simplex is flat").
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double scale = 0;
  for (const auto& q : points) {
    mean += q;
    scale = std::max(scale, q.cwiseAbs().maxCoeff());
  }
  if (!(scale > 0) || !std::isfinite(scale)) return 0.0;
  mean /= double(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& q : points) scatter += (q - mean) * (q - mean).transpose();
  const double thinnest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvalues()(0);
  if (thinnest <= 1e-18 * scale * scale * double(points.size())) return 0.0;

  std::vector<coordT> coords;
  coords.reserve(points.size() * 3);
  for (const auto& q : points) coords.insert(coords.end(), {q.x(), q.y(), q.z()});
  qhT qh_storage;
  qhT* qh = &qh_storage;
  // qhull reports problems on errfile; they become a zero epsilon here, not console noise.
  FILE* quiet = std::fopen("/dev/null", "w");
  qh_zero(qh, quiet);
  char options[] = "qhull Qt";
  const int exitcode = qh_new_qhull(qh, 3, int(points.size()), coords.data(), False, options,
                                    nullptr, quiet);
  double radius = std::numeric_limits<double>::infinity();
  if (exitcode == 0) {
    facetT* facet;
    // Outward unit normals: a point x is inside when normal . x + offset <= 0.
    FORALLfacets { radius = std::min(radius, -facet->offset); }
  } else {
    radius = 0.0;
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (quiet) std::fclose(quiet);
  // On the boundary (within rounding) or outside: no force closure, exactly zero.
  return radius > 1e-12 * scale ? radius : 0.0;
}

Epsilon ferrariCannyEpsilon(const std::vector<WrenchContact>& contacts, const WrenchSpaceParams& p) {
  Epsilon e;
  std::vector<Eigen::Vector3d> l1;
  std::vector<Eigen::Vector3d> linf{Eigen::Vector3d::Zero()};
  for (const auto& c : contacts) {
    const auto edges = contactEdgeWrenches(c, p);
    l1.insert(l1.end(), edges.begin(), edges.end());
    // Minkowski sum with conv{0, edges}: every partial sum plus every partial sum + an edge.
    std::vector<Eigen::Vector3d> next = linf;
    for (const auto& s : linf)
      for (const auto& w : edges) next.push_back(s + w);
    linf = std::move(next);
  }
  e.l1 = hullInnerRadius(l1);
  e.linf = hullInnerRadius(linf);
  return e;
}

double characteristicLengthMm(const Contour& c) { return 0.5 * (c.semi_major_mm + c.semi_minor_mm); }

namespace {

Epsilon epsilonOf(const std::array<Vec2, 3>& points, const std::array<Vec2, 3>& normals,
                  const Contour& c, double mu) {
  std::vector<WrenchContact> contacts;
  for (int i = 0; i < 3; ++i) contacts.push_back({points[i], normals[i]});
  WrenchSpaceParams p;
  p.mu = mu;
  p.torque_origin_mm = c.centroid_mm;
  p.characteristic_length_mm = characteristicLengthMm(c);
  return ferrariCannyEpsilon(contacts, p);
}

}  // namespace

Epsilon graspEpsilon(const Grasp& g, const Contour& c, double mu) {
  return epsilonOf(g.contacts_mm, g.normals, c, mu);
}

Epsilon configurationEpsilon(const Configuration& cfg, const Contour& c, double mu) {
  return epsilonOf(cfg.contacts_mm, cfg.normals, c, mu);
}

}  // namespace gripsim
