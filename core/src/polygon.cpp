// Polygons of the object (docs/design.md §Object): area, exact convex partition, outline
// simplification and the exact mass properties of the extruded prism.
#include "gripsim/polygon.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <utility>

#include "gripsim/error.hpp"

namespace gripsim {
namespace {

// Polygon without repeated points or vertices on a straight line through their neighbours
// (they change neither the shape nor its partition, and they break ear tests).
std::vector<Vec2> dropCollinear(std::vector<Vec2> p) {
  bool changed = true;
  while (changed && p.size() >= 3) {
    changed = false;
    for (std::size_t i = 0; i < p.size() && p.size() >= 3; ++i) {
      const Vec2& a = p[(i + p.size() - 1) % p.size()];
      const Vec2& b = p[i];
      const Vec2& c = p[(i + 1) % p.size()];
      const double la = (b - a).norm(), lc = (c - b).norm();
      if (la == 0 || lc == 0 || std::abs(cross(b - a, c - b)) <= 1e-9 * la * lc) {
        // Straight continuations and zero-width spikes alike: neither encloses area.
        p.erase(p.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        --i;
      }
    }
  }
  return p;
}

// p inside or on the boundary of the counter-clockwise triangle abc.
bool inTriangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  const double scale = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  const double eps = -1e-12 * scale;
  return cross(b - a, p - a) >= eps && cross(c - b, p - b) >= eps && cross(a - c, p - c) >= eps;
}

// Ear-clipping triangulation of a counter-clockwise simple polygon without collinear
// vertices; triangles as vertex indices, counter-clockwise.
std::vector<std::array<int, 3>> triangulate(const std::vector<Vec2>& p) {
  const int n = static_cast<int>(p.size());
  std::vector<int> prev(n), next(n);
  for (int i = 0; i < n; ++i) {
    prev[i] = (i + n - 1) % n;
    next[i] = (i + 1) % n;
  }
  auto convexity = [&](int i) { return cross(p[i] - p[prev[i]], p[next[i]] - p[i]); };
  auto isEar = [&](int i) {
    const int a = prev[i], c = next[i];
    if (convexity(i) <= 0) return false;
    for (int j = next[c]; j != a; j = next[j]) {
      if (p[j] == p[a] || p[j] == p[i] || p[j] == p[c]) continue;
      if (inTriangle(p[j], p[a], p[i], p[c])) return false;
    }
    return true;
  };
  std::vector<char> ear(n);
  for (int i = 0; i < n; ++i) ear[i] = isEar(i);

  std::vector<std::array<int, 3>> tris;
  tris.reserve(static_cast<std::size_t>(n - 2));
  int remaining = n, i = 0, since_clip = 0;
  while (remaining > 3) {
    if (!ear[i]) {
      i = next[i];
      if (++since_clip <= remaining) continue;
      // No ear by the strict test (rounding on a nearly degenerate outline): clip the most
      // convex vertex, which the two-ears theorem says is safe for a truly simple polygon.
      int best = -1;
      double best_cross = 0;
      for (int j = i, k = 0; k < remaining; ++k, j = next[j]) {
        const double cr = convexity(j);
        if (cr > best_cross) best_cross = cr, best = j;
      }
      if (best < 0) throw InputError("contour", "cannot triangulate the outline (self-intersecting?)");
      i = best;
    }
    tris.push_back({prev[i], i, next[i]});
    const int a = prev[i], c = next[i];
    next[a] = c;
    prev[c] = a;
    --remaining;
    ear[a] = isEar(a);
    ear[c] = isEar(c);
    i = c;
    since_clip = 0;
  }
  tris.push_back({prev[i], i, next[i]});
  return tris;
}

}  // namespace

double polygonArea(const std::vector<Vec2>& poly) {
  double twice = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) twice += cross(poly[i], poly[(i + 1) % poly.size()]);
  return 0.5 * twice;
}

