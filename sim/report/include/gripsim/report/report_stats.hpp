// Statistics of the criterion-versus-success report: rank correlation, ROC-AUC,
// average precision, logistic regression, calibration and a bootstrap over groups. Plain
// functions on vectors; every random draw comes from the caller's seed.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Dense>

namespace gripsim::report::stats {

// Ranks and Spearman's rho are the core's (gripsim/analysis.hpp: fractionalRanks,
// spearmanCorrelation), shared with the thesis's analyses.

// ROC-AUC of `score` for `label` (1 positive, 0 negative): the Mann-Whitney probability that
// a positive scores higher than a negative, ties counting one half. NaN without both classes.
double rocAuc(const std::vector<double>& score, const std::vector<int>& label);

// The Mann-Whitney count behind rocAuc: wins (a positive above a negative, ties one half) and
// pairs (positives x negatives). Counts of several groups add up to the AUC over the pairs of
// the same group only (the within-shape AUC: wins / pairs of the summed counts).
struct PairCount {
  double wins = 0, pairs = 0;
  double auc() const;  // NaN without pairs
  PairCount& operator+=(const PairCount& o) {
    wins += o.wins;
    pairs += o.pairs;
    return *this;
  }
};
PairCount pairCount(const std::vector<double>& score, const std::vector<int>& label);

// Average precision: sum over distinct score thresholds (highest first) of the recall gained
// times the precision there (tied scores enter together). NaN without positives.
double averagePrecision(const std::vector<double>& score, const std::vector<int>& label);

struct RocPoint {
  double fpr = 0, tpr = 0;
};
// The ROC curve from (0,0) to (1,1), one point per distinct score threshold.
std::vector<RocPoint> rocCurve(const std::vector<double>& score, const std::vector<int>& label);

struct PrPoint {
  double recall = 0, precision = 0;
};
// The precision-recall curve, one point per distinct score threshold, best scores first (the
// step function whose area averagePrecision is). Empty without positives.
std::vector<PrPoint> prCurve(const std::vector<double>& score, const std::vector<int>& label);

// Logistic regression P(y=1|x) = 1 / (1 + exp(-(b0 + b.x))) by iteratively reweighted least
// squares on z-scored features, with a ridge penalty (ridge/2)|b|^2 on the standardised
// coefficients (not the intercept) so that separable data still give finite weights.
struct LogisticModel {
  Eigen::VectorXd mean, scale;   // feature standardisation (scale 0: constant feature, ignored)
  double intercept_std = 0;      // on the standardised features
  Eigen::VectorXd coef_std;      // per standard deviation of each feature
  bool converged = false;
  int iterations = 0;
  double predict(const Eigen::VectorXd& x) const;
  Eigen::VectorXd rawCoefficients() const;  // per unit of each feature
  double rawIntercept() const;
};
LogisticModel fitLogistic(const Eigen::MatrixXd& x, const std::vector<int>& y, double ridge = 1.0);

// Mean squared difference between predicted probability and outcome.
double brierScore(const std::vector<double>& p, const std::vector<int>& y);
// Mean negative log-likelihood (probabilities clipped to [1e-12, 1 - 1e-12]).
double logLoss(const std::vector<double>& p, const std::vector<int>& y);

struct ReliabilityBin {
  double p_lo = 0, p_hi = 0;      // the bin's smallest and largest predicted probability
  int n = 0;
  double mean_predicted = 0, observed_rate = 0;
};
// `bins` bins of equal count (the first n % bins one larger) of the trials ordered by predicted
// probability: equal-width bins leave most of them empty when the predictions crowd together.
// Fewer bins when there are fewer trials than bins.
std::vector<ReliabilityBin> reliability(const std::vector<double>& p, const std::vector<int>& y, int bins);

// Cohen's kappa of two binary labellings of the same items (nonzero: positive), through the
// core's gripsim::cohenKappa of their 2 x 2 counts (proportion.hpp): NaN without items, or when
// both label every item alike.
double cohenKappa(const std::vector<int>& a, const std::vector<int>& b);

// Bland-Altman agreement of two measurements of the same items: the differences b - a, their
// mean (the bias), their sample standard deviation, and the 95% limits of agreement
// bias -+ 1.96 sd. NaN where undefined (no items; sd and limits with fewer than two).
struct BlandAltman {
  long n = 0;
  double bias = 0, sd = 0, lo = 0, hi = 0;
};
BlandAltman blandAltman(const std::vector<double>& a, const std::vector<double>& b);

struct Interval {
  double lo = 0, hi = 0;  // NaN when no finite replicate
};
// The central `level` percentile interval of the finite values (linear interpolation).
Interval percentileInterval(std::vector<double> values, double level = 0.95);

// Bootstrap over groups: each of `replicates` draws `n_groups` group indices uniformly with
// replacement (std::mt19937_64 seeded with `seed`) and records stat(drawn indices).
std::vector<double> bootstrapGroups(int n_groups, int replicates, std::uint64_t seed,
                                    const std::function<double(const std::vector<int>&)>& stat);

}  // namespace gripsim::report::stats
