// The report's statistics against independent references: brute-force pair counts, the
// textbook Spearman formula, hand-computed values and a known logistic model.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "gripsim/report/report_stats.hpp"

using namespace gripsim::report::stats;

namespace {

// O(n^2) Mann-Whitney count: pairs (positive, negative) ordered right, ties one half.
double pairCountAuc(const std::vector<double>& s, const std::vector<int>& l) {
  double wins = 0, pairs = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = 0; j < s.size(); ++j)
      if (l[i] == 1 && l[j] == 0) {
        pairs += 1;
        wins += s[i] > s[j] ? 1.0 : s[i] == s[j] ? 0.5 : 0.0;
      }
  return wins / pairs;
}

}  // namespace

TEST(ReportStats, AucEqualsAnIndependentPairCountWithTies) {
  std::mt19937_64 gen(11);
  std::uniform_int_distribution<int> value(0, 9);  // few values: many ties
  std::bernoulli_distribution coin(0.4);
  for (int rep = 0; rep < 5; ++rep) {
    std::vector<double> s;
    std::vector<int> l;
    for (int i = 0; i < 150; ++i) {
      l.push_back(coin(gen) ? 1 : 0);
      s.push_back(value(gen) + (l.back() ? 2 * rep : 0));
    }
    EXPECT_NEAR(rocAuc(s, l), pairCountAuc(s, l), 1e-12);
  }
  EXPECT_DOUBLE_EQ(rocAuc({1, 2, 3, 4}, {0, 0, 1, 1}), 1.0);
  EXPECT_DOUBLE_EQ(rocAuc({1, 2, 3, 4}, {1, 1, 0, 0}), 0.0);
  EXPECT_DOUBLE_EQ(rocAuc({5, 5, 5, 5}, {1, 0, 1, 0}), 0.5);
  EXPECT_TRUE(std::isnan(rocAuc({1, 2}, {1, 1})));
}

// Summed over groups, the counts give the AUC over the pairs within each group only.
TEST(ReportStats, PairCountsOfGroupsAddUpToTheWithinGroupPairCount) {
  std::mt19937_64 gen(7);
  std::uniform_int_distribution<int> value(0, 6);
  std::bernoulli_distribution coin(0.5);
  PairCount sum;
  double wins = 0, pairs = 0;
  for (int g = 0; g < 4; ++g) {
    std::vector<double> s;
    std::vector<int> l;
    for (int i = 0; i < 40; ++i) {
      l.push_back(coin(gen) ? 1 : 0);
      s.push_back(value(gen) + 10 * g - 3 * l.back());  // across groups the order is the other way
    }
    const PairCount c = pairCount(s, l);
    EXPECT_NEAR(c.auc(), pairCountAuc(s, l), 1e-12);
    for (std::size_t i = 0; i < s.size(); ++i)
      for (std::size_t j = 0; j < s.size(); ++j)
        if (l[i] && !l[j]) {
          pairs += 1;
          wins += s[i] > s[j] ? 1 : s[i] == s[j] ? 0.5 : 0;
        }
    sum += c;
  }
  EXPECT_DOUBLE_EQ(sum.pairs, pairs);
  EXPECT_NEAR(sum.auc(), wins / pairs, 1e-12);
  EXPECT_LT(sum.auc(), 0.4);
  EXPECT_TRUE(std::isnan(pairCount({1, 2}, {0, 0}).auc()));
}

// The precision-recall steps by hand: scores 4 3 3 1, labels 1 1 0 1.
TEST(ReportStats, PrCurveByHandAndItsAreaIsTheAveragePrecision) {
  const std::vector<double> s{4, 3, 3, 1};
  const std::vector<int> l{1, 1, 0, 1};
  const auto pts = prCurve(s, l);
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_DOUBLE_EQ(pts[0].recall, 1.0 / 3);
  EXPECT_DOUBLE_EQ(pts[0].precision, 1.0);
  EXPECT_DOUBLE_EQ(pts[1].recall, 2.0 / 3);
  EXPECT_DOUBLE_EQ(pts[1].precision, 2.0 / 3);
  EXPECT_DOUBLE_EQ(pts[2].recall, 1.0);
  EXPECT_DOUBLE_EQ(pts[2].precision, 3.0 / 4);
  double area = 0, recall = 0;
  for (const auto& p : pts) {
    area += (p.recall - recall) * p.precision;
    recall = p.recall;
  }
  EXPECT_NEAR(area, averagePrecision(s, l), 1e-12);
  EXPECT_TRUE(prCurve({1, 2}, {0, 0}).empty());
}

