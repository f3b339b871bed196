// The report's selection tables (each shape's tried grips ordered by a predictor, the picks'
// clean rates), the baselines, and the learned weights' tables: their selection on held-out
// shapes, calibration, reliability, the weights and the folds.
#include "report_internal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>

#include "gripsim/format.hpp"

namespace gripsim::report::detail {

std::optional<ShapeSelection> selectOnShape(const Predictor& p, const std::vector<double>& cv, const Grouping& g,
                                            int s, int top_k) {
  std::vector<int> cs;
  for (int c : g.shape_configs[static_cast<std::size_t>(s)])
    if (std::isfinite(cv[static_cast<std::size_t>(c)])) cs.push_back(c);
  if (cs.empty()) return std::nullopt;
  // Best first; ties broken by the campaign's rank, then the id (deterministic).
  std::sort(cs.begin(), cs.end(), [&](int a, int b) {
    const double sa = p.higher_better ? cv[static_cast<std::size_t>(a)] : -cv[static_cast<std::size_t>(a)];
    const double sb = p.higher_better ? cv[static_cast<std::size_t>(b)] : -cv[static_cast<std::size_t>(b)];
    if (sa != sb) return sa > sb;
    if (g.config_rank[static_cast<std::size_t>(a)] != g.config_rank[static_cast<std::size_t>(b)])
      return g.config_rank[static_cast<std::size_t>(a)] < g.config_rank[static_cast<std::size_t>(b)];
    return g.config_id[static_cast<std::size_t>(a)] < g.config_id[static_cast<std::size_t>(b)];
  });
  const std::size_t k = std::min(cs.size(), static_cast<std::size_t>(std::max(1, top_k)));
  std::vector<double> rates;
  for (int c : cs) rates.push_back(g.config_rate[static_cast<std::size_t>(c)]);
  ShapeSelection sel;
  sel.shape = s;
  sel.n_configs = static_cast<int>(cs.size());
  sel.k = static_cast<int>(k);
  sel.random_rate = mean(rates);
  sel.top1_rate = rates[0];
  sel.topk_rate = mean(std::vector<double>(rates.begin(), rates.begin() + static_cast<long>(k)));
  sel.precision_at_k = static_cast<double>(std::count_if(rates.begin(), rates.begin() + static_cast<long>(k),
                                                         [](double r) { return r >= 0.5; })) /
                       static_cast<double>(k);
  std::sort(rates.begin(), rates.end(), std::greater<>());
  sel.oracle_top1 = rates[0];
  sel.oracle_topk = mean(std::vector<double>(rates.begin(), rates.begin() + static_cast<long>(k)));
  return sel;
}

// Per shape, the top-1 and top-k grips of each baseline predictor against a random one.
std::vector<Selection> selectPerShape(const Prepared& prep, const ReportOptions& opt) {
  std::vector<Selection> out;
  for (const char* name : kBaselines) {
    const Predictor& p = prep.predictor(name);
    const auto cv = configValues(p, prep.g);
    Selection sel{name, {}};
    for (int s = 0; s < prep.shapes(); ++s)
      if (const auto picked = selectOnShape(p, cv, prep.g, s, opt.top_k)) sel.shapes.push_back(*picked);
    out.push_back(std::move(sel));
  }
  return out;
}

namespace {

constexpr const char* kSelectionNote =
    "For each shape, its tried configurations ordered by the predictor (best first): the clean rate of "
    "the best one (top1), the mean clean rate of the best k (topk), the mean over all tried "
    "configurations (what a random pick of them gets), precision at k (the share of the best k "
    "whose clean rate is at least 0.5), and the oracle ceiling: the clean rate of the shape's most "
    "successful tried grip (oracle_top1) and the mean of its k most successful (oracle_topk).";

}  // namespace

ReportTable selectionTable(const Prepared& prep, const std::vector<Selection>& selections) {
  ReportTable t{"selection", "Selection per shape", kSelectionNote,
                {"predictor", "shape", "n_configs", "k", "random_rate", "top1_rate", "topk_rate", "precision_at_k"},
                {}};
  t.page_rows = 0;
  for (const auto& sel : selections)
    for (const auto& s : sel.shapes)
      t.rows.push_back({sel.predictor, prep.g.shape_names[static_cast<std::size_t>(s.shape)], s.n_configs, s.k,
                        s.random_rate, s.top1_rate, s.topk_rate, s.precision_at_k});
  return t;
}

ReportTable selectionSummaryTable(const std::vector<Selection>& selections, const ReportOptions& opt) {
  ReportTable t{"selection_summary", "Selection, mean over shapes",
                std::string(kSelectionNote) + " Intervals: 95% percentile bootstrap over shapes (" +
                    std::to_string(opt.bootstrap) + " replicates, seed " + std::to_string(opt.seed) + ").",
                {"predictor", "n_shapes", "k", "random_rate", "top1_rate", "topk_rate", "precision_at_k", "oracle_top1",
                 "oracle_topk", "random_lo", "random_hi", "top1_lo", "top1_hi", "topk_lo", "topk_hi"},
                {}};
  for (const auto& sel : selections) {
    const auto r = sel.interval(&ShapeSelection::random_rate, opt), t1 = sel.interval(&ShapeSelection::top1_rate, opt),
               tk = sel.interval(&ShapeSelection::topk_rate, opt);
    t.rows.push_back({sel.predictor, static_cast<int>(sel.shapes.size()), opt.top_k,
                      sel.meanOverShapes(&ShapeSelection::random_rate),
                      sel.meanOverShapes(&ShapeSelection::top1_rate),
                      sel.meanOverShapes(&ShapeSelection::topk_rate),
                      sel.meanOverShapes(&ShapeSelection::precision_at_k),
                      sel.meanOverShapes(&ShapeSelection::oracle_top1),
                      sel.meanOverShapes(&ShapeSelection::oracle_topk), r.lo, r.hi, t1.lo, t1.hi, tk.lo, tk.hi});
  }
  return t;
}

SelectionTest learnedSelectionTest(const std::vector<Selection>& selections, const ReportOptions& opt) {
  const auto find = [&](const char* name) -> const Selection& {
    return *std::find_if(selections.begin(), selections.end(), [&](const Selection& s) { return s.predictor == name; });
  };
  std::map<int, const ShapeSelection*> learned_of;
  for (const auto& s : find("learned").shapes) learned_of[s.shape] = &s;
  std::vector<std::array<double, 4>> paired;  // sum top1, sum topk, learned top1, learned topk
  for (const auto& s : find("quality").shapes)
    if (const auto it = learned_of.find(s.shape); it != learned_of.end())
      paired.push_back({s.top1_rate, s.topk_rate, it->second->top1_rate, it->second->topk_rate});
  SelectionTest t;
  t.n_shapes = static_cast<int>(paired.size());
  t.k = opt.top_k;
  if (paired.empty()) return t;
  const auto meanOf = [&](const std::vector<int>& rows, std::size_t col) {
    std::vector<double> v;
    for (int r : rows) v.push_back(paired[static_cast<std::size_t>(r)][col]);
    return mean(v);
  };
  std::vector<int> all(paired.size());
  std::iota(all.begin(), all.end(), 0);
  for (std::size_t j = 0; j < 2; ++j) {
    t.sum[j] = meanOf(all, j);
    t.learned[j] = meanOf(all, j + 2);
    t.delta[j] = t.learned[j] - t.sum[j];
    const auto ci = stats::percentileInterval(stats::bootstrapGroups(
        t.n_shapes, opt.bootstrap, opt.seed,
        [&](const std::vector<int>& drawn) { return meanOf(drawn, j + 2) - meanOf(drawn, j); }));
    t.lo[j] = ci.lo;
    t.hi[j] = ci.hi;
  }
  return t;
}

ReportTable learnedSelectionTable(const SelectionTest& test, const Prepared& prep, const ReportOptions& opt) {
  ReportTable t{"learned_selection", "Learned weights against the sum as selectors, on held-out shapes",
                "Leave-one-shape-out selection over every shape: each shape's tried configurations ranked by the "
                "learned probability of a model that never saw the shape (nested leave-one-shape-out) and by the "
                "plain sum of the ten criteria; the mean over shapes of the clean rate of the top-1 pick and of the "
                "top " + std::to_string(opt.top_k) + ", and the paired difference learned - sum with its 95% "
                "percentile bootstrap interval over shapes. The page recommends the learned weights only when both "
                "intervals lie above zero. Only the tried configurations can be picked (a ranking of every "
                "configuration needs new trials: make loop).",
                {"pick", "n_shapes", "sum_rate", "learned_rate", "delta", "delta_lo", "delta_hi"},
                {}};
  if (!prep.models.fitted) {
    t.note = "No learned fit: " + prep.models.note + ".";
    return t;
  }
  for (std::size_t j = 0; j < 2; ++j)
    t.rows.push_back({j == 0 ? "top1" : "top" + std::to_string(test.k), test.n_shapes, test.sum[j], test.learned[j],
                      test.delta[j], test.lo[j], test.hi[j]});
  return t;
}

// Per shape, the sum's and the learned probability's picks against a random grip, with the mean.
ReportTable selectionShapesTable(const Prepared& prep, const std::vector<Selection>& selections,
                                 const ReportOptions& opt) {
  const std::string k = std::to_string(opt.top_k);
  ReportTable t{"selection_shapes", "Selection per shape: the sum against the learned weights",
                "Per shape, the success rate of a random tried grip (the mean over its tried configurations), of "
                "the best one by the plain sum (quality_top1) and of its best " + k + " (quality_topk), and the "
                "same for the learned probability (nested leave-one-shape-out: each shape ranked by a model that "
                "never saw it). The last row is the mean over shapes.",
                {"shape", "n_configs", "random_rate", "quality_top1", "quality_topk", "learned_top1", "learned_topk"},
                {}};
  const auto find = [&](const char* name) {
    return *std::find_if(selections.begin(), selections.end(), [&](const Selection& s) { return s.predictor == name; });
  };
  const Selection& q = find("quality");
  const Selection& l = find("learned");
  std::map<int, const ShapeSelection*> learned_of;
  for (const auto& s : l.shapes) learned_of[s.shape] = &s;
  std::array<std::vector<double>, 5> columns;
  for (const auto& s : q.shapes) {
    const auto it = learned_of.find(s.shape);
    const double l1 = it == learned_of.end() ? kNaN : it->second->top1_rate;
    const double lk = it == learned_of.end() ? kNaN : it->second->topk_rate;
    t.rows.push_back({prep.g.shape_names[static_cast<std::size_t>(s.shape)], s.n_configs, s.random_rate, s.top1_rate,
                      s.topk_rate, l1, lk});
    const std::array<double, 5> v{s.random_rate, s.top1_rate, s.topk_rate, l1, lk};
    for (std::size_t c = 0; c < v.size(); ++c)
      if (std::isfinite(v[c])) columns[c].push_back(v[c]);
  }
  t.rows.push_back({"mean over shapes", kNaN, mean(columns[0]), mean(columns[1]), mean(columns[2]), mean(columns[3]),
                    mean(columns[4])});
  return t;
}

// The merged quality against epsilon, C1 alone and C1 with C3, with paired bootstrap differences.
ReportTable baselinesTable(const Report& rep, const std::vector<Selection>& selections) {
  const PredictorStats& q = *rep.predictor("quality");
  ReportTable t{"baselines", "Baselines",
                "The thesis's merged ten-criteria quality against the Ferrari-Canny epsilon, C1 alone, C1 + C3 "
                "(the criteria of the system before the thesis), the grasp quality and the learned weights. "
                "delta = AUC(quality) - AUC(predictor), within shapes and pooled, each with a paired bootstrap "
                "interval over shapes (the same shapes drawn for both); top1_rate from the selection summary.",
                {"predictor", "n_trials", "auc_within", "auc_within_lo", "auc_within_hi", "delta_within",
                 "delta_within_lo", "delta_within_hi", "auc_pooled", "auc_pooled_lo", "auc_pooled_hi", "delta_pooled",
                 "delta_pooled_lo", "delta_pooled_hi", "top1_rate"},
                {}};
  const auto difference = [](const std::vector<double>& a, const std::vector<double>& b) {
    std::vector<double> d;
    for (std::size_t r = 0; r < a.size() && r < b.size(); ++r) d.push_back(a[r] - b[r]);
    return stats::percentileInterval(d);
  };
  for (const auto& sel : selections) {
    const PredictorStats& p = *rep.predictor(sel.predictor);
    const auto cw = difference(q.within_replicates, p.within_replicates);
    const auto cp = difference(q.auc_replicates, p.auc_replicates);
    t.rows.push_back({sel.predictor, p.n_trials, p.auc_within, p.auc_within_lo, p.auc_within_hi,
                      q.auc_within - p.auc_within, cw.lo, cw.hi, p.auc, p.auc_lo, p.auc_hi, q.auc - p.auc, cp.lo,
                      cp.hi, sel.meanOverShapes(&ShapeSelection::top1_rate)});
  }
  return t;
}

namespace {

std::string choiceText(const ModelChoice& c) {
  return std::string(transformName(c.transform)) + " at the " + fmt(100 * c.clip_level, 0) + "th percentile, penalty " +
         formatSignificant(c.penalty, 3);
}

}  // namespace

// The learned probability against the base rate, on shapes the fit never saw.
ReportTable calibrationTable(const Prepared& prep) {
  const Models& m = prep.models;
  const std::vector<int>& y = prep.y;
  const long n = static_cast<long>(prep.n());
  ReportTable t{"calibration", "Calibration of the learned probability",
                "Learned: the probability of a clean grip from the learned weights (see the learned weights table). "
                "'nested leave-one-shape-out': each shape predicted by a model fitted, and its transform and penalty "
                "chosen, on the other shapes only; 'in-sample': the final model on the trials it was fitted to "
                "(optimistic). Base rate: each shape predicted by the other shapes' success rate. The plain sum "
                "(quality) is a ranking, not a probability: only its AUC is comparable. Brier score: mean squared "
                "error of the probability; log loss: mean negative log-likelihood (lower is better for both).",
                {"model", "evaluation", "n_trials", "auc", "brier", "log_loss"},
                {}};
  std::vector<double> sum_score;
  for (std::size_t i = 0; i < prep.n(); ++i) sum_score.push_back(prep.predictor("quality").score(i));
  t.rows.push_back({"quality (sum of ten)", "no fit", n, stats::rocAuc(sum_score, y), kNaN, kNaN});
  if (!m.fitted) {
    t.note = "No learned fit: " + m.note + ". " + t.note;
    return t;
  }
  {
    std::vector<double> base_cv(prep.n());
    for (int s = 0; s < prep.shapes(); ++s) {
      long ok = 0, cnt = 0;
      for (std::size_t i = 0; i < prep.n(); ++i)
        if (prep.g.shape_of[i] != s) {
          ok += y[i];
          ++cnt;
        }
      for (int i : prep.g.shape_trials[static_cast<std::size_t>(s)])
        base_cv[static_cast<std::size_t>(i)] = static_cast<double>(ok) / static_cast<double>(cnt);
    }
    t.rows.push_back({"base rate", "leave-one-shape-out", n, kNaN, stats::brierScore(base_cv, y),
                      stats::logLoss(base_cv, y)});
    t.rows.push_back({"learned", "nested leave-one-shape-out", n, stats::rocAuc(m.learned_cv, y),
                      stats::brierScore(m.learned_cv, y), stats::logLoss(m.learned_cv, y)});
  }
  t.rows.push_back({"learned", "in-sample", n, stats::rocAuc(m.learned_p, y), stats::brierScore(m.learned_p, y),
                    stats::logLoss(m.learned_p, y)});
  return t;
}

namespace {

constexpr int kReliabilityBins = 10;

}  // namespace

ReportTable reliabilityTable(const Prepared& prep) {
  ReportTable t{"reliability", "Reliability diagram of the learned probability",
                std::to_string(kReliabilityBins) + " bins of equal count of the trials ordered by the learned "
                "probability (nested leave-one-shape-out): the range and mean of the prediction against the "
                "observed clean rate (a calibrated model lies on the diagonal).",
                {"model", "bin", "p_lo", "p_hi", "n_trials", "mean_predicted", "observed_rate"},
                {}};
  if (!prep.models.fitted) {
    t.note = "No learned fit: " + prep.models.note + ".";
    return t;
  }
  const auto bins = stats::reliability(prep.models.learned_cv, prep.y, kReliabilityBins);
  const std::string model = "learned (nested leave-one-shape-out)";
  for (std::size_t b = 0; b < bins.size(); ++b)
    t.rows.push_back({model, static_cast<int>(b + 1), bins[b].p_lo, bins[b].p_hi, bins[b].n, bins[b].mean_predicted,
                      bins[b].observed_rate});
  return t;
}

namespace {

const char* weightDirection(double per_sd) {
  return per_sd >= kWeightRounding ? "lower is better" : per_sd <= -kWeightRounding ? "WARNING: negative" : "about zero";
}

}  // namespace

// The learned weights (thesis 7.3.1): what weights.json holds.
ReportTable learnedWeightsTable(const Prepared& prep) {
  const LearnedFit& fit = prep.models.fit;
  ReportTable t{"learned_weights", "Learned weights",
                "P(clean) = 1 / (1 + exp(-(intercept - sum of weight x transformed criterion))), L2-regularised "
                "logistic regression on every used trial. Each criterion is bounded first: clip = min(x, clip_at), "
                "log1p_clip = log(1 + min(x, clip_at)), clip_at the criterion's percentile over the trials. "
                "Transform, percentile and penalty: " + choiceText(fit.choice) +
                ", chosen by the best leave-one-shape-out AUC (" + fmt(fit.choice_loso_auc) +
                ") over a grid of both transforms, the 90th and 99th percentiles and penalties 0.1 to 10000" +
                ". weight: per unit of the transformed criterion; weight_per_sd: per standard deviation (sd) of it "
                "over the trials, comparable between criteria. The thesis's plain sum is one weight per unit of "
                "every raw criterion. Every criterion is lower-is-better, so a weight should be positive; a "
                "negative one is marked (warning: the fit rewards a worse value), one within rounding of zero "
                "(|weight_per_sd| < 0.0005) is 'about zero'. " +
                "Its honest performance is the nested leave-one-shape-out row of the calibration table.",
                {"criterion", "transform", "clip_at", "sd", "weight", "weight_per_sd", "direction"},
                {}};
  if (!prep.models.fitted) {
    t.note = "No learned fit: " + prep.models.note + ".";
    return t;
  }
  for (int k = 0; k < kNumQualityCriteria; ++k) {
    const CriterionWeight& c = fit.weights.criteria[static_cast<std::size_t>(k)];
    const double per_sd = c.weight * fit.feature_sd[static_cast<std::size_t>(k)];
    t.rows.push_back({criterionName(k), transformName(c.transform), c.clip_at, fit.feature_sd[static_cast<std::size_t>(k)],
                      c.weight, per_sd, weightDirection(per_sd)});
  }
  t.rows.push_back({"intercept", "-", kNaN, kNaN, fit.weights.intercept, kNaN, "-"});
  return t;
}

// The nested validation fold by fold: what each held-out shape's prediction was chosen as.
ReportTable learnedFoldsTable(const Prepared& prep) {
  const LearnedFit& fit = prep.models.fit;
  ReportTable t{"learned_folds", "Learned weights, fold by fold",
                "Nested leave-one-shape-out: for each shape, the transform, percentile and penalty chosen by "
                "leave-one-shape-out on the other shapes, and the AUC of the resulting model on the shape itself "
                "('-': the shape's trials are all clean or all not).",
                {"shape", "transform", "clip_level", "penalty", "n_trials", "n_success", "auc"},
                {}};
  if (!prep.models.fitted) {
    t.note = "No learned fit: " + prep.models.note + ".";
    return t;
  }
  for (int s = 0; s < prep.shapes(); ++s) {
    std::vector<double> p;
    std::vector<int> l;
    for (int i : prep.g.shape_trials[static_cast<std::size_t>(s)]) {
      p.push_back(prep.models.learned_cv[static_cast<std::size_t>(i)]);
      l.push_back(prep.y[static_cast<std::size_t>(i)]);
    }
    const ModelChoice& c = fit.outer_choices[static_cast<std::size_t>(s)];
    t.rows.push_back({prep.g.shape_names[static_cast<std::size_t>(s)], transformName(c.transform), c.clip_level,
                      c.penalty, static_cast<long>(p.size()), static_cast<long>(std::count(l.begin(), l.end(), 1)),
                      stats::rocAuc(p, l)});
  }
  return t;
}

}  // namespace gripsim::report::detail
