// Statistics of the criterion-versus-success report (docs/design.md §Report).
#include "gripsim/report/report_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "gripsim/analysis.hpp"
#include "gripsim/error.hpp"
#include "gripsim/proportion.hpp"
#include "gripsim/units.hpp"

namespace gripsim::report::stats {
namespace {


// Indices sorted by score, highest first; ties in index order (only groups matter).
std::vector<std::size_t> orderDescending(const std::vector<double>& score) {
  std::vector<std::size_t> idx(score.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return score[a] > score[b]; });
  return idx;
}

// Calls f(positives, negatives) once per group of tied scores, highest score first.
template <class F>
void forEachThreshold(const std::vector<double>& score, const std::vector<int>& label, F f) {
  const auto idx = orderDescending(score);
  for (std::size_t i = 0; i < idx.size();) {
    long pos = 0, neg = 0;
    std::size_t j = i;
    for (; j < idx.size() && score[idx[j]] == score[idx[i]]; ++j) (label[idx[j]] ? pos : neg) += 1;
    f(pos, neg);
    i = j;
  }
}

}  // namespace

PairCount pairCount(const std::vector<double>& score, const std::vector<int>& label) {
  GRIPSIM_DEMAND(score.size() == label.size());
  const auto r = fractionalRanks(score);
  double rank_sum = 0;
  long n1 = 0;
  for (std::size_t i = 0; i < r.size(); ++i)
    if (label[i]) {
      rank_sum += r[i];
      ++n1;
    }
  const long n0 = static_cast<long>(r.size()) - n1;
  if (n1 == 0 || n0 == 0) return {};
  return {rank_sum - 0.5 * static_cast<double>(n1) * static_cast<double>(n1 + 1),
          static_cast<double>(n1) * static_cast<double>(n0)};
}

double PairCount::auc() const { return pairs > 0 ? wins / pairs : kNaN; }

double rocAuc(const std::vector<double>& score, const std::vector<int>& label) {
  return pairCount(score, label).auc();
}

double averagePrecision(const std::vector<double>& score, const std::vector<int>& label) {
  GRIPSIM_DEMAND(score.size() == label.size());
  const long npos = std::count_if(label.begin(), label.end(), [](int l) { return l != 0; });
  if (npos == 0) return kNaN;
  double ap = 0;
  long tp = 0, fp = 0;
  forEachThreshold(score, label, [&](long pos, long neg) {
    tp += pos;
    fp += neg;
    if (pos > 0) ap += static_cast<double>(pos) / static_cast<double>(npos) * static_cast<double>(tp) /
                       static_cast<double>(tp + fp);
  });
  return ap;
}

std::vector<RocPoint> rocCurve(const std::vector<double>& score, const std::vector<int>& label) {
  const long npos = std::count_if(label.begin(), label.end(), [](int l) { return l != 0; });
  const long nneg = static_cast<long>(label.size()) - npos;
  std::vector<RocPoint> pts{{0, 0}};
  if (npos == 0 || nneg == 0) return pts;
  long tp = 0, fp = 0;
  forEachThreshold(score, label, [&](long pos, long neg) {
    tp += pos;
    fp += neg;
    pts.push_back({static_cast<double>(fp) / static_cast<double>(nneg), static_cast<double>(tp) / static_cast<double>(npos)});
  });
  return pts;
}

std::vector<PrPoint> prCurve(const std::vector<double>& score, const std::vector<int>& label) {
  GRIPSIM_DEMAND(score.size() == label.size());
  const long npos = std::count_if(label.begin(), label.end(), [](int l) { return l != 0; });
  std::vector<PrPoint> pts;
  if (npos == 0) return pts;
  long tp = 0, fp = 0;
  forEachThreshold(score, label, [&](long pos, long neg) {
    tp += pos;
    fp += neg;
    pts.push_back({static_cast<double>(tp) / static_cast<double>(npos),
                   static_cast<double>(tp) / static_cast<double>(tp + fp)});
  });
  return pts;
}

double LogisticModel::predict(const Eigen::VectorXd& x) const {
  double eta = intercept_std;
  for (Eigen::Index j = 0; j < coef_std.size(); ++j)
    if (scale[j] > 0) eta += coef_std[j] * (x[j] - mean[j]) / scale[j];
  return 1.0 / (1.0 + std::exp(-eta));
}

Eigen::VectorXd LogisticModel::rawCoefficients() const {
  Eigen::VectorXd b = Eigen::VectorXd::Zero(coef_std.size());
  for (Eigen::Index j = 0; j < b.size(); ++j)
    if (scale[j] > 0) b[j] = coef_std[j] / scale[j];
  return b;
}

double LogisticModel::rawIntercept() const { return intercept_std - rawCoefficients().dot(mean); }

