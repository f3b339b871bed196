// Grasp generation (thesis 2.2 and 2.4; docs/design.md §Grasps).
#include "gripsim/grasp.hpp"
#include "gripsim/error.hpp"

#include <algorithm>
#include <sstream>

#include "gripsim/polygon.hpp"

namespace gripsim {

ParamProblem GraspParams::validate() const {
  std::ostringstream e;
  if (!(generation_mu > 0) || !(generation_mu < 10)) {
    e << "must be in (0, 10), got " << generation_mu;
    return {"generation_mu", e.str()};
  }
  if (!(finger_gap_mm > 0) || !std::isfinite(finger_gap_mm)) {
    e << "must be a positive number of mm, got " << finger_gap_mm;
    return {"finger_gap_mm", e.str()};
  }
  return {};
}

namespace {

// Half-plane {x : (x - point) . normal >= 0}.
struct HalfPlane {
  Vec2 point, normal;
};

using Polygon = std::vector<Vec2>;

// Sutherland-Hodgman clip of a convex polygon by one half-plane. Written by hand: at most a
// dozen vertices, and a general polygon library would cost more than the clip itself.
Polygon clip(const Polygon& poly, const HalfPlane& h) {
  Polygon out;
  out.reserve(poly.size() + 1);
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2& p = poly[i];
    const Vec2& q = poly[(i + 1) % n];
    const double dp = (p - h.point).dot(h.normal), dq = (q - h.point).dot(h.normal);
    if (dp >= 0) out.push_back(p);
    if ((dp >= 0) != (dq >= 0)) out.push_back(p + (dp / (dp - dq)) * (q - p));
  }
  return out;
}

Vec2 polygonCentroid(const Polygon& p) {
  Vec2 acc{0, 0};
  double a = 0;
  for (size_t i = 0, n = p.size(); i < n; ++i) {
    const double k = cross(p[i], p[(i + 1) % n]);
    acc += (p[i] + p[(i + 1) % n]) * k;
    a += k;
  }
  return acc / (3.0 * a);
}

// The friction cone of a region (thesis figure 2.2(a)): bounded by the segment and the two
// extreme rays, i.e. three half-planes.
std::array<HalfPlane, 3> frictionCone(const Region& r, double friction_angle) {
  const Vec2 dir = (r.b_mm - r.a_mm).normalized();
  return {HalfPlane{r.a_mm, r.inward_normal}, HalfPlane{r.a_mm, rotate(dir, friction_angle)},
          HalfPlane{r.b_mm, rotate(-dir, -friction_angle)}};
}

// The band of points whose perpendicular foot falls on the segment.
std::array<HalfPlane, 2> normalStrip(const Region& r) {
  const Vec2 dir = (r.b_mm - r.a_mm).normalized();
  return {HalfPlane{r.a_mm, dir}, HalfPlane{r.b_mm, -dir}};
}

// Strictly positive spanning of the plane by three unit vectors: the origin is inside their
// triangle. The margin keeps exactly opposed normals (parallel sides) out whatever the rounding
// of a rotated outline (or of its coordinates written to six digits).
bool positivelySpan(const Vec2& a, const Vec2& b, const Vec2& c) {
  constexpr double kMargin = kRelativeTolerance;
  const double x = cross(a, b), y = cross(b, c), z = cross(c, a);
  return (x > kMargin && y > kMargin && z > kMargin) || (x < -kMargin && y < -kMargin && z < -kMargin);
}

// Exact ties (a region exactly as long as the finger gap, a contact exactly on a region's end)
// are decided within kRelativeTolerance of the lengths compared, the same way in every pose.
bool footOnSegment(const Region& r, const Vec2& focus, Vec2* foot) {
  const Vec2 d = r.b_mm - r.a_mm;
  const double len2 = d.squaredNorm();
  const double t = (focus - r.a_mm).dot(d) / len2;
  if (t < -kRelativeTolerance || t > 1 + kRelativeTolerance) return false;
  *foot = r.a_mm + std::clamp(t, 0.0, 1.0) * d;
  return true;
}

// Where the line {x : x . v = s} crosses segment r, if it does.
bool crossAt(const Region& r, const Vec2& v, double s, Vec2* p) {
  const double va = r.a_mm.dot(v), vb = r.b_mm.dot(v);
  if (std::abs(vb - va) < 1e-12) return false;
  const double t = (s - va) / (vb - va);
  if (t < -kRelativeTolerance || t > 1 + kRelativeTolerance) return false;
  *p = r.a_mm + std::clamp(t, 0.0, 1.0) * (r.b_mm - r.a_mm);
  return true;
}

// The common axis of a two-finger grasp: fingers on region i push along +w, the thumb on j along -w.
Vec2 twoFingerAxis(const Region& ri, const Region& rj) {
  return (ri.inward_normal - rj.inward_normal).normalized();
}

// Builds the virtual two-finger grasp with the thumb line at offset s along v = perpLeft(w).
std::optional<Grasp> twoFingerAt(const std::vector<Region>& regions, int i, int j, double s,
                                 const GraspParams& p) {
  const Region &ri = regions[i], &rj = regions[j];
  const Vec2 w = twoFingerAxis(ri, rj);
  const Vec2 v = perpLeft(w);
  const double half_gap = 0.5 * p.finger_gap_mm;
  Grasp g;
  g.two_finger = true;
  g.regions = {i, i, j};
  if (!crossAt(ri, v, s + half_gap, &g.contacts_mm[0]) ||
      !crossAt(ri, v, s - half_gap, &g.contacts_mm[1]) || !crossAt(rj, v, s, &g.contacts_mm[2]))
    return std::nullopt;
  g.normals = {ri.inward_normal, ri.inward_normal, rj.inward_normal};
  g.focus_mm = (g.contacts_mm[0] + g.contacts_mm[1] + g.contacts_mm[2]) / 3.0;
  return g;
}

// Thesis 2.4: near-parallel facing regions, one long enough for F1 and F2 side by side. The
// thumb line goes through the middle of the offsets where all three contacts fit.
std::optional<Grasp> twoFingerGrasp(const std::vector<Region>& regions, int i, int j,
                                    const GraspParams& p) {
  const Region &ri = regions[i], &rj = regions[j];
  const double cone = std::atan(p.generation_mu);
  if (angleBetween(ri.inward_normal, -rj.inward_normal) > 2 * cone) return std::nullopt;
  const Vec2 w = twoFingerAxis(ri, rj);
  // The thumb's region must face the fingers' region across the object.
  if ((0.5 * (rj.a_mm + rj.b_mm) - 0.5 * (ri.a_mm + ri.b_mm)).dot(w) <= 0) return std::nullopt;
  const Vec2 v = perpLeft(w);
  const double half_gap = 0.5 * p.finger_gap_mm;
  const double lo = std::max(std::min(ri.a_mm.dot(v), ri.b_mm.dot(v)) + half_gap,
                             std::min(rj.a_mm.dot(v), rj.b_mm.dot(v)));
  const double hi = std::min(std::max(ri.a_mm.dot(v), ri.b_mm.dot(v)) - half_gap,
                             std::max(rj.a_mm.dot(v), rj.b_mm.dot(v)));
  if (!(lo <= hi + kRelativeTolerance * p.finger_gap_mm)) return std::nullopt;
  return twoFingerAt(regions, i, j, 0.5 * (lo + hi), p);
}

}  // namespace