// OpenCV has no convex partition, so Hertel-Mehlhorn is written here: triangulate, then
// remove each diagonal whose removal leaves both of its endpoints convex.
std::vector<std::vector<Vec2>> convexPartition(const std::vector<Vec2>& ccw_polygon_mm) {
  std::vector<Vec2> p = dropCollinear(ccw_polygon_mm);
  if (p.size() < 3 || polygonArea(p) <= 0)
    throw InputError("contour", "outline has no area or is not counter-clockwise");
  if (p.size() == 3) return {p};
  const auto tris = triangulate(p);

  // Polygons as counter-clockwise index cycles; union-find tells which polygon a triangle
  // has been merged into.
  std::vector<std::vector<int>> polys;
  for (const auto& t : tris) polys.push_back({t[0], t[1], t[2]});
  std::vector<int> parent(polys.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int t) {
    while (parent[t] != t) t = parent[t] = parent[parent[t]];
    return t;
  };
  std::map<std::pair<int, int>, std::vector<int>> edge_tris;
  for (int t = 0; t < static_cast<int>(tris.size()); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = tris[t][k], b = tris[t][(k + 1) % 3];
      edge_tris[{std::min(a, b), std::max(a, b)}].push_back(t);
    }
  auto convexAt = [&](int u, int v, int w) {
    const Vec2 d1 = p[v] - p[u], d2 = p[w] - p[v];
    return cross(d1, d2) >= -1e-9 * d1.norm() * d2.norm();
  };
  for (const auto& [edge, ts] : edge_tris) {
    if (ts.size() != 2) continue;  // an outline edge
    const int P = find(ts[0]), Q = find(ts[1]);
    if (P == Q) continue;
    int a = edge.first, b = edge.second;
    auto& pp = polys[P];
    auto& qq = polys[Q];
    const auto ia = std::find(pp.begin(), pp.end(), a) - pp.begin();
    const int psz = static_cast<int>(pp.size());
    if (pp[(ia + 1) % psz] != b) std::swap(a, b);  // make a -> b an edge of P
    // P from b round to a, then Q from after a round to before b.
    const auto ib = std::find(pp.begin(), pp.end(), b) - pp.begin();
    std::vector<int> merged;
    for (int k = 0; k < psz; ++k) merged.push_back(pp[(ib + k) % psz]);
    const int qsz = static_cast<int>(qq.size());
    const auto qa = std::find(qq.begin(), qq.end(), a) - qq.begin();
    for (int k = 1; k < qsz - 1; ++k) merged.push_back(qq[(qa + k) % qsz]);
    const int m = static_cast<int>(merged.size());
    const int pos_a = psz - 1;  // merged[0] = b, merged[psz-1] = a
    if (!convexAt(merged[pos_a - 1], a, merged[(pos_a + 1) % m])) continue;
    if (!convexAt(merged[m - 1], b, merged[1])) continue;
    pp = std::move(merged);
    qq.clear();
    parent[Q] = P;
  }
  std::vector<std::vector<Vec2>> out;
  for (int t = 0; t < static_cast<int>(polys.size()); ++t) {
    if (find(t) != t) continue;
    std::vector<Vec2> piece;
    for (int v : polys[t]) piece.push_back(p[v]);
    out.push_back(std::move(piece));
  }
  return out;
}

// Exact moments of a uniform prism from the polygon's area moments (docs/libraries.md
// §Bullet inertia: Bullet's AABB estimate is far off for off-centre hulls).
PrismMassProperties prismMassProperties(const std::vector<Vec2>& polygon_mm, double height_mm,
                                        double mass_kg) {
  // Moments about a nearby origin (the vertex mean) for accuracy, shifted to the centroid.
  Vec2 o(0, 0);
  for (const auto& v : polygon_mm) o += v;
  o /= static_cast<double>(polygon_mm.size());
  double a2 = 0, cx = 0, cy = 0, sxx = 0, syy = 0, sxy = 0;  // a2: twice the area
  for (std::size_t i = 0; i < polygon_mm.size(); ++i) {
    const Vec2 p = polygon_mm[i] - o, q = polygon_mm[(i + 1) % polygon_mm.size()] - o;
    const double c = cross(p, q);
    a2 += c;
    cx += (p.x() + q.x()) * c;
    cy += (p.y() + q.y()) * c;
    sxx += (p.x() * p.x() + p.x() * q.x() + q.x() * q.x()) * c;
    syy += (p.y() * p.y() + p.y() * q.y() + q.y() * q.y()) * c;
    sxy += (p.x() * q.y() + 2 * p.x() * p.y() + 2 * q.x() * q.y() + q.x() * p.y()) * c;
  }
  const double area = 0.5 * a2;
  cx /= 3 * a2;
  cy /= 3 * a2;
  sxx = sxx / 12 - area * cx * cx;  // integral of x^2 dA about the centroid
  syy = syy / 12 - area * cy * cy;
  sxy = sxy / 24 - area * cx * cy;

  PrismMassProperties r;
  r.mass_kg = mass_kg;
  r.centre_mm = {o.x() + cx, o.y() + cy, height_mm / 2};
  const double k = mass_kg / area, z2 = mass_kg * height_mm * height_mm / 12;
  const double ixx = k * syy + z2, iyy = k * sxx + z2, izz = k * (sxx + syy), ixy = -k * sxy;
  r.inertia_kgmm2 << ixx, ixy, 0, ixy, iyy, 0, 0, 0, izz;
  r.principal_angle_rad = 0.5 * std::atan2(2 * ixy, ixx - iyy);
  const double c = std::cos(r.principal_angle_rad), s = std::sin(r.principal_angle_rad);
  r.principal_kgmm2 = {ixx * c * c + 2 * ixy * c * s + iyy * s * s,
                       ixx * s * s - 2 * ixy * c * s + iyy * c * c, izz};
  return r;
}