TEST(ReportStats, RocCurveAreaIsTheAuc) {
  std::mt19937_64 gen(5);
  std::uniform_int_distribution<int> value(0, 20);
  std::bernoulli_distribution coin(0.5);
  std::vector<double> s;
  std::vector<int> l;
  for (int i = 0; i < 300; ++i) {
    l.push_back(coin(gen) ? 1 : 0);
    s.push_back(value(gen) + 5 * l.back());
  }
  const auto pts = rocCurve(s, l);
  ASSERT_GE(pts.size(), 2u);
  EXPECT_DOUBLE_EQ(pts.front().fpr, 0);
  EXPECT_DOUBLE_EQ(pts.back().fpr, 1);
  EXPECT_DOUBLE_EQ(pts.back().tpr, 1);
  double area = 0;  // trapezoids: tied scores give a diagonal step, i.e. half credit
  for (std::size_t i = 1; i < pts.size(); ++i)
    area += (pts[i].fpr - pts[i - 1].fpr) * 0.5 * (pts[i].tpr + pts[i - 1].tpr);
  EXPECT_NEAR(area, rocAuc(s, l), 1e-12);
}

TEST(ReportStats, AveragePrecisionByHandAndWithoutTies) {
  // Ranked 1 0 1 0: (1/1 + 2/3) / 2.
  EXPECT_NEAR(averagePrecision({0.9, 0.8, 0.7, 0.6}, {1, 0, 1, 0}), (1.0 + 2.0 / 3.0) / 2, 1e-12);
  // All tied: the precision is the base rate.
  EXPECT_NEAR(averagePrecision({1, 1, 1, 1}, {1, 0, 0, 0}), 0.25, 1e-12);
  // Without ties: the mean over positives of the precision at each positive's rank.
  std::mt19937_64 gen(8);
  std::uniform_real_distribution<double> u;
  std::vector<double> s;
  std::vector<int> l;
  for (int i = 0; i < 100; ++i) {
    s.push_back(u(gen));
    l.push_back(u(gen) < s.back() ? 1 : 0);
  }
  double ap = 0;
  int npos = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!l[i]) continue;
    ++npos;
    int above = 0, pos_above = 0;
    for (std::size_t j = 0; j < s.size(); ++j)
      if (s[j] >= s[i]) {
        ++above;
        pos_above += l[j];
      }
    ap += static_cast<double>(pos_above) / above;
  }
  EXPECT_NEAR(averagePrecision(s, l), ap / npos, 1e-12);
}

TEST(ReportStats, LogisticRegressionRecoversAKnownModel) {
  std::mt19937_64 gen(21);
  std::normal_distribution<double> z;
  std::uniform_real_distribution<double> u;
  const int n = 20000;
  Eigen::MatrixXd x(n, 3);
  std::vector<int> y;
  for (int i = 0; i < n; ++i) {
    x(i, 0) = z(gen);
    x(i, 1) = 3 + 2 * z(gen);
    x(i, 2) = 7;  // constant: ignored, weight 0
    const double eta = 0.5 + 1.5 * x(i, 0) - 0.75 * x(i, 1);
    y.push_back(u(gen) < 1 / (1 + std::exp(-eta)) ? 1 : 0);
  }
  const auto m = fitLogistic(x, y, 1e-3);
  EXPECT_TRUE(m.converged);
  const auto b = m.rawCoefficients();
  EXPECT_NEAR(b[0], 1.5, 0.1);
  EXPECT_NEAR(b[1], -0.75, 0.06);
  EXPECT_DOUBLE_EQ(b[2], 0.0);
  EXPECT_NEAR(m.rawIntercept(), 0.5, 0.15);
  Eigen::VectorXd x0(3);
  x0 << 0, 0, 7;
  EXPECT_NEAR(m.predict(x0), 1 / (1 + std::exp(-m.rawIntercept())), 1e-12);
}

TEST(ReportStats, LogisticRegressionStaysFiniteOnSeparableData) {
  Eigen::MatrixXd x(6, 1);
  x << 1, 2, 3, 4, 5, 6;
  const auto m = fitLogistic(x, {0, 0, 0, 1, 1, 1}, 1.0);
  EXPECT_TRUE(std::isfinite(m.rawCoefficients()[0]));
  EXPECT_GT(m.rawCoefficients()[0], 0);
  Eigen::VectorXd lo(1), hi(1);
  lo << 1;
  hi << 6;
  EXPECT_LT(m.predict(lo), 0.5);
  EXPECT_GT(m.predict(hi), 0.5);
}

