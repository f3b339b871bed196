#include "gripsim/ranking.hpp"

#include <gtest/gtest.h>

#include <set>

#include "gripsim/error.hpp"

using namespace gripsim;

namespace {
// Irregular outlines with straight and curved parts, concave notches and a two-finger option.
std::vector<Contour> testShapes() {
  std::vector<Contour> shapes;
  shapes.push_back(makeContour({{0, 0}, {90, 0}, {110, 40}, {60, 70}, {40, 45}, {10, 60}}, "poly"));
  std::vector<Vec2> blob;
  for (int i = 0; i < 240; ++i) {
    const double t = 2 * kPi * i / 240;
    blob.push_back((50 + 8 * std::cos(3 * t)) * unitFromAngle(t));
  }
  shapes.push_back(makeContour(blob, "trefoil"));
  shapes.push_back(makeContour({{0, 0}, {140, 0}, {140, 60}, {90, 60}, {80, 40}, {60, 40}, {50, 60}, {0, 60}}, "notched"));
  return shapes;
}

std::vector<double> sortedQualities(const Ranking& r) {
  std::vector<double> q;
  for (int id : r.config_order) q.push_back(r.configs[id].quality);
  return q;
}
}  // namespace

TEST(Ranking, RanksAreConsistent) {
  for (const Contour& c : testShapes()) {
    const Ranking r = rankContour(c);
    ASSERT_FALSE(r.configs.empty()) << c.name;
    for (size_t k = 0; k + 1 < r.config_order.size(); ++k)
      EXPECT_LE(r.configs[r.config_order[k]].quality, r.configs[r.config_order[k + 1]].quality);
    // Configuration ids follow C1 (thesis 4.2.6).
    for (size_t id = 0; id + 1 < r.configs.size(); ++id)
      EXPECT_LE(r.configs[id].criteria[C1], r.configs[id + 1].criteria[C1]);
    // Every configuration appears once in its grasp's list, best first.
    std::set<int> seen;
    for (const RankedGrasp& g : r.grasps) {
      for (size_t k = 0; k < g.config_ids.size(); ++k) {
        EXPECT_EQ(r.configs[g.config_ids[k]].config.grasp_id, g.grasp.id);
        if (k > 0) EXPECT_LT(r.configs[g.config_ids[k - 1]].rank, r.configs[g.config_ids[k]].rank);
        seen.insert(g.config_ids[k]);
      }
      EXPECT_LE(g.config_ids.size(), g.grasp.two_finger ? 1u : 3u);
      EXPECT_NEAR(g.quality, graspQuality(g.criteria), 1e-12);
    }
    EXPECT_EQ(seen.size(), r.configs.size());
    EXPECT_EQ(r.best().rank, 1);
  }
}

TEST(Ranking, InvariantUnderTranslationAndRotation) {
  for (const Contour& c : testShapes()) {
    const std::vector<double> base = sortedQualities(rankContour(c));
    for (double angle : {0.3, 2.0, -1.2}) {
      const Contour moved = transformContour(c, angle, {250, -130});
      const std::vector<double> q = sortedQualities(rankContour(moved));
      ASSERT_EQ(q.size(), base.size()) << c.name << " rotated " << angle;
      // Relative: grips with a contact almost on a region end have S3 near lambda / 0.001 mm.
      for (size_t i = 0; i < q.size(); ++i) EXPECT_NEAR(q[i], base[i], 1e-5 * (1 + base[i])) << c.name;
    }
  }
}

TEST(Ranking, MirrorImageHasTheSameBestQuality) {
  for (const Contour& c : testShapes()) {
    const Ranking a = rankContour(c);
    const Ranking b = rankContour(transformContour(c, 0.4, {10, 20}, /*mirror=*/true));
    ASSERT_EQ(a.configs.size(), b.configs.size()) << c.name;
    EXPECT_NEAR(a.best().quality, b.best().quality, 1e-6) << c.name;
  }
}

TEST(Ranking, ParametersShiftQualitiesAsTheThesisSays) {
  const Contour c = testShapes()[0];
  SelectionParams light, heavy;
  light.criteria.weight = 0.5;
  heavy.criteria.weight = 2;
  // A heavier object makes every grip worse (S2, G2 and C5 scale with W).
  const Ranking l = rankContour(c, light), h = rankContour(c, heavy);
  ASSERT_EQ(l.configs.size(), h.configs.size());
  for (size_t i = 0; i < l.configs.size(); ++i) EXPECT_LT(l.configs[i].quality, h.configs[i].quality);
}

TEST(Ranking, InvalidParametersAreInputErrors) {
  SelectionParams p;
  p.criteria.mu = -1;
  EXPECT_THROW(rankContour(testShapes()[0], p), InputError);
}
