// Pose invariance (docs/design.md §Pose invariance): every built-in shape, every MPEG-7
// silhouette, noisy and exactly symmetric outlines rank the same after random rigid motions
// (angles, offsets up to a metre) and in their mirror image, from any starting vertex: counts,
// the top-5 qualities and, without a symmetry, the top-5 configurations themselves (contacts
// mapped through the motion).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "gripsim/io/shape_source.hpp"
#include "gripsim/ranking.hpp"

namespace fs = std::filesystem;
using namespace gripsim;

namespace {

constexpr int kMotions = 8;            // random rigid motions per outline, plus one mirror image
constexpr size_t kTop = 5;
constexpr double kQualityRel = 1e-3;   // 0.1 %
constexpr double kContactMm = 0.1;

struct Outline {
  Contour contour;
  bool symmetric;  // has a rotation or reflection symmetry: candidates tie exactly
};

Contour polygon(std::vector<Vec2> v, const std::string& name) { return makeContour(std::move(v), name); }

// Exactly symmetric outlines and noisy ones (a pixel staircase, a jittered blob).
std::vector<Outline> syntheticOutlines() {
  std::vector<Outline> out;
  const double a = 15, l = 45;  // plus-shaped cross: four 30 mm arms, 30 mm wide
  out.push_back({polygon({{a, -a}, {l, -a}, {l, a}, {a, a}, {a, l}, {-a, l}, {-a, a}, {-l, a},
                          {-l, -a}, {-a, -a}, {-a, -l}, {a, -l}}, "cross"), true});
  out.push_back({polygon({{-50, 20}, {50, 20}, {50, 40}, {10, 40}, {10, 100}, {-10, 100}, {-10, 40},
                          {-50, 40}}, "tshape"), true});
  std::vector<Vec2> hexagon, octagon;
  for (int i = 0; i < 6; ++i) hexagon.push_back(50 * unitFromAngle(2 * kPi * i / 6));
  for (int i = 0; i < 8; ++i) octagon.push_back(45 * unitFromAngle(2 * kPi * i / 8 + 0.1));
  out.push_back({polygon(hexagon, "hexagon"), true});
  std::vector<Vec2> gear;  // twelve trapezoidal teeth
  for (int k = 0; k < 12; ++k)
    for (const auto& [da, r] : {std::pair{0.0, 40.0}, {0.08, 48.0}, {0.32, 48.0}, {0.4, 40.0}})
      gear.push_back(r * unitFromAngle(2 * kPi * k / 12 + da));
  out.push_back({polygon(gear, "gear"), true});
  out.push_back({polygon(octagon, "octagon"), true});
  // Staircase: a disc of radius 45 rasterised on a 1.5 mm grid, boundary walked along pixel edges.
  std::vector<Vec2> stairs;
  const double px = 1.5;
  for (int q = 0; q < 4; ++q)
    for (int k = 0; k < 30; ++k) {
      const double t0 = kPi / 2 * (q + k / 30.0), t1 = kPi / 2 * (q + (k + 1) / 30.0);
      const Vec2 p0 = 45 * unitFromAngle(t0), p1 = 45 * unitFromAngle(t1);
      const Vec2 g0(std::round(p0.x() / px) * px, std::round(p0.y() / px) * px);
      const Vec2 g1(std::round(p1.x() / px) * px, std::round(p1.y() / px) * px);
      stairs.push_back(g0);
      stairs.push_back(q % 2 == 0 ? Vec2(g1.x(), g0.y()) : Vec2(g0.x(), g1.y()));
    }
  out.push_back({polygon(stairs, "staircase"), true});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::vector<Vec2> blob;
  for (int i = 0; i < 300; ++i) {
    const double t = 2 * kPi * i / 300;
    blob.push_back((55 + 12 * std::cos(2 * t) + 6 * std::sin(3 * t + 0.4) + jitter(rng)) * unitFromAngle(t));
  }
  out.push_back({polygon(blob, "jittered blob"), false});
  return out;
}

// Built-in shapes with a rotation or reflection symmetry.
const std::set<std::string> kSymmetricBuiltins = {"brick", "bridge", "disk", "lshape", "nut", "spoon", "square", "star", "triangle"};

std::vector<Outline> allOutlines() {
  std::vector<Outline> out;
  for (const std::string& name : io::builtinShapeNames())
    out.push_back({io::builtinShape(name), kSymmetricBuiltins.count(name) > 0});
  std::vector<fs::path> images;
  for (const auto& e : fs::directory_iterator(fs::path(GRIPSIM_TEST_DATA) / "mpeg7"))
    if (e.path().extension() == ".png") images.push_back(e.path());
  std::sort(images.begin(), images.end());
  for (const fs::path& p : images) {
    io::LoadNotes notes;
    out.push_back({io::loadShape(p.string(), io::ImageScale{0, 100}, &notes), false});
  }
  for (Outline& o : syntheticOutlines()) out.push_back(std::move(o));
  return out;
}

struct Motion {
  double angle;
  Vec2 offset;
  bool mirror;
  Vec2 apply(const Vec2& p) const { return rotate(mirror ? Vec2(-p.x(), p.y()) : p, angle) + offset; }
};

// The largest differences seen where counts agree, for the summary line.
struct Worst {
  double quality_rel = 0, contact_mm = 0;
};

// Why the moved ranking differs from the original, or empty.
std::string difference(const Ranking& a, const Ranking& b, const Motion& m, bool symmetric, Worst* worst) {
  char buf[200];
  if (a.grasps.size() != b.grasps.size() || a.configs.size() != b.configs.size()) {
    std::snprintf(buf, sizeof buf, "%zu grasps / %zu configurations against %zu / %zu", b.grasps.size(),
                  b.configs.size(), a.grasps.size(), a.configs.size());
    return buf;
  }
  for (size_t k = 0; k < std::min(kTop, a.config_order.size()); ++k) {
    const RankedConfiguration &ca = a.configs[a.config_order[k]], &cb = b.configs[b.config_order[k]];
    const double rel = std::abs(ca.quality - cb.quality) / std::abs(ca.quality);
    worst->quality_rel = std::max(worst->quality_rel, rel);
    if (rel > kQualityRel) {
      std::snprintf(buf, sizeof buf, "rank %zu quality %.6g against %.6g", k + 1, cb.quality, ca.quality);
      return buf;
    }
    if (symmetric) continue;
    for (int f = 0; f < 3; ++f) {
      // A mirror image swaps the first and second fingers (F1 sits on the palm's -x side).
      const int fa = m.mirror && f < 2 ? 1 - f : f;
      const double d = (m.apply(ca.config.contacts_mm[fa]) - cb.config.contacts_mm[f]).norm();
      worst->contact_mm = std::max(worst->contact_mm, d);
      if (d > kContactMm) {
        std::snprintf(buf, sizeof buf, "rank %zu finger %d contact %.3g mm away", k + 1, f + 1, d);
        return buf;
      }
    }
  }
  return "";
}

}  // namespace