LogisticModel fitLogistic(const Eigen::MatrixXd& x, const std::vector<int>& y, double ridge) {
  const Eigen::Index n = x.rows(), d = x.cols();
  GRIPSIM_DEMAND(static_cast<std::size_t>(n) == y.size() && n > 0);
  LogisticModel m;
  m.mean = x.colwise().mean().transpose();
  m.scale.resize(d);
  Eigen::MatrixXd z(n, d + 1);
  z.col(0).setOnes();
  for (Eigen::Index j = 0; j < d; ++j) {
    const double sd = std::sqrt((x.col(j).array() - m.mean[j]).square().mean());
    m.scale[j] = sd > 1e-12 ? sd : 0.0;
    if (m.scale[j] > 0) z.col(j + 1) = ((x.col(j).array() - m.mean[j]) / sd).matrix();
    else z.col(j + 1).setZero();
  }
  Eigen::VectorXd yv(n);
  for (Eigen::Index i = 0; i < n; ++i) yv[i] = y[static_cast<std::size_t>(i)] ? 1.0 : 0.0;
  // The penalty; a tiny one on the intercept keeps a one-class sample finite.
  Eigen::VectorXd penalty = Eigen::VectorXd::Constant(d + 1, ridge);
  penalty[0] = 1e-6;
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(d + 1);
  const double ybar = std::clamp(yv.mean(), 1e-3, 1 - 1e-3);
  beta[0] = std::log(ybar / (1 - ybar));
  for (m.iterations = 1; m.iterations <= 100; ++m.iterations) {
    const Eigen::VectorXd p = ((-(z * beta)).array().exp() + 1.0).inverse().matrix();
    const Eigen::VectorXd w = (p.array() * (1 - p.array())).max(1e-12).matrix();
    const Eigen::VectorXd g = z.transpose() * (yv - p) - penalty.cwiseProduct(beta);
    Eigen::MatrixXd h = z.transpose() * w.asDiagonal() * z;
    h.diagonal() += penalty;
    Eigen::VectorXd step = h.ldlt().solve(g);
    // Damped Newton: no step longer than 5 in the standardised units.
    const double len = step.lpNorm<Eigen::Infinity>();
    if (!std::isfinite(len)) break;
    if (len > 5) step *= 5 / len;
    beta += step;
    if (len < 1e-10) {
      m.converged = true;
      break;
    }
  }
  m.intercept_std = beta[0];
  m.coef_std = beta.tail(d);
  return m;
}

double brierScore(const std::vector<double>& p, const std::vector<int>& y) {
  if (p.empty()) return kNaN;
  double s = 0;
  for (std::size_t i = 0; i < p.size(); ++i) s += (p[i] - y[i]) * (p[i] - y[i]);
  return s / static_cast<double>(p.size());
}

double logLoss(const std::vector<double>& p, const std::vector<int>& y) {
  if (p.empty()) return kNaN;
  double s = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double q = std::clamp(p[i], 1e-12, 1 - 1e-12);
    s -= y[i] ? std::log(q) : std::log(1 - q);
  }
  return s / static_cast<double>(p.size());
}

std::vector<ReliabilityBin> reliability(const std::vector<double>& p, const std::vector<int>& y, int bins) {
  GRIPSIM_DEMAND(p.size() == y.size() && bins > 0);
  const auto order = orderDescending(p);
  const std::size_t n = p.size(), nb = std::min(n, static_cast<std::size_t>(bins));
  std::vector<ReliabilityBin> out;
  std::size_t start = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    const std::size_t size = n / nb + (b < n % nb ? 1 : 0);
    ReliabilityBin bin;
    bin.n = static_cast<int>(size);
    double sum_p = 0, sum_y = 0;
    bin.p_lo = p[order[n - 1 - start]];
    bin.p_hi = p[order[n - start - size]];
    for (std::size_t i = start; i < start + size; ++i) {  // lowest probabilities first
      sum_p += p[order[n - 1 - i]];
      sum_y += y[order[n - 1 - i]];
    }
    bin.mean_predicted = sum_p / static_cast<double>(size);
    bin.observed_rate = sum_y / static_cast<double>(size);
    out.push_back(bin);
    start += size;
  }
  return out;
}

double cohenKappa(const std::vector<int>& a, const std::vector<int>& b) {
  GRIPSIM_DEMAND(a.size() == b.size());
  long both = 0, first_only = 0, second_only = 0, neither = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    ((a[i] != 0) ? (b[i] != 0 ? both : first_only) : (b[i] != 0 ? second_only : neither)) += 1;
  return gripsim::cohenKappa(both, first_only, second_only, neither);
}

BlandAltman blandAltman(const std::vector<double>& a, const std::vector<double>& b) {
  GRIPSIM_DEMAND(a.size() == b.size());
  BlandAltman ba;
  ba.n = static_cast<long>(a.size());
  if (a.empty()) return {0, kNaN, kNaN, kNaN, kNaN};
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += b[i] - a[i];
  ba.bias = sum / static_cast<double>(ba.n);
  if (ba.n < 2) return {ba.n, ba.bias, kNaN, kNaN, kNaN};
  double ss = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ss += (b[i] - a[i] - ba.bias) * (b[i] - a[i] - ba.bias);
  ba.sd = std::sqrt(ss / static_cast<double>(ba.n - 1));
  ba.lo = ba.bias - 1.96 * ba.sd;
  ba.hi = ba.bias + 1.96 * ba.sd;
  return ba;
}

Interval percentileInterval(std::vector<double> values, double level) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  if (values.empty()) return {kNaN, kNaN};
  std::sort(values.begin(), values.end());
  auto quantile = [&](double q) {
    const double pos = q * static_cast<double>(values.size() - 1);
    const auto i = static_cast<std::size_t>(std::floor(pos));
    const std::size_t j = std::min(i + 1, values.size() - 1);
    return values[i] + (pos - static_cast<double>(i)) * (values[j] - values[i]);
  };
  return {quantile(0.5 - level / 2), quantile(0.5 + level / 2)};
}

std::vector<double> bootstrapGroups(int n_groups, int replicates, std::uint64_t seed,
                                    const std::function<double(const std::vector<int>&)>& stat) {
  std::mt19937_64 gen(seed);
  std::uniform_int_distribution<int> pick(0, std::max(0, n_groups - 1));
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(std::max(0, replicates)));
  std::vector<int> drawn(static_cast<std::size_t>(std::max(0, n_groups)));
  for (int r = 0; r < replicates && n_groups > 0; ++r) {
    for (auto& g : drawn) g = pick(gen);
    out.push_back(stat(drawn));
  }
  return out;
}

}  // namespace gripsim::report::stats
