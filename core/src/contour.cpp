// Contour validation and features (thesis 4.1: area, centroid, inertia axes).
#include "gripsim/contour.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <complex>
#include <numeric>
#include <sstream>

#include "gripsim/error.hpp"
#include "gripsim/polygon.hpp"

namespace gripsim {
namespace {

// Coordinates beyond a kilometre are never an object a hand grasps: a unit or parse error.
constexpr double kMaxCoordinateMm = 1e6;

// Proper or touching intersection of segments ab and cd.
bool segmentsIntersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  auto orient = [](const Vec2& p, const Vec2& q, const Vec2& r) {
    const double v = cross(q - p, r - p);
    const double scale = (q - p).norm() * (r - p).norm();
    return std::abs(v) <= 1e-12 * scale ? 0 : (v > 0 ? 1 : -1);
  };
  auto onSegment = [](const Vec2& p, const Vec2& q, const Vec2& r) {  // r on pq, given collinear
    return std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) &&
           std::min(p.y(), q.y()) <= r.y() && r.y() <= std::max(p.y(), q.y());
  };
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && onSegment(a, b, c)) || (o2 == 0 && onSegment(a, b, d)) ||
         (o3 == 0 && onSegment(c, d, a)) || (o4 == 0 && onSegment(c, d, b));
}

// Finds a pair of crossing edges; edges are swept in order of their smallest x so that only
// edges overlapping in x are compared (near-linear for real outlines).
bool findSelfIntersection(const std::vector<Vec2>& v, size_t* e1, size_t* e2) {
  const size_t n = v.size();
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  auto minX = [&](size_t e) { return std::min(v[e].x(), v[(e + 1) % n].x()); };
  auto maxX = [&](size_t e) { return std::max(v[e].x(), v[(e + 1) % n].x()); };
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return minX(a) < minX(b); });
  for (size_t oi = 0; oi < n; ++oi) {
    const size_t i = order[oi];
    const Vec2 &a = v[i], &b = v[(i + 1) % n];
    for (size_t oj = oi + 1; oj < n && minX(order[oj]) <= maxX(i); ++oj) {
      const size_t j = order[oj];
      const Vec2 &c = v[j], &d = v[(j + 1) % n];
      const bool adjacent = (j + 1) % n == i || (i + 1) % n == j;
      if (adjacent) {
        // Neighbours share a vertex; they cross only if one folds back along the other.
        const Vec2 shared = (i + 1) % n == j ? b : a;
        const Vec2 p = (i + 1) % n == j ? a : b;  // far end of edge i
        const Vec2 q = (i + 1) % n == j ? d : c;  // far end of edge j
        const Vec2 u = p - shared, w = q - shared;
        if (std::abs(cross(u, w)) <= 1e-12 * u.norm() * w.norm() && u.dot(w) > 0) {
          *e1 = i, *e2 = j;
          return true;
        }
        continue;
      }
      if (segmentsIntersect(a, b, c, d)) {
        *e1 = std::min(i, j), *e2 = std::max(i, j);
        return true;
      }
    }
  }
  return false;
}

std::string fmt(const Vec2& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ")";
  return s.str();
}

void computeFeatures(Contour& c) {
  const auto& v = c.vertices;
  const size_t n = v.size();
  c.area_mm2 = polygonArea(v);
  Vec2 acc{0, 0};
  c.perimeter_mm = 0;
  for (size_t i = 0; i < n; ++i) {
    const Vec2 &p = v[i], &q = v[(i + 1) % n];
    acc += (p + q) * cross(p, q);
    c.perimeter_mm += (q - p).norm();
  }
  c.centroid_mm = acc / (6.0 * c.area_mm2);
  // Second moments about the centroid (shifted first, for accuracy far from the origin).
  double ixx = 0, iyy = 0, ixy = 0;  // integrals of x^2, y^2, xy over the area
  for (size_t i = 0; i < n; ++i) {
    const Vec2 p = v[i] - c.centroid_mm, q = v[(i + 1) % n] - c.centroid_mm;
    const double k = cross(p, q);
    ixx += k * (p.x() * p.x() + p.x() * q.x() + q.x() * q.x()) / 12.0;
    iyy += k * (p.y() * p.y() + p.y() * q.y() + q.y() * q.y()) / 12.0;
    ixy += k * (p.x() * q.y() + 2 * p.x() * p.y() + 2 * q.x() * q.y() + q.x() * p.y()) / 24.0;
  }
  Eigen::Matrix2d cov;
  cov << ixx, ixy, ixy, iyy;
  cov /= c.area_mm2;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Vec2 major = eig.eigenvectors().col(1);
  double angle = std::atan2(major.y(), major.x());
  if (angle <= -kPi / 2) angle += kPi;
  if (angle > kPi / 2) angle -= kPi;
  c.major_axis_rad = angle;
  // A uniform ellipse with semi-axis a has the second moment a^2 / 4 along it.
  c.semi_major_mm = 2.0 * std::sqrt(std::max(0.0, eig.eigenvalues()(1)));
  c.semi_minor_mm = 2.0 * std::sqrt(std::max(0.0, eig.eigenvalues()(0)));
}

}  // namespace