TEST(PoseInvariance, RigidMotionsAndMirrorImagesRankTheSame) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> angle(-kPi, kPi), offset(-1000, 1000);
  int differing_motions = 0, motions = 0, differing_outlines = 0;
  Worst worst;
  const std::vector<Outline> outlines = allOutlines();
  for (const Outline& o : outlines) {
    const Ranking base = rankContour(o.contour);
    bool differs = false;
    for (int i = 0; i <= kMotions; ++i) {
      const Motion m{angle(rng), Vec2(offset(rng), offset(rng)), i == kMotions};
      Contour c = transformContour(o.contour, m.angle, m.offset, m.mirror);
      // Any vertex may come first.
      std::rotate(c.vertices.begin(), c.vertices.begin() + static_cast<long>(i % c.vertices.size()), c.vertices.end());
      const Ranking moved = rankContour(c);
      const std::string why = difference(base, moved, m, o.symmetric, &worst);
      ++motions;
      if (why.empty()) continue;
      ++differing_motions, differs = true;
      ADD_FAILURE() << o.contour.name << (m.mirror ? " mirrored" : " moved") << " by " << m.angle
                    << " rad: " << why;
    }
    differing_outlines += differs;
  }
  std::printf("pose invariance: %d of %d motions differ, on %d of %zu outlines; largest top-5 quality "
              "difference %.2g (relative), contact difference %.2g mm\n",
              differing_motions, motions, differing_outlines, outlines.size(), worst.quality_rel, worst.contact_mm);
}