TEST(ReportStats, BrierLogLossAndReliability) {
  EXPECT_DOUBLE_EQ(brierScore({1, 0, 0.5}, {1, 0, 1}), 0.25 / 3);
  EXPECT_NEAR(logLoss({0.5, 0.5}, {1, 0}), std::log(2.0), 1e-12);
  // Equal-count bins, lowest probabilities first; the first n % bins bins one larger.
  const auto bins = reliability({0.9, 0.05, 0.5, 0.07, 0.95}, {1, 0, 1, 1, 0}, 2);
  ASSERT_EQ(bins.size(), 2u);
  EXPECT_EQ(bins[0].n, 3);
  EXPECT_DOUBLE_EQ(bins[0].p_lo, 0.05);
  EXPECT_DOUBLE_EQ(bins[0].p_hi, 0.5);
  EXPECT_NEAR(bins[0].mean_predicted, 0.62 / 3, 1e-12);
  EXPECT_NEAR(bins[0].observed_rate, 2.0 / 3, 1e-12);
  EXPECT_EQ(bins[1].n, 2);
  EXPECT_DOUBLE_EQ(bins[1].p_lo, 0.9);
  EXPECT_DOUBLE_EQ(bins[1].p_hi, 0.95);
  EXPECT_DOUBLE_EQ(bins[1].observed_rate, 0.5);
  EXPECT_EQ(reliability({0.2}, {1}, 10).size(), 1u);  // fewer trials than bins
}

TEST(ReportStats, PercentileIntervalInterpolatesAndSkipsNaN) {
  std::vector<double> v;
  for (int i = 1; i <= 101; ++i) v.push_back(i);
  v.push_back(std::nan(""));
  const auto ci = percentileInterval(v, 0.95);
  EXPECT_NEAR(ci.lo, 3.5, 1e-12);
  EXPECT_NEAR(ci.hi, 98.5, 1e-12);
  EXPECT_TRUE(std::isnan(percentileInterval({}).lo));
}

TEST(ReportStats, BootstrapIsSeededAndDrawsGroupsInRange) {
  auto stat = [](const std::vector<int>& g) {
    double s = 0;
    for (int i : g) {
      EXPECT_GE(i, 0);
      EXPECT_LT(i, 7);
      s = s * 7 + i;
    }
    return s;
  };
  const auto a = bootstrapGroups(7, 50, 42, stat), b = bootstrapGroups(7, 50, 42, stat),
             c = bootstrapGroups(7, 50, 43, stat);
  EXPECT_EQ(a.size(), 50u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(ReportStats, CohenKappaByHand) {
  // 8 of 10 alike, each labelling half positive: p_e 0.5, kappa (0.8 - 0.5) / 0.5.
  EXPECT_NEAR(cohenKappa({1, 1, 1, 1, 0, 0, 0, 0, 1, 0}, {1, 1, 1, 0, 0, 0, 0, 1, 1, 0}), 0.6, 1e-12);
  // 7 of 10 alike, positive shares 0.7 and 0.6: p_e 0.7 0.6 + 0.3 0.4 = 0.54.
  EXPECT_NEAR(cohenKappa({1, 1, 1, 1, 1, 1, 1, 0, 0, 0}, {1, 1, 1, 1, 1, 0, 0, 0, 0, 1}), (0.7 - 0.54) / 0.46, 1e-12);
  EXPECT_DOUBLE_EQ(cohenKappa({1, 0, 1, 0}, {1, 0, 1, 0}), 1.0);
  EXPECT_DOUBLE_EQ(cohenKappa({1, 0}, {0, 1}), -1.0);
  // Agreement by chance alone is 0: b independent of a.
  EXPECT_NEAR(cohenKappa({1, 1, 0, 0}, {1, 0, 1, 0}), 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(cohenKappa({1, 1, 1}, {1, 1, 1})));  // p_e 1
  EXPECT_TRUE(std::isnan(cohenKappa({}, {})));
}

TEST(ReportStats, BlandAltmanByHand) {
  // Differences 1, 0, 2, 0: bias 0.75, sd sqrt(2.75 / 3).
  const BlandAltman ba = blandAltman({1, 2, 3, 4}, {2, 2, 5, 4});
  EXPECT_EQ(ba.n, 4);
  EXPECT_DOUBLE_EQ(ba.bias, 0.75);
  EXPECT_NEAR(ba.sd, std::sqrt(2.75 / 3), 1e-12);
  EXPECT_NEAR(ba.lo, 0.75 - 1.96 * std::sqrt(2.75 / 3), 1e-12);
  EXPECT_NEAR(ba.hi, 0.75 + 1.96 * std::sqrt(2.75 / 3), 1e-12);
  // The sign: b - a.
  EXPECT_DOUBLE_EQ(blandAltman({2, 2, 5, 4}, {1, 2, 3, 4}).bias, -0.75);
  const BlandAltman one = blandAltman({1}, {3});
  EXPECT_DOUBLE_EQ(one.bias, 2);
  EXPECT_TRUE(std::isnan(one.sd) && std::isnan(one.lo) && std::isnan(one.hi));
  EXPECT_EQ(blandAltman({}, {}).n, 0);
  EXPECT_TRUE(std::isnan(blandAltman({}, {}).bias));
}