Contour makeContour(std::vector<Vec2> vertices, const std::string& source) {
  for (size_t i = 0; i < vertices.size(); ++i) {
    const Vec2& p = vertices[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()))
      throw InputError(source, "vertex " + std::to_string(i + 1) + " is not finite");
    if (std::abs(p.x()) > kMaxCoordinateMm || std::abs(p.y()) > kMaxCoordinateMm)
      throw InputError(source, "vertex " + std::to_string(i + 1) + " " + fmt(p) +
                                   " is absurdly far (over 1 km): check the units (mm)");
  }
  // Drop consecutive duplicates, including a closing vertex equal to the first.
  std::vector<Vec2> v;
  v.reserve(vertices.size());
  for (const Vec2& p : vertices)
    if (v.empty() || p != v.back()) v.push_back(p);
  while (v.size() > 1 && v.front() == v.back()) v.pop_back();
  if (v.size() < 3)
    throw InputError(source, "an outline needs at least 3 distinct vertices, got " +
                                 std::to_string(v.size()));

  double min_x = v[0].x(), max_x = min_x, min_y = v[0].y(), max_y = min_y;
  for (const Vec2& p : v) {
    min_x = std::min(min_x, p.x()), max_x = std::max(max_x, p.x());
    min_y = std::min(min_y, p.y()), max_y = std::max(max_y, p.y());
  }
  const double extent = std::max(max_x - min_x, max_y - min_y);
  const double area = polygonArea(v);
  const double tiny_area = 1e-9 * extent * extent;
  // All on one line: say so before the self-intersection the folded edges also are.
  size_t far = 0;
  for (size_t i = 1; i < v.size(); ++i)
    if ((v[i] - v[0]).squaredNorm() > (v[far] - v[0]).squaredNorm()) far = i;
  const Vec2 axis = v[far] - v[0];
  double off_line = 0;
  for (const Vec2& p : v) off_line = std::max(off_line, std::abs(cross(p - v[0], axis)));
  if (!(extent > 0) || off_line <= tiny_area)
    throw InputError(source, "the outline encloses no area (all vertices on a line)");
  size_t e1 = 0, e2 = 0;
  if (findSelfIntersection(v, &e1, &e2))
    throw InputError(source, "the outline intersects itself (edge " + std::to_string(e1 + 1) +
                                 " from " + fmt(v[e1]) + " crosses edge " + std::to_string(e2 + 1) +
                                 " from " + fmt(v[e2]) + ")");
  if (!(std::abs(area) > tiny_area)) throw InputError(source, "the outline encloses no area");
  if (area < 0) std::reverse(v.begin(), v.end());

  Contour c;
  c.name = source;
  c.vertices = std::move(v);
  computeFeatures(c);
  return c;
}

Contour transformContour(const Contour& c, double angle_rad, const Vec2& translation_mm,
                         bool mirror) {
  std::vector<Vec2> v;
  v.reserve(c.vertices.size());
  for (const Vec2& p : c.vertices)
    v.push_back(rotate(mirror ? Vec2(-p.x(), p.y()) : p, angle_rad) + translation_mm);
  Contour out;
  out.name = c.name;
  if (mirror) std::reverse(v.begin(), v.end());
  out.vertices = std::move(v);
  computeFeatures(out);
  return out;
}

