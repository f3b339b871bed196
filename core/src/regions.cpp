// Grasping regions (thesis 2.1; docs/design.md §Regions): runs of contour samples whose curvature
// changes slowly, split where their accumulated turning would exceed the bound, fitted by a
// straight segment (total least squares).
#include "gripsim/regions.hpp"
#include "gripsim/error.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <sstream>

namespace gripsim {

ParamProblem RegionParams::validate() const {
  const std::pair<const char*, double> positive[] = {
      {"sample_spacing_mm", sample_spacing_mm}, {"curvature_window_mm", curvature_window_mm},
      {"max_curvature_rate", max_curvature_rate}, {"max_turning_rad", max_turning_rad},
      {"max_abs_curvature", max_abs_curvature}, {"min_region_mm", min_region_mm},
      {"fit_tolerance_mm", fit_tolerance_mm}};
  for (const auto& [field, v] : positive)
    if (!(v > 0) || !std::isfinite(v)) {
      std::ostringstream e;
      e << "must be a positive number, got " << v;
      return {field, e.str()};
    }
  if (curvature_window_mm < 2 * sample_spacing_mm)
    return {"curvature_window_mm", "must span at least two samples (twice sample_spacing_mm)"};
  return {};
}

namespace {

// Fits a segment to samples [first, last] (indices modulo n) by total least squares.
Region fitRegion(const std::vector<ContourSample>& s, size_t first, size_t count) {
  const size_t n = s.size();
  Vec2 mean{0, 0};
  double curvature = 0;
  for (size_t i = 0; i < count; ++i) {
    mean += s[(first + i) % n].p_mm;
    curvature += s[(first + i) % n].curvature;
  }
  mean /= static_cast<double>(count);
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (size_t i = 0; i < count; ++i) {
    const Vec2 d = s[(first + i) % n].p_mm - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  Vec2 dir = eig.eigenvectors().col(1);
  const Vec2& p0 = s[first].p_mm;
  const Vec2& p1 = s[(first + count - 1) % n].p_mm;
  if (dir.dot(p1 - p0) < 0) dir = -dir;
  Region r;
  r.a_mm = mean + (p0 - mean).dot(dir) * dir;
  r.b_mm = mean + (p1 - mean).dot(dir) * dir;
  r.inward_normal = perpLeft(dir);  // counter-clockwise contour: the inside is on the left
  r.curvature = curvature / static_cast<double>(count);
  return r;
}

// The curvature of samples near a corner is blurred over a window; the straight part really
// goes on until the contour leaves the fitted line. Extend the segment's ends over those break
// samples that stay within the tolerance of the line (both directions alike, for mirror images).
void extendOverBreaks(Region& r, const std::vector<ContourSample>& s, const std::vector<char>& breaks,
                      size_t first, size_t count, bool back, bool forward, double tol) {
  const size_t n = s.size();
  const Vec2 dir = (r.b_mm - r.a_mm).normalized();
  auto near = [&](size_t idx) { return breaks[idx] && std::abs(cross(dir, s[idx].p_mm - r.a_mm)) <= tol; };
  size_t lo = first, hi = (first + count - 1) % n;
  for (size_t k = 0; back && k < n && near((lo + n - 1) % n); ++k) lo = (lo + n - 1) % n;
  for (size_t k = 0; forward && k < n && near((hi + 1) % n); ++k) hi = (hi + 1) % n;
  const Vec2 a = r.a_mm;
  r.a_mm = a + (s[lo].p_mm - a).dot(dir) * dir;
  r.b_mm = a + (s[hi].p_mm - a).dot(dir) * dir;
}

}  // namespace

std::vector<Region> extractRegions(const Contour& c, const RegionParams& p) {
  GRIPSIM_DEMAND(p.validate().empty());
  const std::vector<ContourSample> s = sampleContour(c, p.sample_spacing_mm, p.curvature_window_mm);
  const size_t n = s.size();
  const double step = c.perimeter_mm / static_cast<double>(n);
  const long m = std::max(1L, roundCount(p.curvature_window_mm / 2.0 / p.sample_spacing_mm));  // as sampleContour's

  // A sample breaks a run where the contour is too sharp or its curvature changes too fast
  // (measured across one window, so that pixel noise averages out). The test is symmetric in
  // the walking direction, which keeps mirror images equivalent.
  std::vector<char> breaks(n, 0);
  size_t num_breaks = 0;
  for (size_t k = 0; k < n; ++k) {
    const double ahead = s[(k + m) % n].curvature;
    const double behind = s[(k + n - m % n) % n].curvature;
    const double rate = std::abs(ahead - behind) / (2.0 * m * step);
    breaks[k] = std::abs(s[k].curvature) > p.max_abs_curvature || rate > p.max_curvature_rate;
    num_breaks += breaks[k];
  }

  // Runs of non-break samples, starting after the first break (or anywhere on a smooth loop).
  size_t origin = 0;
  while (num_breaks > 0 && !breaks[origin]) ++origin;
  std::vector<std::pair<size_t, size_t>> runs;  // (first sample, count)
  if (num_breaks == 0) {
    runs.emplace_back(0, n);
  } else {
    size_t k = 0;
    while (k < n) {
      const size_t idx = (origin + k) % n;
      if (breaks[idx]) {
        ++k;
        continue;
      }
      size_t count = 0;
      while (k + count < n && !breaks[(origin + k + count) % n]) ++count;
      runs.emplace_back(idx, count);
      k += count;
    }
  }

  std::vector<Region> regions;
  for (const auto& [first, count] : runs) {
    if (count < 2) continue;
    // Accumulated turning along the run, from the tangents; split into equal-turning pieces.
    std::vector<double> turning(count, 0.0);
    for (size_t i = 1; i < count; ++i) {
      const Vec2& a = s[(first + i - 1) % n].tangent;
      const Vec2& b = s[(first + i) % n].tangent;
      turning[i] = turning[i - 1] + std::abs(std::atan2(cross(a, b), a.dot(b)));
    }
    const double total = turning.back();
    const int pieces = std::max(1, static_cast<int>(std::ceil(total / p.max_turning_rad - 1e-9)));
    size_t begin = 0;
    for (int j = 1; j <= pieces; ++j) {
      size_t end = begin;  // last sample of this piece
      if (j == pieces) {
        end = count - 1;
      } else {
        const double limit = total * j / pieces;
        while (end + 1 < count && turning[end + 1] <= limit) ++end;
      }
      const size_t piece_count = end - begin + 1;
      if (piece_count >= 2) {
        Region r = fitRegion(s, (first + begin) % n, piece_count);
        if (num_breaks > 0)
          extendOverBreaks(r, s, breaks, (first + begin) % n, piece_count, j == 1, j == pieces,
                           p.fit_tolerance_mm);
        if (r.length_mm() >= p.min_region_mm) regions.push_back(r);
      }
      begin = end + 1;
      if (begin >= count) break;
    }
  }
  for (size_t i = 0; i < regions.size(); ++i) regions[i].index = static_cast<int>(i);
  return regions;
}

}  // namespace gripsim
