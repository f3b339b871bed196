#include "gripsim/learned_weights.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace gripsim;

TEST(LearnedWeights, TransformsAreBoundedAndNamed) {
  EXPECT_DOUBLE_EQ(applyTransform(Transform::Clip, 3, 5), 3);
  EXPECT_DOUBLE_EQ(applyTransform(Transform::Clip, 3, 2), 2);
  EXPECT_DOUBLE_EQ(applyTransform(Transform::Log1pClip, 3, 5), std::log(4.0));
  EXPECT_DOUBLE_EQ(applyTransform(Transform::Log1pClip, 3, 1), std::log(2.0));
  EXPECT_DOUBLE_EQ(applyTransform(Transform::Log1pClip, 3, -1), 0);
  // A non-finite criterion (C4 is singular at a 90-degree spread) counts as the clip value.
  EXPECT_DOUBLE_EQ(applyTransform(Transform::Clip, 3, INFINITY), 3);
  EXPECT_DOUBLE_EQ(applyTransform(Transform::Clip, 3, NAN), 3);
  for (Transform t : {Transform::Clip, Transform::Log1pClip}) EXPECT_EQ(transformFromName(transformName(t)), t);
  EXPECT_FALSE(transformFromName("log").has_value());
}

TEST(LearnedWeights, ProbabilityIsTheLogisticOfTheWeightedTransforms) {
  LearnedWeights w;
  w.intercept = 1;
  w.criteria[C2] = {Transform::Clip, 10, 2};
  w.criteria[S2] = {Transform::Log1pClip, 1, 0.5};
  CriteriaValues v;
  v.fill(0);
  v[C2] = 0.25;
  v[S2] = 3;  // clipped to 1
  v[G1] = 100;  // not a configuration criterion: ignored
  const double eta = 1 - 2 * 0.25 - 0.5 * std::log(2.0);
  EXPECT_DOUBLE_EQ(learnedLogit(w, v), eta);
  EXPECT_NEAR(learnedProbability(w, v), 1 / (1 + std::exp(-eta)), 1e-15);
}

TEST(LearnedWeights, RanksByTheLearnedScoreAndKeepsTheQuality) {
  const Contour c = makeContour({{0, 0}, {90, 0}, {110, 40}, {60, 70}, {40, 45}, {10, 60}}, "poly");
  Ranking r = rankContour(c);
  ASSERT_GT(r.configs.size(), 3u);
  std::vector<double> quality;
  for (const auto& rc : r.configs) quality.push_back(rc.quality);
  // Only C1 weighted: configuration ids are named by C1 order (thesis 4.2.6), so the learned
  // order is the id order up to ties, which go to the lower quality.
  LearnedWeights w;
  w.criteria[C1] = {Transform::Clip, 1e9, 1};
  EXPECT_FALSE(rankedByLearnedWeights(r));
  rankByLearnedWeights(r, w);
  EXPECT_TRUE(rankedByLearnedWeights(r));
  ASSERT_EQ(r.config_order.size(), r.configs.size());
  for (std::size_t k = 0; k < r.config_order.size(); ++k) {
    const auto& rc = r.configs[static_cast<std::size_t>(r.config_order[k])];
    EXPECT_EQ(rc.rank, static_cast<int>(k) + 1);
    EXPECT_NEAR(rc.learned_score, learnedProbability(w, rc.criteria), 1e-15);
    if (k == 0) continue;
    const auto& prev = r.configs[static_cast<std::size_t>(r.config_order[k - 1])];
    EXPECT_LE(prev.criteria[C1], rc.criteria[C1]);
    if (prev.criteria[C1] == rc.criteria[C1]) EXPECT_LE(prev.quality, rc.quality);
  }
  for (std::size_t i = 0; i < r.configs.size(); ++i) EXPECT_EQ(r.configs[i].quality, quality[i]);
  // Each grasp lists its configurations in the new order.
  for (const auto& g : r.grasps)
    for (std::size_t k = 1; k < g.config_ids.size(); ++k)
      EXPECT_LT(r.configs[static_cast<std::size_t>(g.config_ids[k - 1])].rank,
                r.configs[static_cast<std::size_t>(g.config_ids[k])].rank);
}