std::optional<Grasp> graspFromFocus(const std::vector<Region>& regions, std::array<int, 3> triplet,
                                    const Vec2& focus_mm) {
  Grasp g;
  g.regions = triplet;
  g.focus_mm = focus_mm;
  for (int f = 0; f < 3; ++f) {
    const Region& r = regions[triplet[f]];
    if (!footOnSegment(r, focus_mm, &g.contacts_mm[f])) return std::nullopt;
    g.normals[f] = r.inward_normal;
  }
  return g;
}

std::optional<Grasp> displaceGrasp(const Grasp& g, const std::vector<Region>& regions,
                                   const Vec2& displacement_mm, const GraspParams& params) {
  std::optional<Grasp> out;
  if (!g.two_finger) {
    out = graspFromFocus(regions, g.regions, g.focus_mm + displacement_mm);
  } else {
    // Only the shift across the common axis moves a two-finger grasp's contacts.
    const Vec2 v = perpLeft(twoFingerAxis(regions[g.regions[0]], regions[g.regions[2]]));
    out = twoFingerAt(regions, g.regions[0], g.regions[2],
                      g.contacts_mm[2].dot(v) + displacement_mm.dot(v), params);
  }
  if (out) out->id = g.id;
  return out;
}

std::vector<Grasp> generateGrasps(const Contour& contour, const std::vector<Region>& regions,
                                  const GraspParams& params, GraspCounts* counts) {
  GRIPSIM_DEMAND(params.validate().empty());
  GraspCounts local;
  GraspCounts& k = counts ? *counts : local;
  k = GraspCounts{};
  const int n = static_cast<int>(regions.size());
  const double cone_angle = std::atan(params.generation_mu);

  // Unbounded cones are clipped to a box around the object (docs/design.md §Grasps).
  double min_x = contour.vertices[0].x(), max_x = min_x, min_y = contour.vertices[0].y(), max_y = min_y;
  for (const Vec2& p : contour.vertices) {
    min_x = std::min(min_x, p.x()), max_x = std::max(max_x, p.x());
    min_y = std::min(min_y, p.y()), max_y = std::max(max_y, p.y());
  }
  const double margin = std::max(max_x - min_x, max_y - min_y);
  const Polygon box = {{min_x - margin, min_y - margin}, {max_x + margin, min_y - margin},
                       {max_x + margin, max_y + margin}, {min_x - margin, max_y + margin}};

  std::vector<std::array<HalfPlane, 3>> cones(n);
  for (int i = 0; i < n; ++i) cones[i] = frictionCone(regions[i], cone_angle);
  auto clipCone = [&](Polygon poly, int i) {
    for (const HalfPlane& h : cones[i]) {
      poly = clip(poly, h);
      if (poly.size() < 3) return Polygon{};
    }
    return poly;
  };
  // Pairwise intersections first: a triplet needs all three pairs to meet.
  std::vector<Polygon> single(n);
  for (int i = 0; i < n; ++i) single[i] = clipCone(box, i);
  std::vector<char> meets(static_cast<size_t>(n) * n, 0);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const Polygon pij = clipCone(single[i], j);
      meets[i * n + j] = meets[j * n + i] = pij.size() >= 3 && polygonArea(pij) > 1e-9;
    }

  std::vector<Grasp> grasps;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int l = j + 1; l < n; ++l) {
        ++k.triplets_tried;
        if (!positivelySpan(regions[i].inward_normal, regions[j].inward_normal,
                            regions[l].inward_normal)) {
          ++k.not_spanning;
          continue;
        }
        if (!meets[i * n + j] || !meets[i * n + l] || !meets[j * n + l]) {
          ++k.cones_disjoint;
          continue;
        }
        Polygon inter = clipCone(clipCone(single[i], j), l);
        if (inter.size() < 3 || polygonArea(inter) <= 1e-9) {
          ++k.cones_disjoint;
          continue;
        }
        std::optional<Grasp> g = graspFromFocus(regions, {i, j, l}, polygonCentroid(inter));
        if (!g) {
          // The centre of the cones' intersection projects off a segment: keep to the part of
          // the intersection whose feet all land on their segments.
          for (int r : {i, j, l})
            for (const HalfPlane& h : normalStrip(regions[r])) {
              inter = clip(inter, h);
              if (inter.size() < 3) break;
            }
          if (inter.size() >= 3 && polygonArea(inter) > 1e-9)
            g = graspFromFocus(regions, {i, j, l}, polygonCentroid(inter));
        }
        if (!g) {
          ++k.contact_off_region;
          continue;
        }
        g->id = static_cast<int>(grasps.size());
        grasps.push_back(*g);
        ++k.three_finger;
      }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      ++k.pairs_tried;
      if (std::optional<Grasp> g = twoFingerGrasp(regions, i, j, params)) {
        g->id = static_cast<int>(grasps.size());
        grasps.push_back(*g);
        ++k.two_finger;
      }
    }
  return grasps;
}

}  // namespace gripsim
