#include "gripsim/report/learned_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "gripsim/report/report_stats.hpp"

using namespace gripsim;
using namespace gripsim::report;

namespace {

// Six shapes of 60 trials: C3 decides success (with noise), C4 is heavy-tailed noise (a few
// values in the thousands, as at a 90-degree spread), C5 helps when higher when `c5_helps`.
struct Data {
  Eigen::MatrixXd x;
  std::vector<int> y, shape;
};
Data synthetic(bool c5_helps = false, int shapes = 6) {
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> noise(0, 0.1);
  Data d;
  const int n = 60 * shapes;
  d.x = Eigen::MatrixXd::Zero(n, kNumQualityCriteria);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < kNumQualityCriteria; ++k) d.x(i, k) = u(gen);
    if (i % 17 == 0) d.x(i, C4) = 5000 * u(gen);
    const double z = d.x(i, C3) + noise(gen) - (c5_helps ? 0.6 * d.x(i, C5) : 0.0);
    d.y.push_back(z < (c5_helps ? 0.2 : 0.5) ? 1 : 0);
    d.shape.push_back(i % shapes);
  }
  return d;
}

std::vector<double> nestedOf(const LearnedFit& f, const Data& d, int s) {
  std::vector<double> p;
  for (std::size_t i = 0; i < d.y.size(); ++i)
    if (d.shape[i] == s) p.push_back(f.nested_p[i]);
  return p;
}

}  // namespace

TEST(LearnedModel, FindsTheDecidingCriterionOnHeldOutShapes) {
  const Data d = synthetic();
  const LearnedFit f = fitLearnedWeights(d.x, d.y, d.shape, 6);
  ASSERT_TRUE(f.validated);
  EXPECT_EQ(f.outer_choices.size(), 6u);
  for (double p : f.nested_p) EXPECT_TRUE(p > 0 && p < 1);
  EXPECT_GT(stats::rocAuc(f.nested_p, d.y), 0.9);
  EXPECT_GT(f.choice_loso_auc, 0.9);
  const auto& c3 = f.weights.criteria[C3];
  EXPECT_GT(c3.weight, 0);  // lower C3, more success
  for (int k = 0; k < kNumQualityCriteria; ++k)
    if (k != C3)
      EXPECT_LT(std::abs(f.weights.criteria[static_cast<std::size_t>(k)].weight * f.feature_sd[static_cast<std::size_t>(k)]),
                c3.weight * f.feature_sd[C3] / 3) << criterionName(k);
  // C4's largest outliers are clipped: its bound is a training quantile, below its maximum.
  EXPECT_LT(f.weights.criteria[C4].clip_at, d.x.col(C4).maxCoeff());
}

TEST(LearnedModel, AHeldOutShapesLabelsNeverReachItsPrediction) {
  Data d = synthetic();
  const LearnedFit before = fitLearnedWeights(d.x, d.y, d.shape, 6);
  for (std::size_t i = 0; i < d.y.size(); ++i)
    if (d.shape[i] == 2) d.y[i] = 1 - d.y[i];
  const LearnedFit after = fitLearnedWeights(d.x, d.y, d.shape, 6);
  EXPECT_EQ(nestedOf(before, d, 2), nestedOf(after, d, 2));
  EXPECT_NE(nestedOf(before, d, 0), nestedOf(after, d, 0));  // shape 2 trained the others' models
}

TEST(LearnedModel, ClipsAtTheQuantileOfTheTrainingRowsOnly) {
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(12, kNumQualityCriteria);
  std::vector<int> y(12), rows;
  for (int i = 0; i < 12; ++i) {
    x(i, C2) = i < 11 ? i + 1 : 1e6;  // row 11 is not a training row
    y[static_cast<std::size_t>(i)] = i % 2;
    if (i < 11) rows.push_back(i);
  }
  const LearnedWeights w = fitChoice(x, y, rows, {Transform::Clip, 0.9, 1.0}, false);
  EXPECT_DOUBLE_EQ(w.criteria[C2].clip_at, 10);  // 0.9 quantile of 1..11
  EXPECT_DOUBLE_EQ(w.clip_level, 0.9);
  for (const auto& c : w.criteria) EXPECT_EQ(c.transform, Transform::Clip);
}

TEST(LearnedModel, NonNegativeWeightsLeaveOutACriterionThatHelpsWhenHigher) {
  const Data d = synthetic(true);
  const LearnedFit free = fitLearnedWeights(d.x, d.y, d.shape, 6);
  EXPECT_LT(free.weights.criteria[C5].weight, 0);  // higher C5, more success: the warning case
  LearnedModelOptions opt;
  opt.nonneg = true;
  const LearnedFit nn = fitLearnedWeights(d.x, d.y, d.shape, 6, opt);
  for (const auto& c : nn.weights.criteria) EXPECT_GE(c.weight, 0);
  EXPECT_EQ(nn.weights.criteria[C5].weight, 0);
  EXPECT_GT(nn.weights.criteria[C3].weight, 0);
}

TEST(LearnedModel, FewerThanThreeShapesFitTheFallbackWithoutValidation) {
  const Data d = synthetic(false, 2);
  LearnedModelOptions opt;
  opt.fallback = {Transform::Clip, 0.99, 10};
  const LearnedFit f = fitLearnedWeights(d.x, d.y, d.shape, 2, opt);
  EXPECT_FALSE(f.validated);
  EXPECT_EQ(f.choice.penalty, 10);
  EXPECT_EQ(f.weights.criteria[C1].transform, Transform::Clip);
  for (double p : f.nested_p) EXPECT_TRUE(std::isnan(p));
  EXPECT_GT(f.weights.criteria[C3].weight, 0);
}
