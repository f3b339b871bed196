// The twelve criteria (thesis 4.2, table 4.2; contradictions resolved as in docs/design.md
// §Thesis contradictions).
#include "gripsim/criteria.hpp"
#include "gripsim/error.hpp"
#include "gripsim/units.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <sstream>

namespace gripsim {

ParamProblem CriteriaParams::validate() const {
  auto outside = [](const char* field, const char* range, double v) {
    std::ostringstream e;
    e << "must be in " << range << ", got " << v;
    return ParamProblem{field, e.str()};
  };
  if (!(mu > 0) || !(mu <= 5)) return outside("mu", "(0, 5]", mu);
  if (!(pos_error_mm > 0) || !(pos_error_mm <= 100)) return outside("pos_error_mm", "(0, 100] mm", pos_error_mm);
  if (!(weight > 0) || !(weight <= 100)) return outside("weight", "(0, 100]", weight);
  if (!(eta_mm > 0) || !(eta_mm <= 1000)) return outside("eta_mm", "(0, 1000] mm", eta_mm);
  return {};
}

const char* criterionName(int c) {
  static const char* names[kNumCriteria] = {"c1", "c2", "c3", "c4", "c5", "c6",
                                            "s1", "s2", "s3", "s4", "g1", "g2"};
  GRIPSIM_DEMAND(c >= 0 && c < kNumCriteria);
  return names[c];
}

ObjectFeatures objectFeatures(const Contour& c) {
  return {c.area_mm2, c.centroid_mm, 0.5 * (c.semi_major_mm + c.semi_minor_mm)};
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Interior angle of triangle (p, q, r) at p.
double angleAt(const Vec2& p, const Vec2& q, const Vec2& r) { return angleBetween(q - p, r - p); }

// S1, point arrangement. contacts[2] is the thumb for two-finger grips.
double s1PointArrangement(const std::array<Vec2, 3>& p, bool two_finger, const CriteriaParams& par) {
  const double a0 = angleAt(p[0], p[1], p[2]), a1 = angleAt(p[1], p[2], p[0]), a2 = angleAt(p[2], p[0], p[1]);
  if (!two_finger)
    return (std::abs(a0 - kPi / 3) + std::abs(a1 - kPi / 3) + std::abs(a2 - kPi / 3)) / (2 * kPi / 3);
  // Table 4.2's form (alpha + 3 |beta - gamma|) / 90 deg by default; the text's on request.
  const double alpha = a2, diff = std::abs(a0 - a1);
  return par.s1_text_two_finger ? (diff + alpha) / (kPi / 2) : (alpha + 3 * diff) / (kPi / 2);
}

// S2, triangle size: (1 / area) / N with N = 4 / (A W), i.e. A W / (4 area) (docs/design.md
// §Thesis contradictions).
double s2TriangleSize(const std::array<Vec2, 3>& p, const ObjectFeatures& obj, const CriteriaParams& par) {
  const double tri = 0.5 * std::abs(cross(p[1] - p[0], p[2] - p[0]));
  return tri > 0 ? obj.area_mm2 * par.weight / (4.0 * tri) : kInf;
}

// S3, grasping margin: the six distances of the contacts from their regions' ends. A contact
// exactly on an end counts as 0.001 mm away, so that the value stays finite (and huge).
double s3GraspingMargin(const std::array<Vec2, 3>& p, const std::array<int, 3>& regions,
                        const std::vector<Region>& all, const CriteriaParams& par) {
  double q = 0;
  for (int f = 0; f < 3; ++f) {
    const Region& r = all[regions[f]];
    for (const Vec2& end : {r.a_mm, r.b_mm}) {
      const double d = std::max((p[f] - end).norm(), 1e-3);
      if (d < par.pos_error_mm) q += par.pos_error_mm / d - 1;
    }
  }
  return q;
}

// S4, contact curvature: 1 - sum of the regions' average curvatures (concave positive).
double s4ContactCurvature(const std::array<int, 3>& regions, const std::vector<Region>& all) {
  return 1.0 - (all[regions[0]].curvature + all[regions[1]].curvature + all[regions[2]].curvature);
}

// G1, force arrangement: (pi^3 / 27) / prod(pi - phi_i) - 1 over the angles between forces.
double g1ForceArrangement(const std::array<Vec2, 3>& n) {
  std::array<double, 3> a;
  for (int i = 0; i < 3; ++i) a[i] = std::atan2(n[i].y(), n[i].x());
  std::sort(a.begin(), a.end());
  const std::array<double, 3> phi = {a[1] - a[0], a[2] - a[1], 2 * kPi - (a[2] - a[0])};
  double prod = 1;
  for (double x : phi) {
    if (x >= kPi) return kInf;  // the forces leave a half-plane empty: no closure
    prod *= kPi - x;
  }
  return (kPi * kPi * kPi / 27.0) / prod - 1.0;
}

void fillShared(CriteriaValues& v, const std::array<Vec2, 3>& contacts, const std::array<int, 3>& regions,
                bool two_finger, const std::vector<Region>& all, const ObjectFeatures& obj,
                const CriteriaParams& p) {
  v[S1] = s1PointArrangement(contacts, two_finger, p);
  v[S2] = s2TriangleSize(contacts, obj, p);
  v[S3] = s3GraspingMargin(contacts, regions, all, p);
  v[S4] = s4ContactCurvature(regions, all);
}

double normG2(const ObjectFeatures& obj, const CriteriaParams& p) {
  return obj.mean_semi_axis_mm / p.weight;
}

}  // namespace

double forceLineC1(const std::array<double, 3>& deviation_rad, double mu) {
  const double threshold = std::atan(mu);
  double sum = 0;
  bool outside = false;
  for (double d : deviation_rad) {
    sum += d * d;
    outside = outside || d > threshold;
  }
  const double norm = 3.0 * (threshold / 2) * (threshold / 2);
  return (outside ? 3.0 : 1.0) * sum / norm;
}

CriteriaValues graspCriteria(const Grasp& g, const std::vector<Region>& regions,
                             const ObjectFeatures& obj, const CriteriaParams& p) {
  CriteriaValues v;
  v.fill(kNaN);
  // Two-finger grasps list their thumb contact last, as configurations do.
  fillShared(v, g.contacts_mm, g.regions, g.two_finger, regions, obj, p);
  v[G1] = g.two_finger ? 0.0 : g1ForceArrangement(g.normals);
  v[G2] = (g.focus_mm - obj.centroid_mm).norm() / normG2(obj, p);  // focus is C_T for two-finger
  return v;
}

CriteriaValues configurationCriteria(const Configuration& c, const Grasp& g,
                                     const std::vector<Region>& regions, const ObjectFeatures& obj,
                                     const CriteriaParams& p) {
  CriteriaValues v = graspCriteria(g, regions, obj, p);
  fillShared(v, c.contacts_mm, c.regions, c.two_finger, regions, obj, p);
  v[C1] = forceLineC1(c.deviation_rad, p.mu);
  v[C2] = c.two_finger ? 0.0 : (g.focus_mm - c.real_focus_mm).norm() / (p.eta_mm * p.mu / 2);
  const auto& e = c.extension_mm;
  v[C3] = ((e[0] - e[1]) * (e[0] - e[1]) + (e[1] - e[2]) * (e[1] - e[2]) + (e[2] - e[0]) * (e[2] - e[0])) /
          (p.eta_mm * p.eta_mm);
  v[C4] = c.spread_rad <= kPi / 3 ? 0.0 : (kPi / 6) / (kPi / 2 - c.spread_rad) - 1.0;
  v[C5] = (c.real_focus_mm - obj.centroid_mm).norm() / normG2(obj, p);  // C_T for two-finger
  v[C6] = 0;
  for (double x : e) v[C6] += std::max(0.0, x - p.eta_mm);
  return v;
}

double configurationQuality(const CriteriaValues& v) {
  double q = 0;
  for (int c : {C1, C2, C3, C4, C5, C6, S1, S2, S3, S4}) q += v[c];
  return q;
}

double graspQuality(const CriteriaValues& v) {
  double q = 0;
  for (int c : {S1, S2, S3, S4, G1, G2}) q += v[c];
  return q;
}

}  // namespace gripsim
