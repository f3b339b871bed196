// Fitting learned weights of the ten configuration criteria with nested leave-one-shape-out
// validation (thesis 7.3.1; docs/design.md §Report).
#include "gripsim/report/learned_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "gripsim/error.hpp"
#include "gripsim/report/report_stats.hpp"
#include "gripsim/units.hpp"

namespace gripsim::report {
namespace {


// The `level` quantile (linear interpolation) of column j's finite values over `rows`; 0 when none.
double columnQuantile(const Eigen::MatrixXd& x, const std::vector<int>& rows, Eigen::Index j, double level) {
  std::vector<double> v;
  for (int r : rows)
    if (std::isfinite(x(r, j))) v.push_back(x(r, j));
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = level * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t k = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - static_cast<double>(i)) * (v[k] - v[i]);
}

CriteriaValues rowValues(const Eigen::MatrixXd& x, Eigen::Index r) {
  CriteriaValues v;
  v.fill(kNaN);
  for (int k = 0; k < kNumQualityCriteria; ++k) v[static_cast<std::size_t>(k)] = x(r, k);
  return v;
}

std::vector<int> rowsOfShapes(const std::vector<std::vector<int>>& shape_rows, const std::vector<int>& shapes) {
  std::vector<int> rows;
  for (int s : shapes) rows.insert(rows.end(), shape_rows[static_cast<std::size_t>(s)].begin(),
                                   shape_rows[static_cast<std::size_t>(s)].end());
  return rows;
}

std::vector<ModelChoice> grid(const LearnedModelOptions& opt) {
  std::vector<ModelChoice> g;
  for (Transform t : opt.transforms)
    for (double level : opt.clip_levels)
      for (double penalty : opt.penalties) g.push_back({t, level, penalty});
  GRIPSIM_DEMAND(!g.empty());
  return g;
}

// Fits of a candidate on every shape but a set of one or two (the inner folds of two outer
// folds train on the same shapes): fitted once, kept.
class FitCache {
public:
  FitCache(const Eigen::MatrixXd& x, const std::vector<int>& y, const std::vector<std::vector<int>>& shape_rows,
           const std::vector<ModelChoice>& grid, bool nonneg)
      : x_(x), y_(y), shape_rows_(shape_rows), grid_(grid), nonneg_(nonneg) {}

  const LearnedWeights& without(std::size_t candidate, int a, int b) {
    const auto key = std::make_tuple(candidate, std::min(a, b), std::max(a, b));
    auto it = fits_.find(key);
    if (it != fits_.end()) return it->second;
    std::vector<int> rows;
    for (int s = 0; s < static_cast<int>(shape_rows_.size()); ++s)
      if (s != a && s != b) rows.insert(rows.end(), shape_rows_[static_cast<std::size_t>(s)].begin(),
                                        shape_rows_[static_cast<std::size_t>(s)].end());
    return fits_.emplace(key, fitChoice(x_, y_, rows, grid_[candidate], nonneg_)).first->second;
  }

private:
  const Eigen::MatrixXd& x_;
  const std::vector<int>& y_;
  const std::vector<std::vector<int>>& shape_rows_;
  const std::vector<ModelChoice>& grid_;
  bool nonneg_;
  std::map<std::tuple<std::size_t, int, int>, LearnedWeights> fits_;
};

// Pooled LOSO AUC of a candidate over `shapes`, each predicted by a fit without it (and
// without `outer`, -1 for none).
double losoAuc(FitCache& cache, std::size_t candidate, const Eigen::MatrixXd& x, const std::vector<int>& y,
               const std::vector<std::vector<int>>& shape_rows, const std::vector<int>& shapes, int outer) {
  std::vector<double> p;
  std::vector<int> label;
  for (int s : shapes) {
    const LearnedWeights& w = cache.without(candidate, s, outer < 0 ? s : outer);
    for (int r : shape_rows[static_cast<std::size_t>(s)]) {
      p.push_back(learnedLogit(w, rowValues(x, r)));
      label.push_back(y[static_cast<std::size_t>(r)]);
    }
  }
  return stats::rocAuc(p, label);
}

// The candidate with the best LOSO AUC over `shapes`; ties go to the larger penalty (the simpler model).
std::pair<std::size_t, double> choose(FitCache& cache, const std::vector<ModelChoice>& g, const Eigen::MatrixXd& x,
                                      const std::vector<int>& y, const std::vector<std::vector<int>>& shape_rows,
                                      const std::vector<int>& shapes, int outer) {
  std::size_t best = 0;
  double best_auc = -1;
  for (std::size_t c = 0; c < g.size(); ++c) {
    const double auc = losoAuc(cache, c, x, y, shape_rows, shapes, outer);
    if (!std::isfinite(auc)) continue;
    if (auc > best_auc + 1e-12 || (std::abs(auc - best_auc) <= 1e-12 && g[c].penalty > g[best].penalty)) {
      best = c;
      best_auc = auc;
    }
  }
  return {best, best_auc};
}

}  // namespace