namespace {

constexpr int kMaxMomentOrder = 16;
// Moments are compared at this fraction of area x radius^n: below it, a symmetry (exact, or to
// the precision of coordinates written to six significant digits).
constexpr double kMomentTolerance = 1e-4;

using Complex = std::complex<double>;

// c_0 ... c_N about the centroid, lengths in units of the largest radius: the integral of z^n
// over each triangle (0, a, b) of the fan is cross(a, b) h_n(a, b) / ((n + 1)(n + 2)), with
// h_n(a, b) = sum of a^j b^(n-j) = b^n + a h_(n-1).
std::vector<Complex> areaMoments(const std::vector<Vec2>& v, const Vec2& origin, double radius) {
  std::vector<Complex> m(kMaxMomentOrder + 1, 0.0);
  for (size_t i = 0, n = v.size(); i < n; ++i) {
    const Vec2 p = (v[i] - origin) / radius, q = (v[(i + 1) % n] - origin) / radius;
    const Complex a(p.x(), p.y()), b(q.x(), q.y());
    const double k = cross(p, q);
    Complex h = 1.0, bn = 1.0;
    for (int order = 0; order <= kMaxMomentOrder; ++order) {
      if (order > 0) bn *= b, h = bn + a * h;
      m[order] += k * h / static_cast<double>((order + 1) * (order + 2));
    }
  }
  return m;
}

// Lexicographic "a before b" on numbers equal within tol.
bool lexGreater(const std::vector<double>& a, const std::vector<double>& b, double tol) {
  for (size_t i = 0; i < a.size(); ++i)
    if (std::abs(a[i] - b[i]) > tol) return a[i] > b[i];
  return false;
}

}  // namespace

CanonicalFrame canonicalFrame(const Contour& c) {
  CanonicalFrame f;
  f.origin_mm = c.centroid_mm;
  double radius = 0;
  for (const Vec2& p : c.vertices) radius = std::max(radius, (p - c.centroid_mm).norm());
  const std::vector<Complex> m = areaMoments(c.vertices, c.centroid_mm, radius);
  const double tol = kMomentTolerance * std::abs(m[0]);
  int order = 0;
  for (int n = 2; n <= kMaxMomentOrder && order == 0; ++n)
    if (std::abs(m[n]) > tol) order = n;
  if (order == 0) {
    // Farthest vertex on +x, ties to the first: every choice is a symmetry of such an outline.
    Vec2 far = c.vertices[0] - c.centroid_mm;
    for (const Vec2& p : c.vertices)
      if ((p - c.centroid_mm).squaredNorm() > far.squaredNorm() * (1 + kRelativeTolerance)) far = p - c.centroid_mm;
    f.angle_rad = -std::atan2(far.y(), far.x());
    return f;
  }
  std::vector<double> best_key;
  for (bool mirror : {false, true})
    for (int j = 0; j < order; ++j) {
      // Mirroring (y -> -y) conjugates every moment; rotating by phi multiplies c_n by e^(i n phi).
      auto moment = [&](int n) { return mirror ? std::conj(m[n]) : m[n]; };
      const double phi = (2 * kPi * j - std::arg(moment(order))) / order;
      std::vector<double> key;
      for (int n = 2; n <= kMaxMomentOrder; ++n) {
        const Complex v = moment(n) * std::polar(1.0, n * phi);
        key.push_back(v.real());
        key.push_back(v.imag());
      }
      if (best_key.empty() || lexGreater(key, best_key, tol)) {
        best_key = key;
        f.angle_rad = phi;
        f.mirror = mirror;
      }
    }
  return f;
}

Contour canonicalContour(const Contour& c, const CanonicalFrame& frame) {
  std::vector<Vec2> v;
  v.reserve(c.vertices.size());
  for (const Vec2& p : c.vertices) v.push_back(frame.toCanonical(p));
  if (frame.mirror) std::reverse(v.begin(), v.end());  // a reflection turns the outline clockwise
  double radius2 = 0;
  for (const Vec2& q : v) radius2 = std::max(radius2, q.squaredNorm());
  const double tol = kRelativeTolerance * std::sqrt(radius2);
  size_t start = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    if (v[i].squaredNorm() < radius2 * (1 - kRelativeTolerance)) continue;
    const Vec2 &q = v[i], &s = v[start];
    if (v[start].squaredNorm() < radius2 * (1 - kRelativeTolerance) || q.x() > s.x() + tol ||
        (std::abs(q.x() - s.x()) <= tol && q.y() > s.y() + tol))
      start = i;
  }
  std::rotate(v.begin(), v.begin() + static_cast<long>(start), v.end());
  Contour out;
  out.name = c.name;
  out.vertices = std::move(v);
  computeFeatures(out);
  return out;
}

