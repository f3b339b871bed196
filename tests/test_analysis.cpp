// Analyses of thesis 4.4 and 5: correlation, grasp versus configuration rank, parameter
// changes, stability and clustering.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "gripsim/analysis.hpp"

using namespace gripsim;

namespace {

// The Shazia outline of models/objects (copied: core tests read no files), mm.
Contour shazia() {
  const std::vector<Vec2> v{{-48.650, -47.811}, {-3.650, -47.811}, {6.350, -31.811},
                            {16.350, -47.811},  {51.350, -41.811}, {63.350, -7.811},
                            {41.350, -1.811},   {43.350, 14.189},  {63.350, 18.189},
                            {46.350, 52.189},   {16.350, 50.189},  {5.350, 29.189},
                            {-6.650, 54.189},   {-44.650, 47.189}, {-38.650, 18.189},
                            {-60.650, 8.189},   {-61.650, -22.811}};
  return makeContour(v, "shazia");
}

const Ranking& shaziaRanking() {
  static const Ranking r = rankContour(shazia());
  return r;
}

}  // namespace

TEST(Correlation, SelfCorrelationIsOneAndSpearmanIsRankBased) {
  const std::vector<double> x{1, 5, 2, 8, 3};
  EXPECT_DOUBLE_EQ(pearsonCorrelation(x, x), 1.0);
  std::vector<double> neg;
  for (double v : x) neg.push_back(-2 * v + 1);
  EXPECT_DOUBLE_EQ(pearsonCorrelation(x, neg), -1.0);
  // A monotone but nonlinear map: Spearman 1, Pearson below 1.
  std::vector<double> cube;
  for (double v : x) cube.push_back(v * v * v);
  EXPECT_DOUBLE_EQ(spearmanCorrelation(x, cube), 1.0);
  EXPECT_LT(pearsonCorrelation(x, cube), 0.999);
  // Hand-computed: x = 1..4, y = 2, 1, 4, 3 -> r = 0.6.
  EXPECT_NEAR(pearsonCorrelation({1, 2, 3, 4}, {2, 1, 4, 3}), 0.6, 1e-12);
  EXPECT_TRUE(std::isnan(pearsonCorrelation({1, 1, 1}, {1, 2, 3})));
}

TEST(Correlation, FractionalRanksAverageTies) {
  const auto r = fractionalRanks({10, 20, 10, 30, 20});
  const std::vector<double> expected{1.5, 3.5, 1.5, 5, 3.5};
  EXPECT_EQ(r, expected);
}

TEST(Correlation, FractionalRanksOfTiesAreTheirMeanRank) {
  const auto r = fractionalRanks({10, 20, 20, 5, 20});
  EXPECT_DOUBLE_EQ(r[3], 1);
  EXPECT_DOUBLE_EQ(r[0], 2);
  EXPECT_DOUBLE_EQ(r[1], 4);
  EXPECT_DOUBLE_EQ(r[2], 4);
  EXPECT_DOUBLE_EQ(r[4], 4);
}

TEST(Correlation, SpearmanMatchesTheTextbookFormulaWithoutTies) {
  std::mt19937_64 gen(3);
  std::normal_distribution<double> z;
  std::vector<double> x, y;
  for (int i = 0; i < 50; ++i) {
    x.push_back(z(gen));
    y.push_back(x.back() + z(gen));
  }
  const auto rx = fractionalRanks(x), ry = fractionalRanks(y);
  double d2 = 0;
  for (std::size_t i = 0; i < x.size(); ++i) d2 += (rx[i] - ry[i]) * (rx[i] - ry[i]);
  const double n = static_cast<double>(x.size());
  EXPECT_NEAR(spearmanCorrelation(x, y), 1 - 6 * d2 / (n * (n * n - 1)), 1e-12);
  EXPECT_DOUBLE_EQ(spearmanCorrelation({1, 2, 3}, {30, 20, 10}), -1);
  EXPECT_TRUE(std::isnan(spearmanCorrelation({1, 2, 3}, {4, 4, 4})));
  EXPECT_TRUE(std::isnan(spearmanCorrelation({1}, {2})));
}