// Douglas-Peucker on the closed outline, split at vertex 0 and the vertex farthest from it.
std::vector<Vec2> simplifyOutline(const std::vector<Vec2>& poly, double tolerance_mm) {
  const int n = static_cast<int>(poly.size());
  if (n < 4 || tolerance_mm <= 0) return poly;
  int far = 0;
  for (int i = 1; i < n; ++i)
    if ((poly[i] - poly[0]).squaredNorm() > (poly[far] - poly[0]).squaredNorm()) far = i;
  std::vector<char> keep(n, 0);
  keep[0] = keep[far] = 1;
  std::vector<std::pair<int, int>> stack = {{0, far}, {far, n}};  // index ranges along the cycle
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    const Vec2 A = poly[a % n], d = poly[b % n] - A;
    const double len = d.norm();
    int worst = -1;
    double worst_mm = tolerance_mm;
    for (int i = a + 1; i < b; ++i) {
      const Vec2 v = poly[i % n] - A;
      const double dist = len > 0 ? std::abs(cross(d, v)) / len : v.norm();
      if (dist > worst_mm) worst_mm = dist, worst = i;
    }
    if (worst < 0) continue;
    keep[worst % n] = 1;
    stack.push_back({a, worst});
    stack.push_back({worst, b});
  }
  std::vector<Vec2> out;
  for (int i = 0; i < n; ++i)
    if (keep[i]) out.push_back(poly[i]);
  return out;
}

std::vector<std::vector<Vec2>> collisionPieces(const std::vector<Vec2>& ccw_polygon_mm, double tolerance_mm) {
  const std::vector<Vec2> simple = simplifyOutline(ccw_polygon_mm, tolerance_mm);
  // Simplification can, rarely, make a narrow outline touch itself: then partition it whole.
  if (simple.size() >= 3 && simple.size() < ccw_polygon_mm.size() && polygonArea(simple) > 0) {
    try {
      return convexPartition(simple);
    } catch (const InputError&) {
    }
  }
  return convexPartition(ccw_polygon_mm);
}

std::vector<Vec2> convexHull(std::vector<Vec2> points) {
  std::sort(points.begin(), points.end(),
            [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  std::vector<Vec2> hull(2 * points.size());
  std::size_t k = 0;
  // The lower chain left to right, then the upper chain back; a point that does not turn left is dropped.
  for (int pass = 0; pass < 2; ++pass) {
    const std::size_t start = k;
    for (std::size_t n = 0; n < points.size(); ++n) {
      const Vec2& p = pass == 0 ? points[n] : points[points.size() - 1 - n];
      while (k >= start + 2 && cross(hull[k - 1] - hull[k - 2], p - hull[k - 2]) <= 0) --k;
      hull[k++] = p;
    }
    --k;  // each chain's last point starts the other
  }
  hull.resize(k);
  return hull;
}

bool convexPolygonsWithin(const std::vector<Vec2>& a, const std::vector<Vec2>& b, double clearance_mm) {
  auto separatedByAnEdgeOf = [clearance_mm](const std::vector<Vec2>& p, const std::vector<Vec2>& q) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec2 edge = p[(i + 1) % p.size()] - p[i];
      if (edge.norm() == 0) continue;
      const Vec2 outward = Vec2(edge.y(), -edge.x()).normalized();  // p is counter-clockwise
      double nearest = std::numeric_limits<double>::infinity();
      for (const Vec2& v : q) nearest = std::min(nearest, (v - p[i]).dot(outward));
      if (nearest > clearance_mm) return true;
    }
    return false;
  };
  if (a.empty() || b.empty()) return false;
  return !separatedByAnEdgeOf(a, b) && !separatedByAnEdgeOf(b, a);
}

}  // namespace gripsim