std::vector<ContourSample> sampleContour(const Contour& c, double spacing_mm,
                                         double curvature_window_mm) {
  const auto& v = c.vertices;
  const size_t nv = v.size();
  GRIPSIM_DEMAND(nv >= 3 && spacing_mm > 0);
  // Canonical start: the vertex farthest from the centroid, so that rigid motions and mirror
  // images sample the same points (equal spacing makes the set direction-independent).
  size_t start = 0;
  double best = -1;
  for (size_t i = 0; i < nv; ++i) {
    const double d = (v[i] - c.centroid_mm).squaredNorm();
    if (d > best * (1 + kRelativeTolerance)) best = d, start = i;
  }
  const size_t n = std::max<size_t>(8, static_cast<size_t>(roundCount(c.perimeter_mm / spacing_mm)));
  const double step = c.perimeter_mm / static_cast<double>(n);

  std::vector<ContourSample> s(n);
  size_t edge = 0;          // edges walked from the start vertex
  double edge_begin = 0;    // arc length at the start of the current edge
  for (size_t k = 0; k < n; ++k) {
    const double arc = step * static_cast<double>(k);
    Vec2 a = v[(start + edge) % nv], b = v[(start + edge + 1) % nv];
    while (edge + 1 < nv && edge_begin + (b - a).norm() < arc) {
      edge_begin += (b - a).norm();
      ++edge;
      a = b;
      b = v[(start + edge + 1) % nv];
    }
    const double len = (b - a).norm();
    const double t = len > 0 ? std::clamp((arc - edge_begin) / len, 0.0, 1.0) : 0.0;
    s[k].p_mm = a + t * (b - a);
    s[k].arc_mm = arc;
  }
  // Tangents from chords a quarter window wide on the contour smoothed with a Gaussian of a
  // quarter window (pixel staircases and vision noise are below that scale); curvature as the
  // signed turning between the tangents half a window before and after. Positions stay raw.
  const auto wrap = [n](long i) { return static_cast<size_t>(((i % static_cast<long>(n)) + static_cast<long>(n)) % static_cast<long>(n)); };
  // Chord and turning spans in samples from the nominal spacing, not the outline's own step:
  // a 2.5-sample span then rounds the same way whatever the perimeter and its rounding.
  const long t = std::max(1L, roundCount(curvature_window_mm / 4.0 / spacing_mm));
  const long m = std::max(1L, roundCount(curvature_window_mm / 2.0 / spacing_mm));
  const double sigma = curvature_window_mm / 4.0 / step;  // in samples
  const long reach = std::min(static_cast<long>(n / 2), static_cast<long>(std::ceil(3 * sigma)));
  std::vector<double> kernel(static_cast<size_t>(reach) + 1);
  double total = 0;
  for (long j = 0; j <= reach; ++j) {
    kernel[static_cast<size_t>(j)] = std::exp(-0.5 * j * j / (sigma * sigma));
    total += j == 0 ? kernel[0] : 2 * kernel[static_cast<size_t>(j)];
  }
  // Padded copy, so that the kernel's wrap-around needs no modulo in the inner loop.
  std::vector<Vec2> padded(n + 2 * static_cast<size_t>(reach));
  for (size_t i = 0; i < padded.size(); ++i) padded[i] = s[wrap(static_cast<long>(i) - reach)].p_mm;
  std::vector<Vec2> smooth(n);
  for (size_t k = 0; k < n; ++k) {
    const Vec2* centre = &padded[k + static_cast<size_t>(reach)];
    Vec2 acc = kernel[0] * centre[0];
    for (long j = 1; j <= reach; ++j) acc += kernel[static_cast<size_t>(j)] * (centre[j] + centre[-j]);
    smooth[k] = acc / total;
  }
  for (size_t k = 0; k < n; ++k) {
    const Vec2 d = smooth[wrap(static_cast<long>(k) + t)] - smooth[wrap(static_cast<long>(k) - t)];
    s[k].tangent = d.norm() > 0 ? Vec2(d.normalized()) : Vec2(1, 0);
  }
  for (size_t k = 0; k < n; ++k) {
    const Vec2& before = s[wrap(static_cast<long>(k) - m)].tangent;
    const Vec2& after = s[wrap(static_cast<long>(k) + m)].tangent;
    // A counter-clockwise contour turns left (positive) where convex: concave is positive.
    s[k].curvature = -std::atan2(cross(before, after), before.dot(after));
  }
  return s;
}

}  // namespace gripsim
