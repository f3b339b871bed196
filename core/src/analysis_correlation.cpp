// Correlation analyses: criteria against each other (thesis 4.4.1) and grasp rank against
// configuration rank (thesis 5.2, Table 5.1).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "gripsim/analysis.hpp"
#include "gripsim/units.hpp"

namespace gripsim {

namespace {
}

double pearsonCorrelation(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n < 2 || y.size() != n) return kNaN;
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  // A constant series has no correlation with anything (the thesis's S4 on flat shapes).
  if (sxx <= 0 || syy <= 0) return kNaN;
  return std::clamp(sxy / std::sqrt(sxx * syy), -1.0, 1.0);
}

std::vector<double> fractionalRanks(const std::vector<double>& x) {
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  std::vector<double> ranks(x.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && x[order[j + 1]] == x[order[i]]) ++j;
    const double average = 0.5 * (double(i) + double(j)) + 1.0;  // ranks i+1 .. j+1
    for (std::size_t k = i; k <= j; ++k) ranks[order[k]] = average;
    i = j + 1;
  }
  return ranks;
}

double spearmanCorrelation(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) return kNaN;
  return pearsonCorrelation(fractionalRanks(x), fractionalRanks(y));
}

CorrelationTable criteriaCorrelation(const Ranking& r) {
  constexpr int kSeries = kNumCriteria + 1;
  CorrelationTable t;
  for (int c = 0; c < kNumCriteria; ++c) t.names.push_back(criterionName(c));
  t.names.push_back("Cf");
  std::vector<std::vector<double>> series(kSeries);
  for (const auto& cfg : r.configs) {
    for (int c = 0; c < kNumCriteria; ++c) series[c].push_back(cfg.criteria[c]);
    series[kNumCriteria].push_back(cfg.quality);
  }
  t.samples = int(r.configs.size());
  t.pearson = Eigen::MatrixXd::Constant(kSeries, kSeries, kNaN);
  t.spearman = Eigen::MatrixXd::Constant(kSeries, kSeries, kNaN);
  for (int i = 0; i < kSeries; ++i) {
    for (int j = 0; j <= i; ++j) {
      t.pearson(i, j) = t.pearson(j, i) = pearsonCorrelation(series[i], series[j]);
      t.spearman(i, j) = t.spearman(j, i) = spearmanCorrelation(series[i], series[j]);
    }
  }
  return t;
}

GraspConfigSummary graspConfigSummary(const Ranking& r) {
  GraspConfigSummary s;
  std::vector<double> grasp_rank, best_rank, mean_rank, count;
  for (const auto& g : r.grasps) {
    if (g.config_ids.empty()) {
      ++s.grasps_without_configs;
      continue;
    }
    double best = std::numeric_limits<double>::infinity(), sum = 0;
    for (int id : g.config_ids) {
      const double rank = r.configs[id].rank;
      best = std::min(best, rank);
      sum += rank;
    }
    grasp_rank.push_back(g.rank);
    best_rank.push_back(best);
    mean_rank.push_back(sum / g.config_ids.size());
    count.push_back(double(g.config_ids.size()));
    s.configs += int(g.config_ids.size());
  }
  s.grasps = int(grasp_rank.size());
  s.configs_per_grasp = s.grasps > 0 ? double(s.configs) / s.grasps : 0.0;
  s.rank_vs_best_config = pearsonCorrelation(grasp_rank, best_rank);
  s.rank_vs_average_config = pearsonCorrelation(grasp_rank, mean_rank);
  s.rank_vs_config_count = pearsonCorrelation(grasp_rank, count);
  return s;
}

}  // namespace gripsim