TEST(Correlation, CriteriaTableIsSymmetricWithUnitDiagonal) {
  const Ranking& r = shaziaRanking();
  ASSERT_GE(r.configs.size(), 5u);
  const CorrelationTable t = criteriaCorrelation(r);
  ASSERT_EQ(t.names.size(), 13u);
  EXPECT_EQ(t.names.back(), "Cf");
  for (int i = 0; i < 13; ++i) {
    for (int j = 0; j < 13; ++j) {
      const double a = t.pearson(i, j), b = t.pearson(j, i);
      EXPECT_TRUE((std::isnan(a) && std::isnan(b)) || a == b) << i << "," << j;
      if (!std::isnan(a)) {
        EXPECT_LE(std::abs(a), 1.0);
      }
    }
    // A criterion is perfectly correlated with itself unless it is constant on this shape.
    if (!std::isnan(t.pearson(i, i))) {
      EXPECT_DOUBLE_EQ(t.pearson(i, i), 1.0);
    }
  }
  // The overall quality is never constant over a shape with several configurations.
  EXPECT_DOUBLE_EQ(t.pearson(12, 12), 1.0);
  EXPECT_DOUBLE_EQ(t.spearman(12, 12), 1.0);
}

TEST(GraspVersusConfiguration, CountsAddUp) {
  const Ranking& r = shaziaRanking();
  const GraspConfigSummary s = graspConfigSummary(r);
  EXPECT_EQ(s.grasps + s.grasps_without_configs, int(r.grasps.size()));
  EXPECT_EQ(s.configs, int(r.configs.size()));
  EXPECT_NEAR(s.configs_per_grasp, double(s.configs) / s.grasps, 1e-12);
  // Four of the ten configuration criteria are the grasp's: ranks agree positively.
  EXPECT_GT(s.rank_vs_best_config, 0.0);
}

TEST(ParameterChanges, OriginalColumnReproducesTheRanking) {
  const Ranking& r = shaziaRanking();
  const auto variants = thesisParameterVariants(r.params);
  ASSERT_EQ(variants.size(), 5u);
  EXPECT_DOUBLE_EQ(variants[1].params.criteria.mu, 0.3);
  EXPECT_DOUBLE_EQ(variants[2].params.criteria.pos_error_mm, 3.0);
  const ParameterChangeTable t = parameterChanges(r, variants, 10);
  ASSERT_EQ(t.rank.size(), 5u);
  const int rows = int(t.config_ids.size());
  EXPECT_EQ(rows, std::min(10, int(r.configs.size())));
  for (int i = 0; i < rows; ++i) {
    EXPECT_EQ(t.rank[0][i], i + 1);
    // The original ranking runs in the canonical frame, the re-ranking on its mapped-back
    // grasps in the input frame: equal up to rounding.
    EXPECT_NEAR(t.quality[0][i], r.configs[r.config_order[i]].quality, 1e-12 * t.quality[0][i]);
    for (std::size_t v = 1; v < t.rank.size(); ++v) {
      EXPECT_GE(t.rank[v][i], 0);
      EXPECT_LE(t.rank[v][i], int(r.configs.size()) * 2);
    }
  }
  // A heavier object cannot be easier to hold: some quality must change with the weight.
  bool weight_matters = false;
  for (int i = 0; i < rows; ++i) weight_matters |= t.quality[4][i] != t.quality[0][i];
  EXPECT_TRUE(weight_matters);
}

TEST(Stability, ZeroDisplacementReproducesTheOriginalRanks) {
  const Ranking& r = shaziaRanking();
  StabilityParams p;
  p.trials = 3;
  p.max_displacement_mm = 0.0;
  const StabilityResult s = stabilityAnalysis(r, p);
  ASSERT_EQ(s.rows.size(), r.configs.size());
  EXPECT_EQ(s.disappeared, 0);
  EXPECT_EQ(s.appeared, 0);
  for (const auto& row : s.rows) {
    EXPECT_EQ(row.trials_present, 3);
    EXPECT_EQ(row.average_rank, row.original_rank);
    EXPECT_EQ(row.worst_rank, row.original_rank);
    // Equal up to rounding: the original ranking runs in the canonical frame.
    EXPECT_NEAR(row.average_quality, row.original_quality, 1e-12 * row.original_quality);
    EXPECT_NEAR(row.worst_change, 0.0, 1e-12 * row.original_quality);
    EXPECT_NEAR(row.average_abs_percent_change, 0.0, 1e-10);
  }
}

TEST(Stability, SameSeedSameTablesOtherSeedOtherTables) {
  const Ranking& r = shaziaRanking();
  StabilityParams p;
  p.trials = 20;
  p.seed = 42;
  const StabilityResult a = stabilityAnalysis(r, p), b = stabilityAnalysis(r, p);
  p.seed = 43;
  const StabilityResult c = stabilityAnalysis(r, p);
  EXPECT_DOUBLE_EQ(a.max_displacement_mm, r.params.criteria.pos_error_mm / 2);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    EXPECT_EQ(a.rows[i].average_rank, b.rows[i].average_rank);
    EXPECT_EQ(a.rows[i].worst_rank, b.rows[i].worst_rank);
    EXPECT_EQ(a.rows[i].trials_present, b.rows[i].trials_present);
    if (a.rows[i].trials_present > 0) {
      EXPECT_EQ(a.rows[i].average_quality, b.rows[i].average_quality);
      EXPECT_EQ(a.rows[i].worst_change, b.rows[i].worst_change);
      EXPECT_TRUE(std::isfinite(a.rows[i].worst_change));
      differs |= a.rows[i].average_quality != c.rows[i].average_quality;
    }
  }
  EXPECT_TRUE(differs);
  EXPECT_EQ(a.disappeared, b.disappeared);
  EXPECT_EQ(a.appeared, b.appeared);
  EXPECT_EQ(a.configs_per_trial, b.configs_per_trial);
}