LearnedWeights fitChoice(const Eigen::MatrixXd& x, const std::vector<int>& y, const std::vector<int>& rows,
                         const ModelChoice& choice, bool nonneg) {
  GRIPSIM_DEMAND(x.cols() == kNumQualityCriteria && !rows.empty());
  LearnedWeights w;
  w.clip_level = choice.clip_level;
  Eigen::MatrixXd z(static_cast<Eigen::Index>(rows.size()), kNumQualityCriteria);
  std::vector<int> yr;
  for (int r : rows) yr.push_back(y[static_cast<std::size_t>(r)]);
  for (int k = 0; k < kNumQualityCriteria; ++k) {
    CriterionWeight& c = w.criteria[static_cast<std::size_t>(k)];
    c.transform = choice.transform;
    c.clip_at = columnQuantile(x, rows, k, choice.clip_level);
    for (std::size_t i = 0; i < rows.size(); ++i)
      z(static_cast<Eigen::Index>(i), k) = applyTransform(c.transform, c.clip_at, x(rows[i], k));
  }
  // Active set: with nonneg, the most negative weight leaves and the rest are refitted.
  std::vector<int> active(kNumQualityCriteria);
  for (int k = 0; k < kNumQualityCriteria; ++k) active[static_cast<std::size_t>(k)] = k;
  for (auto& c : w.criteria) c.weight = 0;
  while (!active.empty()) {
    Eigen::MatrixXd za(z.rows(), static_cast<Eigen::Index>(active.size()));
    for (std::size_t j = 0; j < active.size(); ++j) za.col(static_cast<Eigen::Index>(j)) = z.col(active[j]);
    const stats::LogisticModel m = stats::fitLogistic(za, yr, choice.penalty);
    const Eigen::VectorXd b = m.rawCoefficients();  // logit per unit: > 0 means a negative weight
    Eigen::Index worst = -1;
    for (Eigen::Index j = 0; j < b.size(); ++j)
      if (nonneg && b[j] > 0 && (worst < 0 || b[j] > b[worst])) worst = j;
    if (worst < 0) {
      for (std::size_t j = 0; j < active.size(); ++j)
        w.criteria[static_cast<std::size_t>(active[j])].weight = -b[static_cast<Eigen::Index>(j)];
      w.intercept = m.rawIntercept();
      return w;
    }
    active.erase(active.begin() + worst);
  }
  // Every weight would be negative: the base rate alone.
  const double rate = std::clamp(static_cast<double>(std::count(yr.begin(), yr.end(), 1)) / static_cast<double>(yr.size()),
                                 1e-3, 1 - 1e-3);
  w.intercept = std::log(rate / (1 - rate));
  return w;
}

LearnedFit fitLearnedWeights(const Eigen::MatrixXd& x, const std::vector<int>& y, const std::vector<int>& shape,
                             int n_shapes, const LearnedModelOptions& opt) {
  GRIPSIM_DEMAND(x.rows() == static_cast<Eigen::Index>(y.size()) && y.size() == shape.size() && n_shapes > 0);
  std::vector<std::vector<int>> shape_rows(static_cast<std::size_t>(n_shapes));
  for (std::size_t r = 0; r < shape.size(); ++r) shape_rows[static_cast<std::size_t>(shape[r])].push_back(static_cast<int>(r));
  std::vector<int> all_shapes(static_cast<std::size_t>(n_shapes));
  for (int s = 0; s < n_shapes; ++s) all_shapes[static_cast<std::size_t>(s)] = s;
  std::vector<int> all_rows = rowsOfShapes(shape_rows, all_shapes);

  LearnedFit fit;
  fit.nested_p.assign(y.size(), kNaN);
  fit.choice = opt.fallback;
  fit.validated = n_shapes >= 3;
  if (fit.validated) {
    const std::vector<ModelChoice> g = grid(opt);
    FitCache cache(x, y, shape_rows, g, opt.nonneg);
    const auto [chosen, auc] = choose(cache, g, x, y, shape_rows, all_shapes, -1);
    fit.choice = g[chosen];
    fit.choice_loso_auc = auc;
    for (int o = 0; o < n_shapes; ++o) {
      std::vector<int> inner;
      for (int s : all_shapes)
        if (s != o) inner.push_back(s);
      const std::size_t c = choose(cache, g, x, y, shape_rows, inner, o).first;
      fit.outer_choices.push_back(g[c]);
      const LearnedWeights& w = cache.without(c, o, o);
      for (int r : shape_rows[static_cast<std::size_t>(o)])
        fit.nested_p[static_cast<std::size_t>(r)] = learnedProbability(w, rowValues(x, r));
    }
  }
  fit.weights = fitChoice(x, y, all_rows, fit.choice, opt.nonneg);
  for (int k = 0; k < kNumQualityCriteria; ++k) {
    const CriterionWeight& c = fit.weights.criteria[static_cast<std::size_t>(k)];
    double s = 0, s2 = 0;
    for (int r : all_rows) {
      const double t = applyTransform(c.transform, c.clip_at, x(r, k));
      s += t;
      s2 += t * t;
    }
    const double n = static_cast<double>(all_rows.size());
    fit.feature_sd[static_cast<std::size_t>(k)] = std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)));
  }
  return fit;
}

}  // namespace gripsim::report