TEST(Stability, RejectsBadParameters) {
  StabilityParams p;
  EXPECT_EQ(p.validate(), "");
  p.trials = 0;
  EXPECT_NE(p.validate(), "");
}

TEST(Clustering, NeighboursWrapAroundTheContour) {
  EXPECT_TRUE(regionNeighbours({0, 1, 2}, {0, 1, 3}, 10));   // one step
  EXPECT_TRUE(regionNeighbours({0, 1, 3}, {0, 2, 4}, 10));   // two steps: norm sqrt(2)
  EXPECT_FALSE(regionNeighbours({0, 1, 2}, {1, 2, 3}, 10));  // three steps: sqrt(3)
  EXPECT_FALSE(regionNeighbours({0, 1, 2}, {0, 1, 4}, 10));  // a jump of two
  EXPECT_TRUE(regionNeighbours({9, 1, 2}, {0, 1, 2}, 10));   // last region next to the first
  EXPECT_FALSE(regionNeighbours({9, 1, 2}, {0, 1, 2}, 12));  // not with more regions
  // Sorted grasp triplets: {0, 5, 9} and {5, 9, 10} differ only in 0 <-> 10 (n = 11).
  EXPECT_FALSE(regionNeighbours({0, 5, 9}, {5, 9, 10}, 11, false));
  EXPECT_TRUE(regionNeighbours({0, 5, 9}, {5, 9, 10}, 11, true));
}

TEST(Clustering, HandBuiltTripletsGiveKnownClustersAndMinima) {
  // n = 10 regions. A chain 0-1-2-3 that wraps (item 3 reaches item 0 through 9 -> 0),
  // a separate pair 4-5, and an isolated item 6.
  const std::vector<std::array<int, 3>> t{
      {0, 1, 2},  // 0
      {0, 1, 3},  // 1: neighbour of 0
      {0, 2, 4},  // 2: neighbour of 1 only
      {9, 1, 2},  // 3: neighbour of 0 across the wrap
      {5, 6, 7},  // 4
      {5, 6, 8},  // 5: neighbour of 4
      {3, 6, 9},  // 6: alone
  };
  const std::vector<double> q{2.0, 3.0, 1.0, 2.5, 4.0, 4.0, 9.0};
  const ClusterResult c = clusterTriplets(t, q, 10, false);
  EXPECT_EQ(c.num_clusters, 3);
  EXPECT_EQ(c.cluster[0], c.cluster[1]);
  EXPECT_EQ(c.cluster[0], c.cluster[2]);
  EXPECT_EQ(c.cluster[0], c.cluster[3]);
  EXPECT_EQ(c.cluster[4], c.cluster[5]);
  EXPECT_NE(c.cluster[0], c.cluster[4]);
  EXPECT_NE(c.cluster[6], c.cluster[0]);
  EXPECT_NE(c.cluster[6], c.cluster[4]);
  // Minima: 0 (beats 1 and 3), 2 (beats 1), 4 (ties 5, earlier wins), 6 (no neighbours).
  const std::vector<bool> minima{true, false, true, false, true, false, true};
  EXPECT_EQ(c.local_minimum, minima);
  EXPECT_EQ(c.num_minima, 4);
  EXPECT_NEAR(c.minima_percent, 400.0 / 7, 1e-12);
}

TEST(Clustering, ShapeClustersCoverEveryGrip) {
  const Ranking& r = shaziaRanking();
  const ClusterResult g = clusterGrasps(r), c = clusterConfigurations(r);
  EXPECT_EQ(int(g.cluster.size()), graspConfigSummary(r).grasps);  // grasps with configurations
  EXPECT_EQ(g.ids.size(), g.cluster.size());
  EXPECT_EQ(c.cluster.size(), r.configs.size());
  EXPECT_EQ(c.ids, r.config_order);
  // The best grip is always a local minimum of its cluster.
  EXPECT_TRUE(c.local_minimum.front());
  EXPECT_TRUE(g.local_minimum.front());
  EXPECT_GE(c.num_minima, c.num_clusters);
  EXPECT_LE(c.num_minima, int(r.configs.size()));
}
