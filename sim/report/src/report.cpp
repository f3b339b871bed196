// The criterion-versus-success report (docs/design.md §Report): tables from a campaign database.
// The question is the thesis's open one (section 7.2): do its criteria predict which grips hold?
#include "gripsim/report/report.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <optional>

#include "gripsim/analysis.hpp"
#include "gripsim/campaign/fidelity.hpp"
#include "gripsim/error.hpp"
#include "gripsim/format.hpp"
#include "gripsim/report/learned_model.hpp"
#include "gripsim/report/report_stats.hpp"
#include "gripsim/units.hpp"

namespace gripsim::report {
namespace {

using campaign::TrialRecord;

// ---- Small helpers ----

double mean(const std::vector<double>& v) {
  return v.empty() ? kNaN : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// The median of the finite values (NaN when there is none).
double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : (v[h - 1] + v[h]) / 2;
}

// A file-name-safe form of a shape's name (a built-in name, or a path as written).
std::string fileStem(const std::string& shape) {
  std::string s = shape;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  return s;
}

// A predictor of success: one value per used trial (NaN: not available for that trial).
struct Predictor {
  std::string name;
  bool higher_better = false;
  std::vector<double> value;
  double score(std::size_t i) const { return higher_better ? value[i] : -value[i]; }
};

// The used trials (not unstable, not errors) grouped by shape and configuration.
struct Grouping {
  std::vector<std::string> shape_names;
  std::vector<int> shape_of;                  // per used trial
  std::vector<int> config_of;                 // per used trial
  std::vector<std::vector<int>> shape_trials; // per shape: used-trial indices
  std::vector<std::vector<int>> shape_configs;// per shape: config indices
  std::vector<int> config_shape, config_id, config_rank;
  std::vector<std::vector<int>> config_trials;
  std::vector<double> config_rate;
};

Grouping groupTrials(const std::vector<const TrialRecord*>& used) {
  Grouping g;
  std::map<std::string, int> shape_index;
  std::map<std::pair<int, int>, int> config_index;
  for (const auto* t : used) shape_index.emplace(t->trial.key.shape, 0);
  for (auto& [name, idx] : shape_index) {
    idx = static_cast<int>(g.shape_names.size());
    g.shape_names.push_back(name);
  }
  g.shape_trials.resize(g.shape_names.size());
  g.shape_configs.resize(g.shape_names.size());
  for (std::size_t i = 0; i < used.size(); ++i) {
    const int s = shape_index.at(used[i]->trial.key.shape);
    auto [it, added] = config_index.emplace(std::make_pair(s, used[i]->trial.key.config_id), static_cast<int>(g.config_id.size()));
    if (added) {
      g.config_shape.push_back(s);
      g.config_id.push_back(used[i]->trial.key.config_id);
      g.config_rank.push_back(used[i]->trial.rank);
      g.config_trials.emplace_back();
      g.shape_configs[static_cast<std::size_t>(s)].push_back(it->second);
    }
    g.shape_of.push_back(s);
    g.config_of.push_back(it->second);
    g.shape_trials[static_cast<std::size_t>(s)].push_back(static_cast<int>(i));
    g.config_trials[static_cast<std::size_t>(it->second)].push_back(static_cast<int>(i));
  }
  for (const auto& trials : g.config_trials) {
    double s = 0;
    for (int i : trials) s += used[static_cast<std::size_t>(i)]->result.success ? 1 : 0;
    g.config_rate.push_back(s / static_cast<double>(trials.size()));
  }
  return g;
}

// A predictor's mean value per configuration (NaN when none of its trials has one).
std::vector<double> configValues(const Predictor& p, const Grouping& g) {
  std::vector<double> out;
  for (const auto& trials : g.config_trials) {
    std::vector<double> v;
    for (int i : trials)
      if (std::isfinite(p.value[static_cast<std::size_t>(i)])) v.push_back(p.value[static_cast<std::size_t>(i)]);
    out.push_back(mean(v));
  }
  return out;
}

// AUC, AP and the per-configuration Spearman of a predictor on the trials of `shapes`
// (a shape drawn twice counts twice), and its AUC under the held-or-clean label `y_held`.
struct Discrimination {
  double auc = kNaN, ap = kNaN, spearman = kNaN, auc_held = kNaN;
  long n = 0, successes = 0, held = 0;
  int configs = 0;
};
Discrimination discriminate(const Predictor& p, const std::vector<double>& config_value, const Grouping& g,
                            const std::vector<int>& y, const std::vector<int>& y_held, const std::vector<int>& shapes) {
  std::vector<double> score, cscore, crate;
  std::vector<int> label, label_held;
  for (int s : shapes) {
    for (int i : g.shape_trials[static_cast<std::size_t>(s)])
      if (std::isfinite(p.value[static_cast<std::size_t>(i)])) {
        score.push_back(p.score(static_cast<std::size_t>(i)));
        label.push_back(y[static_cast<std::size_t>(i)]);
        label_held.push_back(y_held[static_cast<std::size_t>(i)]);
      }
    for (int c : g.shape_configs[static_cast<std::size_t>(s)])
      if (std::isfinite(config_value[static_cast<std::size_t>(c)])) {
        const double v = config_value[static_cast<std::size_t>(c)];
        cscore.push_back(p.higher_better ? v : -v);
        crate.push_back(g.config_rate[static_cast<std::size_t>(c)]);
      }
  }
  Discrimination d;
  d.n = static_cast<long>(score.size());
  d.successes = std::count(label.begin(), label.end(), 1);
  d.held = std::count(label_held.begin(), label_held.end(), 1);
  d.configs = static_cast<int>(cscore.size());
  if (score.empty()) return d;
  d.auc = stats::rocAuc(score, label);
  d.auc_held = stats::rocAuc(score, label_held);
  d.ap = stats::averagePrecision(score, label);
  d.spearman = spearmanCorrelation(cscore, crate);
  return d;
}

// Per shape: the Mann-Whitney count of its trials with a value, and the Spearman of its
// configurations' values against their success rates (NaN below three configurations: two
// points give +-1 whatever they are).
struct WithinShapes {
  std::vector<stats::PairCount> pairs;
  std::vector<double> spearman;
  // Over the drawn shapes (a shape drawn twice counts twice): the pairs-weighted AUC.
  double auc(const std::vector<int>& shapes) const {
    stats::PairCount sum;
    for (int s : shapes) sum += pairs[static_cast<std::size_t>(s)];
    return sum.auc();
  }
  double meanSpearman(const std::vector<int>& shapes) const {
    std::vector<double> v;
    for (int s : shapes)
      if (std::isfinite(spearman[static_cast<std::size_t>(s)])) v.push_back(spearman[static_cast<std::size_t>(s)]);
    return mean(v);
  }
};

WithinShapes withinShapes(const Predictor& p, const std::vector<double>& config_value, const Grouping& g,
                          const std::vector<int>& y) {
  WithinShapes w;
  for (std::size_t s = 0; s < g.shape_names.size(); ++s) {
    std::vector<double> score, cscore, crate;
    std::vector<int> label;
    for (int i : g.shape_trials[s])
      if (std::isfinite(p.value[static_cast<std::size_t>(i)])) {
        score.push_back(p.score(static_cast<std::size_t>(i)));
        label.push_back(y[static_cast<std::size_t>(i)]);
      }
    for (int c : g.shape_configs[s])
      if (const double v = config_value[static_cast<std::size_t>(c)]; std::isfinite(v)) {
        cscore.push_back(p.higher_better ? v : -v);
        crate.push_back(g.config_rate[static_cast<std::size_t>(c)]);
      }
    w.pairs.push_back(stats::pairCount(score, label));
    w.spearman.push_back(cscore.size() >= 3 ? spearmanCorrelation(cscore, crate) : kNaN);
  }
  return w;
}

std::string fmt(double x, int digits = 3) { return std::isfinite(x) ? formatFixed(x, digits) : "-"; }

// Bins of a condition's values: one per distinct value when there are few, else quintiles.
std::vector<std::pair<double, double>> conditionBins(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  std::vector<double> distinct = v;
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  std::vector<std::pair<double, double>> bins;
  if (distinct.size() <= 8) {
    for (double d : distinct) bins.emplace_back(d, d);
    return bins;
  }
  double lo = v.front();
  for (int q = 1; q <= 5; ++q) {
    const double hi = v[std::min(v.size() - 1, (v.size() * static_cast<std::size_t>(q)) / 5)];
    if (q == 5 || hi > lo) bins.emplace_back(lo, q == 5 ? v.back() : hi);
    if (hi > lo) lo = hi;
  }
  return bins;
}

// The learned weights (thesis 7.3.1): fitted on every used trial, evaluated by nested
// leave-one-shape-out (learned_model.hpp).
struct Models {
  bool fitted = false;            // false below kMinLearnShapes or kMinLearnOutcome: `note` says why
  std::string note;
  LearnedFit fit;
  std::vector<double> learned_p;  // in-sample probability of the final model, per used trial (NaN unfitted)
  std::vector<double> learned_cv; // nested leave-one-shape-out probability (NaN unfitted)
};

Models fitModels(const std::vector<const TrialRecord*>& used, const Grouping& g, const std::vector<int>& y,
                 const ReportOptions& opt) {
  const std::size_t n = used.size();
  const long clean = std::accumulate(y.begin(), y.end(), 0L), other = static_cast<long>(n) - clean;
  const int shapes = static_cast<int>(g.shape_names.size());
  if (shapes < kMinLearnShapes || clean < kMinLearnOutcome || other < kMinLearnOutcome) {
    Models m;
    m.note = std::to_string(shapes) + (shapes == 1 ? " shape, " : " shapes, ") + std::to_string(clean) + " clean and " +
             std::to_string(other) + " not-clean trials; a fit needs at least " + std::to_string(kMinLearnShapes) +
             " shapes and " + std::to_string(kMinLearnOutcome) + " trials of each outcome (no weights.json)";
    m.learned_p.assign(n, kNaN);
    m.learned_cv.assign(n, kNaN);
    return m;
  }
  Eigen::MatrixXd features(static_cast<Eigen::Index>(n), kNumQualityCriteria);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < kNumQualityCriteria; ++k)
      features(static_cast<Eigen::Index>(i), k) = used[i]->trial.criteria[static_cast<std::size_t>(k)];
  LearnedModelOptions lo;
  lo.nonneg = opt.nonneg_weights;
  Models m;
  m.fitted = true;
  m.fit = fitLearnedWeights(features, y, g.shape_of, shapes, lo);
  m.learned_cv = m.fit.nested_p;
  for (const auto* t : used) m.learned_p.push_back(learnedProbability(m.fit.weights, t->trial.criteria));
  return m;
}

// Every predictor of the report, in criteria.csv's order, then c1_c3.
std::vector<Predictor> makePredictors(const std::vector<const TrialRecord*>& used,
                                      const std::vector<double>& learned_cv) {
  std::vector<Predictor> preds;
  auto add = [&](std::string name, bool higher_better, auto value_of) {
    Predictor p{std::move(name), higher_better, {}};
    for (std::size_t i = 0; i < used.size(); ++i) p.value.push_back(value_of(i));
    preds.push_back(std::move(p));
  };
  for (int k = 0; k < kNumCriteria; ++k)
    add(criterionName(k), false, [&, k](std::size_t i) { return used[i]->trial.criteria[static_cast<std::size_t>(k)]; });
  add("quality", false, [&](std::size_t i) { return used[i]->trial.quality; });
  add("grasp_quality", false, [&](std::size_t i) { return used[i]->trial.grasp_quality; });
  add("epsilon", true, [&](std::size_t i) { return used[i]->trial.epsilon.value_or(kNaN); });
  add("learned", true, [&](std::size_t i) { return learned_cv[i]; });
  // The system before the thesis ranked by C1 and C3 only.
  add("c1_c3", false, [&](std::size_t i) { return used[i]->trial.criteria[C1] + used[i]->trial.criteria[C3]; });
  return preds;
}

// What every table reads, computed once: the used trials, their grouping by shape and
// configuration, their outcomes, the fitted models and the predictors.
struct Prepared {
  std::vector<const TrialRecord*> used;  // the trials that succeeded or failed
  std::map<std::string, long> by_status;  // every stored trial
  long unstable = 0, errors = 0, successes = 0;
  Grouping g;
  std::vector<int> y;       // per used trial: 1 success, 0 failure
  std::vector<int> y_held;  // per used trial: 1 when the outcome is clean or held
  long held_or_clean = 0, resisted = 0;
  Models models;
  std::vector<Predictor> preds;
  std::size_t criteria_rows = 0;  // criteria.csv stops before c1_c3
  std::size_t n() const { return used.size(); }
  int shapes() const { return static_cast<int>(g.shape_names.size()); }
  const Predictor& predictor(const std::string& name) const {
    return *std::find_if(preds.begin(), preds.end(), [&](const Predictor& p) { return p.name == name; });
  }
};

// which: "" or the engine's name and a space, for the message of a store of several engines.
Prepared prepare(const ReportData& data, const ReportOptions& opt, const std::string& which = "") {
  Prepared p;
  // Unstable trials (and trials that threw) are neither successes nor failures: left out.
  for (const auto& t : data.trials) {
    const std::string status = campaign::storedStatus(t);
    p.by_status[status] += 1;
    if (status == "success" || status == "failure") p.used.push_back(&t);
    else if (status == "unstable") ++p.unstable;
    else ++p.errors;
  }
  if (p.used.empty())
    throw InputError(data.db_path, "no " + which + "trial succeeded or failed (" + std::to_string(p.unstable) +
                                       " unstable, " + std::to_string(p.errors) + " errors): nothing to report");
  p.g = groupTrials(p.used);
  p.y.resize(p.n());
  for (std::size_t i = 0; i < p.n(); ++i) p.y[i] = p.used[i]->result.success ? 1 : 0;
  p.successes = std::accumulate(p.y.begin(), p.y.end(), 0L);
  for (const auto* t : p.used) {
    const bool held = physics::heldOrClean(t->result.outcome);
    p.y_held.push_back(held ? 1 : 0);
    p.held_or_clean += held;
    p.resisted += held && std::isfinite(t->result.resisted_force_n) && std::isfinite(t->result.resisted_torque_nmm);
  }
  p.models = fitModels(p.used, p.g, p.y, opt);
  p.preds = makePredictors(p.used, p.models.learned_cv);
  p.criteria_rows = p.preds.size() - 1;
  return p;
}

// Raw Spearman of a predictor with the resisted force and torque over the held-or-clean
// trials of `shapes` (pooled; a shape drawn twice counts twice) where all three are finite.
struct Resistance {
  double force = kNaN, torque = kNaN;
  long n = 0;
};
Resistance resistance(const Predictor& p, const Prepared& prep, const std::vector<int>& shapes) {
  std::vector<double> value, force, torque;
  for (int s : shapes)
    for (int i : prep.g.shape_trials[static_cast<std::size_t>(s)]) {
      const auto k = static_cast<std::size_t>(i);
      const auto& r = prep.used[k]->result;
      if (prep.y_held[k] && std::isfinite(p.value[k]) && std::isfinite(r.resisted_force_n) &&
          std::isfinite(r.resisted_torque_nmm)) {
        value.push_back(p.value[k]);
        force.push_back(r.resisted_force_n);
        torque.push_back(r.resisted_torque_nmm);
      }
    }
  return {spearmanCorrelation(value, force), spearmanCorrelation(value, torque), static_cast<long>(value.size())};
}

// Why a predictor's pooled or within-shape AUC is undefined, in words ("" when both are defined).
std::string whyUndefined(const PredictorStats& ps, const Prepared& prep) {
  if (ps.n_trials == 0)
    return ps.name == "learned" ? "no learned fit: " + prep.models.note
           : ps.name == "epsilon" ? "no trial has an epsilon (not stored by this campaign)"
                                  : "no trial has a value";
  if (ps.n_success == 0) return "no AUC: none of its " + std::to_string(ps.n_trials) + " trials is clean (one outcome only)";
  if (ps.n_success == ps.n_trials)
    return "no AUC: all of its " + std::to_string(ps.n_trials) + " trials are clean (one outcome only)";
  if (ps.n_shapes_both == 0)
    return "no within-shape AUC: no shape has both clean and not-clean trials (the pooled AUC compares shapes only)";
  return "";
}

// Discrimination of one predictor over every shape, with 95% bootstrap intervals over shapes.
PredictorStats predictorStats(const Predictor& p, const Prepared& prep, const ReportOptions& opt) {
  const Grouping& g = prep.g;
  std::vector<int> all_shapes(static_cast<std::size_t>(prep.shapes()));
  std::iota(all_shapes.begin(), all_shapes.end(), 0);
  const auto cv = configValues(p, g);
  const Discrimination d = discriminate(p, cv, g, prep.y, prep.y_held, all_shapes);
  const Resistance res = resistance(p, prep, all_shapes);
  PredictorStats ps;
  ps.name = p.name;
  ps.higher_better = p.higher_better;
  ps.n_trials = d.n;
  ps.n_success = d.successes;
  ps.n_configs = d.configs;
  ps.auc = d.auc;
  ps.average_precision = d.ap;
  ps.spearman = d.spearman;
  ps.n_held = d.held;
  ps.auc_held = d.auc_held;
  ps.n_resisted = res.n;
  ps.spearman_force = res.force;
  ps.spearman_torque = res.torque;
  const WithinShapes within = withinShapes(p, cv, g, prep.y);
  ps.auc_within = within.auc(all_shapes);
  ps.spearman_within = within.meanSpearman(all_shapes);
  ps.n_shapes_both = static_cast<int>(
      std::count_if(within.pairs.begin(), within.pairs.end(), [](const stats::PairCount& c) { return c.pairs > 0; }));
  ps.n_spearman_shapes = static_cast<int>(
      std::count_if(within.spearman.begin(), within.spearman.end(), [](double r) { return std::isfinite(r); }));
  // The same seed for every predictor: the replicates draw the same shapes (paired).
  std::vector<double> aps, rhos, aucs_held, forces, torques, rhos_within;
  const auto replicate = [&](const std::vector<int>& drawn) {
    const Discrimination b = discriminate(p, cv, g, prep.y, prep.y_held, drawn);
    ps.within_replicates.push_back(within.auc(drawn));
    rhos_within.push_back(within.meanSpearman(drawn));
    aps.push_back(b.ap);
    rhos.push_back(b.spearman);
    aucs_held.push_back(b.auc_held);
    if (res.n > 0) {
      const Resistance r = resistance(p, prep, drawn);
      forces.push_back(r.force);
      torques.push_back(r.torque);
    }
    return b.auc;
  };
  ps.auc_replicates = stats::bootstrapGroups(prep.shapes(), opt.bootstrap, opt.seed, replicate);
  const auto ci_auc = stats::percentileInterval(ps.auc_replicates);
  const auto ci_ap = stats::percentileInterval(aps);
  const auto ci_rho = stats::percentileInterval(rhos);
  const auto ci_held = stats::percentileInterval(aucs_held);
  const auto ci_force = stats::percentileInterval(forces);
  const auto ci_torque = stats::percentileInterval(torques);
  ps.auc_lo = ci_auc.lo;
  ps.auc_hi = ci_auc.hi;
  ps.ap_lo = ci_ap.lo;
  ps.ap_hi = ci_ap.hi;
  ps.spearman_lo = ci_rho.lo;
  ps.spearman_hi = ci_rho.hi;
  ps.auc_held_lo = ci_held.lo;
  ps.auc_held_hi = ci_held.hi;
  ps.force_lo = ci_force.lo;
  ps.force_hi = ci_force.hi;
  ps.torque_lo = ci_torque.lo;
  ps.torque_hi = ci_torque.hi;
  const auto ci_within = stats::percentileInterval(ps.within_replicates);
  const auto ci_rho_within = stats::percentileInterval(rhos_within);
  ps.auc_within_lo = ci_within.lo;
  ps.auc_within_hi = ci_within.hi;
  ps.spearman_within_lo = ci_rho_within.lo;
  ps.spearman_within_hi = ci_rho_within.hi;
  ps.why_undefined = whyUndefined(ps, prep);
  return ps;
}

// ---- The tables, in the report's order ----

std::string signNote(const ReportOptions& opt, int shapes) {
  return "Within shapes first: a selector chooses among the grips of one object, so auc_within counts only the "
         "pairs of trials (one clean, one not) of the same shape, weighted by pairs, and spearman_within is the mean "
         "over shapes of the Spearman of each shape's configurations against their success rates (shapes with at "
         "least three configurations). The pooled figures mix how hard a shape is with how its grips rank. Lower "
         "criterion values count as better (the thesis's convention), except epsilon and the learned probability "
         "(higher is better): every AUC and Spearman is oriented so that above 0.5 (AUC) or 0 (Spearman) means "
         "better values go with success. Intervals: 95% percentile bootstrap over shapes (" +
         std::to_string(opt.bootstrap) + " replicates, seed " + std::to_string(opt.seed) + ")" +
         (shapes < kMinBootstrapShapes ? "; with " + std::to_string(shapes) + " shapes (fewer than " +
                                             std::to_string(kMinBootstrapShapes) + ") they are not meaningful"
                                       : "") +
         ".";
}

// criteria.csv: the headline discrimination of every criterion row (not c1_c3), within shapes first.
ReportTable criteriaTable(const Prepared& prep, const Report& rep, const ReportOptions& opt) {
  ReportTable t{"criteria", "Criteria against success", signNote(opt, prep.shapes()),
                {"criterion", "auc_within", "auc_within_lo", "auc_within_hi", "spearman_within", "n_shapes_both",
                 "auc_pooled", "auc_pooled_lo", "auc_pooled_hi", "average_precision_pooled", "spearman_pooled",
                 "why_undefined"},
                {}};
  for (std::size_t k = 0; k < prep.criteria_rows; ++k) {
    const auto& p = rep.predictors[k];
    t.rows.push_back({p.name, p.auc_within, p.auc_within_lo, p.auc_within_hi, p.spearman_within, p.n_shapes_both,
                      p.auc, p.auc_lo, p.auc_hi, p.average_precision, p.spearman, p.why_undefined});
  }
  return t;
}

ReportTable criteriaDetailTable(const Prepared& prep, const Report& rep, const ReportOptions& opt) {
  ReportTable t{"criteria_detail", "Criteria against success, with counts and every interval",
                signNote(opt, prep.shapes()),
                {"criterion", "better", "n_trials", "n_success", "n_configs", "n_shapes_both", "auc_within",
                 "auc_within_lo", "auc_within_hi", "n_spearman_shapes", "spearman_within", "spearman_within_lo",
                 "spearman_within_hi", "auc_pooled", "auc_pooled_lo", "auc_pooled_hi", "ap_pooled", "ap_pooled_lo",
                 "ap_pooled_hi", "spearman_pooled", "spearman_pooled_lo", "spearman_pooled_hi"},
                {}};
  t.page_rows = 0;
  for (std::size_t k = 0; k < prep.criteria_rows; ++k) {
    const auto& p = rep.predictors[k];
    t.rows.push_back({p.name, p.higher_better ? "higher" : "lower", p.n_trials, p.n_success, p.n_configs,
                      p.n_shapes_both, p.auc_within, p.auc_within_lo, p.auc_within_hi, p.n_spearman_shapes,
                      p.spearman_within, p.spearman_within_lo, p.spearman_within_hi, p.auc, p.auc_lo, p.auc_hi,
                      p.average_precision, p.ap_lo, p.ap_hi, p.spearman, p.spearman_lo, p.spearman_hi});
  }
  return t;
}

// The codes of the page, with the thesis's names (its table 4.1) and what each measures.
ReportTable criteriaLegendTable() {
  ReportTable t{"criteria_legend", "Criteria codes",
                "The twelve criteria of the thesis (chapter 4, table 4.1; S: grasps and configurations, G: grasps "
                "only, C: configurations only), every one normalised so that 0 is ideal and lower is better, and "
                "the predictors built from them.",
                {"code", "name", "measures"},
                {}};
  const std::array<std::array<const char*, 3>, 17> rows{{
      {"s1", "point arrangement", "contact triangle against an equilateral one"},
      {"s2", "triangle size", "A W / (4 area of the contact triangle)"},
      {"s3", "grasping margin", "contacts closer than lambda to their region's ends"},
      {"s4", "contact curvature", "1 - sum of the regions' curvatures (concave positive)"},
      {"g1", "force arrangement", "the angles between the ideal forces against 120 degrees"},
      {"g2", "focus centring", "force focus to the object's centroid"},
      {"c1", "force line", "deviation of the real finger forces from the normals (friction cone)"},
      {"c2", "real focus deviation", "grasp focus to the configuration's real focus"},
      {"c3", "finger extension", "unequal finger extensions"},
      {"c4", "finger spread", "spreads over 60 degrees"},
      {"c5", "real focus centring", "real focus to the object's centroid"},
      {"c6", "finger limit", "extensions beyond eta"},
      {"quality", "configuration quality", "the thesis's plain sum of the ten: C1-C6 and S1-S4"},
      {"grasp_quality", "grasp quality", "the thesis's plain sum of the six: S1-S4, G1, G2"},
      {"epsilon", "Ferrari-Canny epsilon", "largest wrench ball inside the grasp's wrench space (higher is better)"},
      {"learned", "learned weights", "logistic fit of the ten on other shapes (nested leave-one-shape-out)"},
      {"c1_c3", "force line + finger extension", "the criteria of the system before the thesis"},
  }};
  for (const auto& r : rows) t.rows.push_back({r[0], r[1], r[2]});
  return t;
}

// Every trial by its graded outcome, with the measures that grade it.
ReportTable outcomesTable(const ReportData& data) {
  ReportTable t{"outcomes", "Trial outcomes",
                "Every stored trial by its graded outcome: clean (held to the end within the campaign's tilt, "
                "in-hand shift and shove limits, every planned finger on the object; the success of every other "
                "table), held (lifted and still in the hand at the end, but not clean), dropped, unstable, and "
                "error (the trial threw). n_jam: trials with a finger's peak pad force above three times its "
                "torque-lever estimate. Medians over the clean and over the held trials: tilt out of the grasp "
                "plane at the end, in-hand shift from closing to the end, shove during approach and closing, and "
                "the in-plane force and torque resisted (where the disturbance phase ran).",
                {"outcome", "n_trials", "share", "n_jam", "median_tilt_deg", "median_in_hand_shift_mm",
                 "median_shove_mm", "median_resisted_force_n", "median_resisted_torque_nmm"},
                {}};
  const auto outcomeOf = [](const TrialRecord& r) {
    return r.error.empty() ? std::string(physics::outcomeName(r.result.outcome)) : campaign::storedStatus(r);
  };
  const double total = static_cast<double>(data.trials.size());
  long all_jam = 0;
  for (const std::string name : {"clean", "held", "dropped", "unstable", "error"}) {
    long cnt = 0, jam = 0;
    std::vector<double> tilt, shift, shove, force, torque;
    for (const auto& r : data.trials) {
      if (outcomeOf(r) != name) continue;
      ++cnt;
      jam += r.result.jam;
      tilt.push_back(r.result.rotation_out_of_plane_deg);
      shift.push_back(r.result.in_hand_shift_mm);
      shove.push_back(r.result.shove_mm);
      force.push_back(r.result.resisted_force_n);
      torque.push_back(r.result.resisted_torque_nmm);
    }
    all_jam += jam;
    // A dropped or unstable trial's tilt and shift describe its fall, not a grip.
    const bool graded = name == "clean" || name == "held";
    t.rows.push_back({name, cnt, static_cast<double>(cnt) / total, jam, graded ? median(tilt) : kNaN,
                      graded ? median(shift) : kNaN, graded ? median(shove) : kNaN, graded ? median(force) : kNaN,
                      graded ? median(torque) : kNaN});
  }
  t.rows.push_back({"all", static_cast<long>(data.trials.size()), 1.0, all_jam, kNaN, kNaN, kNaN, kNaN, kNaN});
  return t;
}

// Every predictor's AUC under the stored success (clean) and under held-or-clean.
ReportTable labelsTable(const Report& rep, const ReportOptions& opt) {
  ReportTable t{"labels", "Criteria against the clean and the held-or-clean label",
                "ROC-AUC of every predictor for two labels of the same trials: clean (the stored success, the label "
                "of every other table) and held-or-clean (the outcome is clean or held: the object was still in the "
                "hand at the end, however tilted or shifted). Oriented as the criteria table (lower criterion "
                "values count as better; epsilon and learned higher): AUC > 0.5 means better values go with the "
                "label. learned is the leave-one-shape-out probability fitted to the clean label. Intervals: 95% "
                "percentile bootstrap over shapes (" +
                    std::to_string(opt.bootstrap) + " replicates, seed " + std::to_string(opt.seed) +
                    "), the same draws for both labels.",
                {"predictor", "better", "n_trials", "n_clean", "n_held_or_clean", "auc_clean", "clean_lo",
                 "clean_hi", "auc_held_or_clean", "held_or_clean_lo", "held_or_clean_hi"},
                {}};
  for (const auto& p : rep.predictors)
    t.rows.push_back({p.name, p.higher_better ? "higher" : "lower", p.n_trials, p.n_success, p.n_held, p.auc,
                      p.auc_lo, p.auc_hi, p.auc_held, p.auc_held_lo, p.auc_held_hi});
  return t;
}

// The in-plane resistance (the disturbance phase) against every predictor.
ReportTable resistanceTable(const Report& rep, const ReportOptions& opt) {
  ReportTable t{"resistance", "In-plane resistance against the criteria", "",
                {"predictor", "better", "n", "spearman_force", "force_lo", "force_hi", "spearman_torque", "torque_lo",
                 "torque_hi"},
                {}};
  if (rep.resisted == 0) {
    const std::string why = rep.held_or_clean == 0
                                ? "no trial was clean or held (the disturbance phase loads held grips only)."
                                : "the disturbance phase was off (physics: disturbance: false) for its " +
                                      std::to_string(rep.held_or_clean) + " clean or held trials.";
    t.note = "No trial in this database has a resisted force or torque, so there is nothing to correlate: " + why;
    return t;
  }
  t.note = "Mind the sign: these are Spearman correlations of each predictor's raw value, not oriented as in the "
           "criteria table. The criteria, both qualities and c1_c3 are lower-is-better, so one that predicts "
           "resistance has a NEGATIVE Spearman; epsilon and learned are higher-is-better, so for them a positive "
           "Spearman is predictive. Correlated with the largest in-plane force at the centre of mass "
           "(resisted_force_n, N, the weakest of 8 directions) and torque about the vertical axis "
           "(resisted_torque_nmm, N mm, the weaker sense) that the grip resisted, over the " +
           std::to_string(rep.resisted) +
           " clean or held trials that have both; '-': the predictor is constant over them. A grip that resisted a "
           "whole ramp is stored at the ramp's cap (ties at the top). Intervals: 95% percentile bootstrap over "
           "shapes (shapes drawn with replacement, their trials pooled; " +
           std::to_string(opt.bootstrap) + " replicates, seed " + std::to_string(opt.seed) + ").";
  for (const auto& p : rep.predictors)
    t.rows.push_back({p.name, p.higher_better ? "higher" : "lower", p.n_resisted, p.spearman_force, p.force_lo,
                      p.force_hi, p.spearman_torque, p.torque_lo, p.torque_hi});
  return t;
}

// The grip's wrench space at the end of the hold (TrialResult::wrench_force_n ...), the grip's
// strength from its simulated contacts: its measures against every predictor.
struct WrenchMeasure {
  const char* name;     // the stored column
  const char* column;   // the table's column prefix
  double (*of)(const TrialRecord&);
};
const std::array<WrenchMeasure, 3> kWrenchMeasures{{
    {"wrench_force_n", "force", [](const TrialRecord& r) { return r.result.wrench_force_n; }},
    {"wrench_torque_nmm", "torque", [](const TrialRecord& r) { return r.result.wrench_torque_nmm; }},
    {"wrench_force_ratio", "ratio", [](const TrialRecord& r) { return r.result.wrench_force_ratio; }},
}};
// A shape's Spearman needs this many of its clean or held trials with both values.
constexpr std::size_t kMinWrenchTrials = 5;

// Per shape, the Spearman of a predictor (oriented: better values first, so positive means
// better grips are stronger) with a wrench measure over the shape's clean or held trials that
// have both (NaN below kMinWrenchTrials, or where either is constant); and the pooled one.
struct WrenchSpearman {
  std::vector<double> per_shape;
  std::vector<long> per_shape_n;
  double pooled = kNaN;
  long n = 0;
  double mean(const std::vector<int>& shapes) const {
    std::vector<double> v;
    for (int s : shapes)
      if (std::isfinite(per_shape[static_cast<std::size_t>(s)])) v.push_back(per_shape[static_cast<std::size_t>(s)]);
    return report::mean(v);
  }
};
WrenchSpearman wrenchSpearman(const Predictor& p, const Prepared& prep, const WrenchMeasure& m) {
  WrenchSpearman w;
  std::vector<double> all_x, all_y;
  for (std::size_t s = 0; s < prep.g.shape_names.size(); ++s) {
    std::vector<double> x, y;
    for (int i : prep.g.shape_trials[s]) {
      const auto k = static_cast<std::size_t>(i);
      const double v = p.value[k], measure = m.of(*prep.used[k]);
      if (!prep.y_held[k] || !std::isfinite(v) || !std::isfinite(measure)) continue;
      x.push_back(p.score(k));
      y.push_back(measure);
    }
    all_x.insert(all_x.end(), x.begin(), x.end());
    all_y.insert(all_y.end(), y.begin(), y.end());
    w.per_shape.push_back(x.size() >= kMinWrenchTrials ? spearmanCorrelation(x, y) : kNaN);
    w.per_shape_n.push_back(static_cast<long>(x.size()));
  }
  w.pooled = spearmanCorrelation(all_x, all_y);
  w.n = static_cast<long>(all_x.size());
  return w;
}

// Every predictor against the wrench space's measures, within shapes first.
ReportTable wrenchTable(const Prepared& prep, const ReportOptions& opt) {
  ReportTable t{"wrench", "The grip's wrench space against the criteria, within shapes", "",
                {"predictor", "better", "n_trials", "n_shapes"}, {}};
  for (const auto& m : kWrenchMeasures)
    for (const char* suffix : {"_within", "_within_lo", "_within_hi", "_pooled"})
      t.columns.push_back(std::string(m.column) + suffix);
  std::vector<int> all_shapes(static_cast<std::size_t>(prep.shapes()));
  std::iota(all_shapes.begin(), all_shapes.end(), 0);
  long with_figure = 0;
  for (std::size_t k = 0; k < prep.n(); ++k)
    with_figure += prep.y_held[k] && std::isfinite(prep.used[k]->result.wrench_force_n);
  t.note = "Does a better grip by the criteria have a stronger wrench space? The wrench space is the largest "
           "in-plane load the grip balances at the end of the hold, an LP over its simulated contacts "
           "(wrench_force_n, N: the weakest of 16 directions at the centre of mass; wrench_torque_nmm, N mm: the "
           "weaker sense about the palm's normal; wrench_force_ratio: the force over mu times the grip force). "
           "Spearman of each predictor with each measure over the clean or held trials of one shape where the LP "
           "has a figure (" + std::to_string(with_figure) + " of the " + std::to_string(prep.held_or_clean) +
           " clean or held trials), averaged over the shapes with at least " + std::to_string(kMinWrenchTrials) +
           " such trials (n_shapes, for the force); the pooled figure, over every shape's trials at once, mixes "
           "how strong a shape's grips are with how they rank. Oriented as the criteria table: positive means "
           "better values (lower criteria and qualities, higher epsilon and learned probability) go with a "
           "stronger grip. A shape's trials span the campaign's friction and weight, which move the force and "
           "torque for every grip alike; the ratio divides friction out. The figures are those the campaign "
           "stored, from the LP of the gripsim that ran it: the report recomputes nothing. Intervals: 95% percentile bootstrap over "
           "shapes (" + std::to_string(opt.bootstrap) + " replicates, seed " + std::to_string(opt.seed) + ").";
  if (with_figure == 0) {
    t.note += " No clean or held trial of this database has a wrench figure: nothing to correlate.";
    return t;
  }
  for (std::size_t pi = 0; pi < prep.criteria_rows; ++pi) {
    const Predictor& p = prep.preds[pi];
    std::vector<ReportCell> row{p.name, p.higher_better ? "higher" : "lower"};
    std::vector<ReportCell> cells;
    long n = 0;
    int shapes = 0;
    for (std::size_t mi = 0; mi < kWrenchMeasures.size(); ++mi) {
      const WrenchSpearman w = wrenchSpearman(p, prep, kWrenchMeasures[mi]);
      const auto ci = stats::percentileInterval(stats::bootstrapGroups(
          prep.shapes(), opt.bootstrap, opt.seed, [&](const std::vector<int>& drawn) { return w.mean(drawn); }));
      if (mi == 0) {
        n = w.n;
        shapes = static_cast<int>(std::count_if(w.per_shape.begin(), w.per_shape.end(),
                                                [](double r) { return std::isfinite(r); }));
      }
      for (double v : {w.mean(all_shapes), ci.lo, ci.hi, w.pooled}) cells.emplace_back(v);
    }
    row.emplace_back(n);
    row.emplace_back(shapes);
    row.insert(row.end(), cells.begin(), cells.end());
    t.rows.push_back(std::move(row));
  }
  return t;
}

// The predictors of the baselines, selection and ROC tables, in their rows' order.
constexpr std::array<const char*, 6> kBaselines{"quality", "epsilon", "c1", "c1_c3", "grasp_quality", "learned"};

// Selection on one shape: its configurations ordered by a predictor, best first.
struct ShapeSelection {
  int shape = 0, n_configs = 0, k = 0;
  double random_rate = 0, top1_rate = 0, topk_rate = 0, precision_at_k = 0;
  double oracle_top1 = 0, oracle_topk = 0;  // the best tried grip and the best k: the ceiling
};
struct Selection {
  std::string predictor;
  std::vector<ShapeSelection> shapes;  // the shapes on which the predictor has a value
  double meanOverShapes(double ShapeSelection::*rate) const {
    std::vector<double> v;
    for (const auto& s : shapes) v.push_back(s.*rate);
    return mean(v);
  }
  // The 95% bootstrap interval of that mean, over the shapes of the selection.
  stats::Interval interval(double ShapeSelection::*rate, const ReportOptions& opt) const {
    return stats::percentileInterval(stats::bootstrapGroups(
        static_cast<int>(shapes.size()), opt.bootstrap, opt.seed, [&](const std::vector<int>& drawn) {
          std::vector<double> v;
          for (int i : drawn) v.push_back(shapes[static_cast<std::size_t>(i)].*rate);
          return mean(v);
        }));
  }
};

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

constexpr const char* kSelectionNote =
    "For each shape, its tried configurations ordered by the predictor (best first): the clean rate of "
    "the best one (top1), the mean clean rate of the best k (topk), the mean over all tried "
    "configurations (what a random pick of them gets), precision at k (the share of the best k "
    "whose clean rate is at least 0.5), and the oracle ceiling: the clean rate of the shape's most "
    "successful tried grip (oracle_top1) and the mean of its k most successful (oracle_topk).";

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

// A difference of means of rates closer to zero than this is rounding (two equal picks give
// 2e-16), not a sign.
constexpr double kRoundingTie = 1e-9;

// The learned weights against the plain sum as selectors, on shapes their fit never saw: per shape
// its tried grips ranked by the nested leave-one-shape-out probability and by the sum, the paired
// difference of the picks' clean rates (learned minus sum), its mean over shapes and interval.
struct SelectionTest {
  int n_shapes = 0, k = 0;
  std::array<double, 2> sum{kNaN, kNaN}, learned{kNaN, kNaN};  // [0] top-1, [1] top-k
  std::array<double, 2> delta{kNaN, kNaN}, lo{kNaN, kNaN}, hi{kNaN, kNaN};
  // The page recommends the learned weights only when both intervals are above zero.
  bool recommend() const { return lo[0] > kRoundingTie && lo[1] > kRoundingTie; }
};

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

std::string choiceText(const ModelChoice& c) {
  return std::string(transformName(c.transform)) + " at the " + fmt(100 * c.clip_level, 0) + "th percentile, penalty " +
         formatSignificant(c.penalty, 3);
}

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

constexpr int kReliabilityBins = 10;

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

// A learned weight per sd of its criterion below this prints as 0.000: no sign to warn about.
constexpr double kWeightRounding = 5e-4;
const char* weightDirection(double per_sd) {
  return per_sd >= kWeightRounding ? "lower is better" : per_sd <= -kWeightRounding ? "WARNING: negative" : "about zero";
}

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

// Per used trial, the quartile of its configuration's quality rank within its shape (0: the
// shape's best quarter by the sum): quartiles pooled over shapes would sort shapes, not grips.
std::vector<int> withinShapeQuartiles(const Prepared& prep) {
  const Grouping& g = prep.g;
  const auto cq = configValues(prep.predictor("quality"), g);
  std::vector<int> config_quartile(g.config_id.size(), 0);
  for (const auto& configs : g.shape_configs) {
    std::vector<int> order = configs;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return cq[static_cast<std::size_t>(a)] < cq[static_cast<std::size_t>(b)];
    });
    for (std::size_t r = 0; r < order.size(); ++r)
      config_quartile[static_cast<std::size_t>(order[r])] = static_cast<int>(4 * r / order.size());
  }
  std::vector<int> out;
  for (int c : g.config_of) out.push_back(config_quartile[static_cast<std::size_t>(c)]);
  return out;
}

// Success rate against friction, weight and positioning error, per within-shape quality quartile (thesis 5.4).
ReportTable conditionsTable(const Prepared& prep, const ReportOptions& opt) {
  const std::vector<int> quartile = withinShapeQuartiles(prep);
  ReportTable t{"conditions", "Conditions",
                "Clean rate against friction coefficient, weight index and palm positioning error, per quartile of "
                "the configurations' quality rank within their shape (quartile 1: each shape's best quarter of "
                "tried grips by the sum). The thesis (5.4) expects better quality to hold up under worse "
                "conditions. Intervals: 95% percentile bootstrap over shapes (" +
                    std::to_string(opt.bootstrap) + " replicates, seed " + std::to_string(opt.seed) + ").",
                {"condition", "value_lo", "value_hi", "quality_quartile", "n_shapes", "n_trials", "n_success",
                 "success_rate", "rate_lo", "rate_hi"},
                {}};
  using Conditions = physics::TrialConditions;
  const std::pair<const char*, double Conditions::*> conds[] = {
      {"mu", &Conditions::mu}, {"weight", &Conditions::weight}, {"pos_error_mm", &Conditions::pos_error_mm}};
  for (const auto& [cname, member] : conds) {
    std::vector<double> vals;
    for (const auto* tr : prep.used) vals.push_back(tr->trial.conditions.*member);
    const auto bins = conditionBins(vals);
    for (std::size_t b = 0; b < bins.size(); ++b)
      for (int q = 0; q < 4; ++q) {
        std::vector<std::pair<long, long>> per_shape(static_cast<std::size_t>(prep.shapes()));  // clean, trials
        for (std::size_t i = 0; i < prep.n(); ++i) {
          const double v = prep.used[i]->trial.conditions.*member;
          const bool in = v >= bins[b].first && (v <= bins[b].second) && (b == 0 || v > bins[b - 1].second);
          if (in && quartile[i] == q) {
            auto& [ok, cnt] = per_shape[static_cast<std::size_t>(prep.g.shape_of[i])];
            ++cnt;
            ok += prep.y[i];
          }
        }
        const auto rateOf = [&](const std::vector<int>& shapes) {
          long ok = 0, cnt = 0;
          for (int s : shapes) {
            ok += per_shape[static_cast<std::size_t>(s)].first;
            cnt += per_shape[static_cast<std::size_t>(s)].second;
          }
          return cnt ? static_cast<double>(ok) / static_cast<double>(cnt) : kNaN;
        };
        std::vector<int> all(per_shape.size());
        std::iota(all.begin(), all.end(), 0);
        long ok = 0, cnt = 0;
        int shapes = 0;
        for (const auto& [o, c] : per_shape) {
          ok += o;
          cnt += c;
          shapes += c > 0;
        }
        if (cnt == 0) continue;
        const auto ci = stats::percentileInterval(stats::bootstrapGroups(prep.shapes(), opt.bootstrap, opt.seed, rateOf));
        t.rows.push_back({cname, bins[b].first, bins[b].second, q + 1, shapes, cnt, ok, rateOf(all), ci.lo, ci.hi});
      }
  }
  return t;
}

// The thesis's experimental measures (7.3.1) against each criterion.
ReportTable measuresTable(const Prepared& prep) {
  ReportTable t{"measures", "Measures against criteria",
                "Spearman correlation of each criterion's raw value (not oriented) with each measure of thesis "
                "7.3.1, over all used trials and over the trials that held; trials without the measure are left "
                "out. Slide and force: mean over the three fingers.",
                {"criterion", "measure", "trials", "n_trials", "spearman"},
                {}};
  t.page_rows = 0;
  auto mean3 = [](const std::array<double, 3>& a) { return (a[0] + a[1] + a[2]) / 3.0; };
  const std::vector<std::pair<std::string, std::function<double(const TrialRecord&)>>> measures{
      {"com_displacement_grasp_mm", [](const TrialRecord& t) { return t.result.com_displacement_grasp_mm; }},
      {"com_displacement_transport_mm", [](const TrialRecord& t) { return t.result.com_displacement_transport_mm; }},
      {"rotation_out_of_plane_deg", [](const TrialRecord& t) { return t.result.rotation_out_of_plane_deg; }},
      {"finger_slide_mean_mm", [&](const TrialRecord& t) { return mean3(t.result.finger_slide_mm); }},
      {"contact_force_mean_n", [&](const TrialRecord& t) { return mean3(t.result.contact_force_n); }}};
  for (std::size_t k = 0; k + 1 < prep.criteria_rows; ++k) {  // every criterion row but "learned"
    const Predictor& p = prep.preds[k];
    for (const auto& [mname, measure] : measures)
      for (const bool held_only : {false, true}) {
        std::vector<double> a, b;
        for (std::size_t i = 0; i < prep.n(); ++i) {
          if (held_only && !prep.y[i]) continue;
          const double m = measure(*prep.used[i]);
          if (std::isfinite(m) && std::isfinite(p.value[i])) {
            a.push_back(p.value[i]);
            b.push_back(m);
          }
        }
        t.rows.push_back({p.name, mname, held_only ? "held" : "all", static_cast<long>(a.size()),
                          spearmanCorrelation(a, b)});
      }
  }
  return t;
}

// ROC curves, per-configuration rates, shapes and statuses: for the plots and readers.
ReportTable rocTable(const Prepared& prep) {
  ReportTable t{"roc", "ROC curves", "One point per distinct threshold, best values first.",
                {"predictor", "fpr", "tpr"}, {}};
  t.page_rows = 0;
  for (const char* name : kBaselines) {
    const Predictor& p = prep.predictor(name);
    std::vector<double> s;
    std::vector<int> l;
    for (std::size_t i = 0; i < prep.n(); ++i)
      if (std::isfinite(p.value[i])) {
        s.push_back(p.score(i));
        l.push_back(prep.y[i]);
      }
    for (const auto& pt : stats::rocCurve(s, l)) t.rows.push_back({name, pt.fpr, pt.tpr});
  }
  return t;
}

// Each trial's score as its percentile among its shape's trials with a value: pooled over shapes,
// these rank a shape's grips against each other only (the within-shape curves).
std::vector<double> withinShapePercentiles(const Predictor& p, const Grouping& g) {
  std::vector<double> out(p.value.size(), kNaN);
  for (const auto& trials : g.shape_trials) {
    std::vector<int> idx;
    std::vector<double> score;
    for (int i : trials)
      if (std::isfinite(p.value[static_cast<std::size_t>(i)])) {
        idx.push_back(i);
        score.push_back(p.score(static_cast<std::size_t>(i)));
      }
    const auto r = fractionalRanks(score);
    for (std::size_t k = 0; k < idx.size(); ++k)
      out[static_cast<std::size_t>(idx[k])] = r[k] / static_cast<double>(idx.size());
  }
  return out;
}

// Precision-recall curves of the baselines, pooled and within shapes (percentile scores).
ReportTable prTable(const Prepared& prep) {
  ReportTable t{"pr", "Precision-recall curves",
                "One point per distinct threshold, best values first; 'pooled': the predictor's own values over "
                "every shape; 'within shapes': each trial scored by its predictor's percentile among its shape's "
                "trials. average_precision: the area under that curve (the base rate is the clean share).",
                {"predictor", "curve", "average_precision", "recall", "precision"},
                {}};
  t.page_rows = 0;
  for (const char* name : kBaselines) {
    const Predictor& p = prep.predictor(name);
    const std::vector<double> within = withinShapePercentiles(p, prep.g);
    for (const bool pooled : {true, false}) {
      std::vector<double> s;
      std::vector<int> l;
      for (std::size_t i = 0; i < prep.n(); ++i)
        if (std::isfinite(p.value[i])) {
          s.push_back(pooled ? p.score(i) : within[i]);
          l.push_back(prep.y[i]);
        }
      const double ap = stats::averagePrecision(s, l);
      for (const auto& pt : stats::prCurve(s, l))
        t.rows.push_back({name, pooled ? "pooled" : "within shapes", ap, pt.recall, pt.precision});
    }
  }
  return t;
}

ReportTable configurationsTable(const Prepared& prep) {
  const Grouping& g = prep.g;
  ReportTable t{"configurations", "Configurations",
                "Every tried configuration: its success rate over its used trials and its predictor values "
                "(learned: the leave-one-shape-out probability).",
                {"shape", "config_id", "rank", "two_finger", "n_trials", "n_success", "success_rate", "quality",
                 "grasp_quality", "epsilon", "learned"},
                {}};
  t.page_rows = 0;
  const auto cq = configValues(prep.predictor("quality"), g), cg = configValues(prep.predictor("grasp_quality"), g),
             ce = configValues(prep.predictor("epsilon"), g), cl = configValues(prep.predictor("learned"), g);
  for (std::size_t c = 0; c < g.config_id.size(); ++c) {
    const auto& trials = g.config_trials[c];
    long ok = 0;
    for (int i : trials) ok += prep.y[static_cast<std::size_t>(i)];
    t.rows.push_back({g.shape_names[static_cast<std::size_t>(g.config_shape[c])], g.config_id[c], g.config_rank[c],
                      prep.used[static_cast<std::size_t>(trials[0])]->trial.two_finger ? 1 : 0,
                      static_cast<long>(trials.size()), ok, g.config_rate[c], cq[c], cg[c], ce[c], cl[c]});
  }
  return t;
}

// The predictors of the per-shape table and the forest plot.
constexpr std::array<const char*, 4> kShapePredictors{"quality", "grasp_quality", "epsilon", "learned"};

// A shape's within-shape AUC of a predictor with a 95% bootstrap interval over its configurations
// (the trials of one configuration share its predictor value and go together).
stats::Interval shapeAucInterval(const std::vector<double>& config_value, const Predictor& p, const Prepared& prep,
                                 int s, const ReportOptions& opt) {
  struct Config {
    double score;
    long pos, neg;
  };
  std::vector<Config> cs;
  for (int c : prep.g.shape_configs[static_cast<std::size_t>(s)]) {
    const double v = config_value[static_cast<std::size_t>(c)];
    if (!std::isfinite(v)) continue;
    long pos = 0;
    for (int i : prep.g.config_trials[static_cast<std::size_t>(c)]) pos += prep.y[static_cast<std::size_t>(i)];
    cs.push_back({p.higher_better ? v : -v, pos,
                  static_cast<long>(prep.g.config_trials[static_cast<std::size_t>(c)].size()) - pos});
  }
  return stats::percentileInterval(
      stats::bootstrapGroups(static_cast<int>(cs.size()), opt.bootstrap, opt.seed, [&](const std::vector<int>& drawn) {
        stats::PairCount n;
        for (int a : drawn)
          for (int b : drawn) {
            const Config &x = cs[static_cast<std::size_t>(a)], &y = cs[static_cast<std::size_t>(b)];
            const double pairs = static_cast<double>(x.pos) * static_cast<double>(y.neg);
            n.pairs += pairs;
            n.wins += pairs * (x.score > y.score ? 1 : x.score == y.score ? 0.5 : 0);
          }
        return n.auc();
      }));
}

// Per shape: its trials, clean rate, whether it has both outcomes, and the main predictors'
// within-shape AUC with intervals (the per-shape evidence behind auc_within, and the forest plot).
ReportTable shapesTable(const Prepared& prep, const ReportData& data, const ReportOptions& opt) {
  const Grouping& g = prep.g;
  ReportTable t{"shapes", "Per shape",
                "One row per shape: its tried configurations and used trials (unstable and failed-to-run trials "
                "counted apart), its clean rate, whether its trials have both outcomes (a shape whose trials are "
                "all clean or none clean has no within-shape AUC and adds only to the pooled one), and each main "
                "predictor's AUC over the pairs of its own trials, with a 95% percentile bootstrap interval over "
                "the shape's configurations (" + std::to_string(opt.bootstrap) + " replicates; the trials of one "
                "configuration share its predictor value). Oriented as the criteria table: above 0.5 the "
                "predictor ranks the shape's holding grips first.",
                {"shape", "n_configs", "n_trials", "n_success", "success_rate", "outcomes", "n_unstable", "n_error"},
                {}};
  for (const char* name : kShapePredictors)
    for (const char* suffix : {"", "_lo", "_hi"}) t.columns.push_back(std::string("auc_") + name + suffix);
  std::map<std::string, std::pair<long, long>> left_out;
  for (const auto& tr : data.trials) {
    const std::string status = campaign::storedStatus(tr);
    if (status == "unstable") left_out[tr.trial.key.shape].first += 1;
    else if (status != "success" && status != "failure") left_out[tr.trial.key.shape].second += 1;
  }
  std::vector<WithinShapes> within;
  std::vector<std::vector<double>> config_values;
  for (const char* name : kShapePredictors) {
    config_values.push_back(configValues(prep.predictor(name), g));
    within.push_back(withinShapes(prep.predictor(name), config_values.back(), g, prep.y));
  }
  for (int s = 0; s < prep.shapes(); ++s) {
    long ok = 0;
    for (int i : g.shape_trials[static_cast<std::size_t>(s)]) ok += prep.y[static_cast<std::size_t>(i)];
    const long cnt = static_cast<long>(g.shape_trials[static_cast<std::size_t>(s)].size());
    const auto& lo = left_out[g.shape_names[static_cast<std::size_t>(s)]];
    std::vector<ReportCell> row{g.shape_names[static_cast<std::size_t>(s)],
                                static_cast<int>(g.shape_configs[static_cast<std::size_t>(s)].size()), cnt, ok,
                                static_cast<double>(ok) / static_cast<double>(cnt),
                                ok == 0 ? "none clean" : ok == cnt ? "all clean" : "both", lo.first, lo.second};
    for (std::size_t k = 0; k < kShapePredictors.size(); ++k) {
      const double auc = within[k].pairs[static_cast<std::size_t>(s)].auc();
      const auto ci = std::isfinite(auc) ? shapeAucInterval(config_values[k], prep.predictor(kShapePredictors[k]),
                                                            prep, s, opt)
                                         : stats::Interval{kNaN, kNaN};
      row.insert(row.end(), {auc, ci.lo, ci.hi});
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

// Per shape, its rank-1 tried grip by the sum beside its most successful tried grip (one row
// when they are the same), each with one of its trials to render: the first in key order whose
// label is the configuration's majority (clean when at least half its trials are).
ReportTable galleryTable(const Prepared& prep, std::vector<GalleryGrip>* gallery) {
  const Grouping& g = prep.g;
  ReportTable t{"gallery", "Gallery: the rank-1 grip against the most successful tried grip",
                "Per shape: its best tried configuration by the plain sum (rank 1 of those tried) and its most "
                "successful tried configuration, with their clean rates over their trials. drawing: the 2D grip "
                "figure (gripsim draw --config); snapshot: the end of the listed trial seen from the side, so "
                "that a dropped object shows below the lifted height (gripsim snapshot --camera side). "
                "tools/gallery.py DB DIR renders both into this folder and rewrites the pages with them.",
                {"shape", "pick", "config_id", "rank", "quality", "n_trials", "n_clean", "clean_rate",
                 "condition_index", "repeat_index", "mu", "weight", "pos_error_mm", "yaw_error_deg", "seed",
                 "outcome", "engine", "drawing", "snapshot"},
                {}};
  t.page_rows = 0;  // the section below shows the pictures
  const auto cq = configValues(prep.predictor("quality"), g);
  for (int s = 0; s < prep.shapes(); ++s) {
    const auto& cs = g.shape_configs[static_cast<std::size_t>(s)];
    const auto better_rank = [&](int a, int b) {
      return g.config_rank[static_cast<std::size_t>(a)] < g.config_rank[static_cast<std::size_t>(b)];
    };
    const int first = *std::min_element(cs.begin(), cs.end(), [&](int a, int b) {
      const double qa = cq[static_cast<std::size_t>(a)], qb = cq[static_cast<std::size_t>(b)];
      return qa != qb ? qa < qb : better_rank(a, b);
    });
    const int best = *std::min_element(cs.begin(), cs.end(), [&](int a, int b) {
      const double ra = g.config_rate[static_cast<std::size_t>(a)], rb = g.config_rate[static_cast<std::size_t>(b)];
      return ra != rb ? ra > rb : better_rank(a, b);
    });
    for (const int c : first == best ? std::vector<int>{first} : std::vector<int>{first, best}) {
      const auto ci = static_cast<std::size_t>(c);
      const double rate = g.config_rate[ci];
      const int want = rate >= 0.5 ? 1 : 0;
      int shown = g.config_trials[ci].front();
      for (int i : g.config_trials[ci])
        if (prep.y[static_cast<std::size_t>(i)] == want) {
          shown = i;
          break;
        }
      const TrialRecord& tr = *prep.used[static_cast<std::size_t>(shown)];
      const auto& k = tr.trial.key;
      const auto& cond = tr.trial.conditions;
      const long n = static_cast<long>(g.config_trials[ci].size());
      const long clean = std::lround(rate * static_cast<double>(n));
      const std::string pick = first == best ? "rank 1 and most successful" : c == first ? "rank 1" : "most successful";
      const std::string stem = "gallery/" + fileStem(k.shape) + "_config" + std::to_string(k.config_id);
      const std::array<std::string, 2> files{stem + "_drawing.png", stem + "_end.png"};
      const std::string outcome = physics::outcomeName(tr.result.outcome);
      t.rows.push_back({k.shape, pick, k.config_id, tr.trial.rank, tr.trial.quality, n, clean, rate, k.condition,
                        k.repeat, cond.mu, cond.weight, cond.pos_error_mm, cond.yaw_error_deg,
                        std::to_string(cond.seed), outcome, physics::engineName(k.engine), files[0], files[1]});
      gallery->push_back({k.shape,
                          k.shape + ", " + pick + ": config " + std::to_string(k.config_id) + " (rank " +
                              std::to_string(tr.trial.rank) + ", quality " + fmt(tr.trial.quality, 2) + "), clean in " +
                              std::to_string(clean) + " of " + std::to_string(n) + " trials; shown: mu " +
                              formatShortest(cond.mu) + ", weight " + formatShortest(cond.weight) + ", " + outcome +
                              (tr.result.failure_reason.empty() ? "" : " (" + tr.result.failure_reason + ")"),
                          files});
    }
  }
  return t;
}

ReportTable statusTable(const Prepared& prep) {
  ReportTable t{"status", "Trial status", "Every stored trial by status; only success and failure are used.",
                {"status", "n_trials", "used"}, {}};
  for (const auto& [status, cnt] : prep.by_status)
    t.rows.push_back({status, cnt, status == "success" || status == "failure" ? "yes" : "no"});
  return t;
}

// ---- Two engines: every trial run by Bullet and by MuJoCo ----

// The store's trials of one engine, as report data of their own.
ReportData engineData(const ReportData& data, physics::EngineKind e) {
  ReportData d{data.db_path, data.campaign, {}};
  for (const auto& t : data.trials)
    if (t.trial.key.engine == e) d.trials.push_back(t);
  return d;
}

bool usedTrial(const TrialRecord& r) {
  const std::string status = campaign::storedStatus(r);
  return status == "success" || status == "failure";
}

// A trial's graded outcome, or "error" when it threw; and why it is not clean.
std::string outcomeText(const TrialRecord& r) {
  return r.error.empty() ? std::string(physics::outcomeName(r.result.outcome)) : campaign::storedStatus(r);
}
std::string reasonText(const TrialRecord& r) {
  if (!r.error.empty()) return r.error;
  return r.result.status == physics::TrialStatus::Unstable ? r.result.unstable_reason : r.result.failure_reason;
}

// The labels of a trial: clean (the stored success) and held-or-clean; a trial that was
// unstable or failed to run has neither.
int cleanLabel(const TrialRecord& r) { return usedTrial(r) && r.result.success ? 1 : 0; }
int heldLabel(const TrialRecord& r) { return usedTrial(r) && physics::heldOrClean(r.result.outcome) ? 1 : 0; }

// The measures compared between the engines.
struct EngineMeasure {
  const char* name;
  double (*of)(const TrialRecord&);
};
const std::array<EngineMeasure, 5> kEngineMeasures{{
    {"rotation_out_of_plane_deg", [](const TrialRecord& r) { return r.result.rotation_out_of_plane_deg; }},
    {"in_hand_shift_mm", [](const TrialRecord& r) { return r.result.in_hand_shift_mm; }},
    {"largest_slide_mm", [](const TrialRecord& r) { return campaign::largestSlideMm(r.result); }},
    {"peak_pad_force_n", [](const TrialRecord& r) { return r.result.peak_pad_force_n; }},
    {"resisted_force_n", [](const TrialRecord& r) { return r.result.resisted_force_n; }},
}};

// One trial (shape, configuration, condition, repeat) that both engines ran; [0] Bullet's.
struct EnginePair {
  std::array<const TrialRecord*, 2> trial{};
  std::array<int, 2> used{-1, -1};  // into each engine's Prepared::used; -1: unstable or an error
  int shape = 0;                    // into EnginePairs::shape_names
  bool bothUsed() const { return used[0] >= 0 && used[1] >= 0; }
};

struct EnginePairs {
  std::array<std::string, 2> names{physics::engineName(physics::kEngines[0]),
                                   physics::engineName(physics::kEngines[1])};
  std::vector<std::string> shape_names;       // of the pairs, sorted
  std::vector<EnginePair> pairs;              // in trial-key order
  std::vector<std::vector<int>> shape_used;   // per shape: the pairs whose trials were both used
  // The used pairs of the drawn shapes (a shape drawn twice counts twice).
  std::vector<int> usedOf(const std::vector<int>& shapes) const {
    std::vector<int> out;
    for (int s : shapes) out.insert(out.end(), shape_used[static_cast<std::size_t>(s)].begin(),
                                    shape_used[static_cast<std::size_t>(s)].end());
    return out;
  }
  std::vector<int> allShapes() const {
    std::vector<int> s(shape_names.size());
    std::iota(s.begin(), s.end(), 0);
    return s;
  }
};

// Pairs the two engines' trials by key. prep[k]: engine k's prepared trials, nullptr when it
// has no used trial.
EnginePairs pairEngines(const std::array<const ReportData*, 2>& data, const std::array<const Prepared*, 2>& prep) {
  EnginePairs ep;
  std::array<std::map<const TrialRecord*, int>, 2> used_index;
  for (int k = 0; k < 2; ++k)
    if (prep[static_cast<std::size_t>(k)])
      for (std::size_t i = 0; i < prep[static_cast<std::size_t>(k)]->used.size(); ++i)
        used_index[static_cast<std::size_t>(k)][prep[static_cast<std::size_t>(k)]->used[i]] = static_cast<int>(i);
  std::map<std::string, const TrialRecord*> second;
  for (const auto& t : data[1]->trials) second[t.trial.key.text()] = &t;
  std::map<std::string, int> shape_index;
  for (const auto& t : data[0]->trials) {
    const auto it = second.find(t.trial.key.text());
    if (it == second.end()) continue;
    EnginePair p;
    p.trial = {&t, it->second};
    for (std::size_t k = 0; k < 2; ++k) {
      const auto u = used_index[k].find(p.trial[k]);
      if (u != used_index[k].end()) p.used[k] = u->second;
    }
    shape_index.emplace(t.trial.key.shape, 0);
    ep.pairs.push_back(p);
  }
  std::sort(ep.pairs.begin(), ep.pairs.end(),
            [](const EnginePair& a, const EnginePair& b) { return a.trial[0]->trial.key < b.trial[0]->trial.key; });
  for (auto& [name, index] : shape_index) {
    index = static_cast<int>(ep.shape_names.size());
    ep.shape_names.push_back(name);
  }
  ep.shape_used.resize(ep.shape_names.size());
  for (std::size_t i = 0; i < ep.pairs.size(); ++i) {
    EnginePair& p = ep.pairs[i];
    p.shape = shape_index.at(p.trial[0]->trial.key.shape);
    if (p.bothUsed()) ep.shape_used[static_cast<std::size_t>(p.shape)].push_back(static_cast<int>(i));
  }
  return ep;
}

// Every stored trial by engine.
ReportTable enginesTable(const std::array<const ReportData*, 2>& data, const std::string& primary) {
  ReportTable t{"engines", "Two engines",
                "The same trials (shape, configuration, conditions and seed) run by both engines. Every stored trial "
                "by engine and graded outcome; the rates are over the trials that succeeded or failed. Every table "
                "before this section is over the " + primary + " trials only: the engines are never pooled "
                "(gripsim report --engine ENGINE reports another engine's). Pairs below: a trial both engines ran.",
                {"engine", "n_trials", "n_clean", "n_held", "n_dropped", "n_unstable", "n_error", "clean_rate",
                 "held_or_clean_rate"},
                {}};
  for (std::size_t k = 0; k < 2; ++k) {
    std::map<std::string, long> n;
    long used = 0, clean = 0, held = 0;
    for (const auto& r : data[k]->trials) {
      n[outcomeText(r)] += 1;
      used += usedTrial(r);
      clean += cleanLabel(r);
      held += heldLabel(r);
    }
    const double u = static_cast<double>(used);
    t.rows.push_back({physics::engineName(physics::kEngines[k]), static_cast<long>(data[k]->trials.size()), n["clean"],
                      n["held"], n["dropped"], n["unstable"], n["error"], used ? clean / u : kNaN,
                      used ? held / u : kNaN});
  }
  return t;
}

const std::array<const char*, 5> kOutcomeNames{"clean", "held", "dropped", "unstable", "error"};

// The headline figures under each engine, each over that engine's own used trials, with the
// difference; its interval pairs the bootstrap draws when both engines graded the same shapes.
ReportTable engineHeadlineTable(const std::array<const Prepared*, 2>& prep, const std::array<std::string, 2>& names,
                                const ReportOptions& opt, EngineComparison* headline) {
  const std::string& a = names[0];
  const std::string& b = names[1];
  ReportTable t{"engines_headline", "Two engines: the headline figures under each",
                "Each figure of the page's headline computed over " + a + "'s and over " + b +
                    "'s own used trials (the same campaign), and the difference " + b + " - " + a +
                    " with a 95% percentile bootstrap interval over shapes (the same shapes drawn for both; none "
                    "when the engines graded different shapes). AUCs oriented as the criteria table; top1_clean: "
                    "the mean over shapes of the clean rate of each shape's rank-1 tried grip by the sum.",
                {"figure", a, b, "delta", "delta_lo", "delta_hi"},
                {}};
  if (!prep[0] || !prep[1]) {
    t.note = "One engine has no trial that succeeded or failed: no figures to compare.";
    return t;
  }
  const bool paired = prep[0]->g.shape_names == prep[1]->g.shape_names;
  const auto row = [&](const std::string& figure, double va, double vb, const std::vector<double>& ra,
                       const std::vector<double>& rb) {
    std::vector<double> d;
    for (std::size_t r = 0; paired && r < ra.size() && r < rb.size(); ++r) d.push_back(rb[r] - ra[r]);
    const auto ci = stats::percentileInterval(d);
    t.rows.push_back({figure, va, vb, vb - va, ci.lo, ci.hi});
    return ci;
  };
  for (const char* name : {"quality", "grasp_quality", "epsilon"}) {
    const PredictorStats sa = predictorStats(prep[0]->predictor(name), *prep[0], opt);
    const PredictorStats sb = predictorStats(prep[1]->predictor(name), *prep[1], opt);
    const auto ci = row(std::string(name) + " auc_within", sa.auc_within, sb.auc_within, sa.within_replicates,
                        sb.within_replicates);
    row(std::string(name) + " auc_pooled", sa.auc, sb.auc, sa.auc_replicates, sb.auc_replicates);
    if (std::string(name) == "quality") {
      headline->quality_within = {sa.auc_within, sb.auc_within};
      headline->within_delta = sb.auc_within - sa.auc_within;
      headline->within_delta_lo = ci.lo;
      headline->within_delta_hi = ci.hi;
    }
  }
  // The sum's rank-1 pick per shape under each engine's labels.
  std::array<std::vector<double>, 2> top1;
  for (std::size_t e = 0; e < 2; ++e) {
    const Predictor& q = prep[e]->predictor("quality");
    const auto cv = configValues(q, prep[e]->g);
    for (int s = 0; s < prep[e]->shapes(); ++s)
      top1[e].push_back(selectOnShape(q, cv, prep[e]->g, s, 1).value_or(ShapeSelection{s, 0, 0, kNaN, kNaN}).top1_rate);
  }
  const auto meanOf = [](const std::vector<double>& v, const std::vector<int>& drawn) {
    std::vector<double> x;
    for (int i : drawn)
      if (std::isfinite(v[static_cast<std::size_t>(i)])) x.push_back(v[static_cast<std::size_t>(i)]);
    return mean(x);
  };
  const auto all = [](std::size_t n) {
    std::vector<int> v(n);
    std::iota(v.begin(), v.end(), 0);
    return v;
  };
  std::array<std::vector<double>, 2> reps;
  for (std::size_t e = 0; e < 2; ++e)
    reps[e] = stats::bootstrapGroups(static_cast<int>(top1[e].size()), opt.bootstrap, opt.seed,
                                     [&](const std::vector<int>& drawn) { return meanOf(top1[e], drawn); });
  row("top1_clean by quality", meanOf(top1[0], all(top1[0].size())), meanOf(top1[1], all(top1[1].size())), reps[0],
      reps[1]);
  std::array<double, 2> clean{};
  for (std::size_t e = 0; e < 2; ++e)
    clean[e] = static_cast<double>(prep[e]->successes) / static_cast<double>(prep[e]->n());
  t.rows.push_back({"clean_rate", clean[0], clean[1], clean[1] - clean[0], kNaN, kNaN});
  return t;
}

// The outcomes of every pair, one engine's against the other's.
ReportTable engineOutcomesTable(const EnginePairs& ep) {
  const std::string& a = ep.names[0];
  const std::string& b = ep.names[1];
  ReportTable t{"engines_outcomes", "Two engines: outcomes of each pair",
                "Every trial both engines ran: its graded outcome under " + a + " (rows) and under " + b +
                    " (columns); the diagonal agrees.",
                {"outcome_" + a}, {}};
  for (const char* o : kOutcomeNames) t.columns.push_back(b + "_" + o);
  t.columns.push_back("n_pairs");
  std::vector<long> column_sums(kOutcomeNames.size(), 0);
  for (const char* row : kOutcomeNames) {
    std::vector<ReportCell> cells{row};
    long total = 0;
    for (std::size_t c = 0; c < kOutcomeNames.size(); ++c) {
      const long n = std::count_if(ep.pairs.begin(), ep.pairs.end(), [&](const EnginePair& p) {
        return outcomeText(*p.trial[0]) == row && outcomeText(*p.trial[1]) == kOutcomeNames[c];
      });
      cells.emplace_back(n);
      total += n;
      column_sums[c] += n;
    }
    cells.emplace_back(total);
    t.rows.push_back(std::move(cells));
  }
  std::vector<ReportCell> all{"all"};
  for (long n : column_sums) all.emplace_back(n);
  all.emplace_back(static_cast<long>(ep.pairs.size()));
  t.rows.push_back(std::move(all));
  return t;
}

// Agreement of the engines' labels over pairs.
struct LabelAgreement {
  long n = 0, both = 0, first_only = 0, second_only = 0, neither = 0;
  double agreement = kNaN, kappa = kNaN;
};
LabelAgreement labelAgreement(const EnginePairs& ep, const std::vector<int>& pairs, int (*label)(const TrialRecord&)) {
  LabelAgreement g;
  std::vector<int> a, b;
  for (int i : pairs) {
    const EnginePair& p = ep.pairs[static_cast<std::size_t>(i)];
    a.push_back(label(*p.trial[0]));
    b.push_back(label(*p.trial[1]));
    g.both += a.back() && b.back();
    g.first_only += a.back() && !b.back();
    g.second_only += !a.back() && b.back();
    g.neither += !a.back() && !b.back();
  }
  g.n = static_cast<long>(a.size());
  if (g.n > 0) g.agreement = static_cast<double>(g.both + g.neither) / static_cast<double>(g.n);
  g.kappa = stats::cohenKappa(a, b);
  return g;
}

// Label agreement and Cohen's kappa on the clean and the held-or-clean label.
ReportTable engineAgreementTable(const EnginePairs& ep, const ReportOptions& opt, EngineComparison* headline) {
  const std::string& a = ep.names[0];
  const std::string& b = ep.names[1];
  ReportTable t{"engines_agreement", "Two engines: label agreement",
                "Over the pairs whose trials both succeeded or failed (an unstable trial or one that threw has no "
                "label): how often the engines give a trial the same label, and Cohen's kappa (agreement beyond "
                "what each engine's own rate of the label gives by chance; 1: always alike, 0: chance). Clean is "
                "the stored success of the other tables. Intervals: 95% percentile bootstrap over shapes (" +
                    std::to_string(opt.bootstrap) + " replicates, seed " + std::to_string(opt.seed) + ").",
                {"label", "n_pairs", "n_both", "n_" + a + "_only", "n_" + b + "_only", "n_neither", "agreement",
                 "agreement_lo", "agreement_hi", "kappa", "kappa_lo", "kappa_hi"},
                {}};
  const std::pair<const char*, int (*)(const TrialRecord&)> labels[] = {{"clean", cleanLabel},
                                                                        {"held_or_clean", heldLabel}};
  for (const auto& [name, label] : labels) {
    const LabelAgreement g = labelAgreement(ep, ep.usedOf(ep.allShapes()), label);
    std::vector<double> agreements;
    const auto kappas = stats::bootstrapGroups(
        static_cast<int>(ep.shape_names.size()), opt.bootstrap, opt.seed, [&](const std::vector<int>& drawn) {
          const LabelAgreement d = labelAgreement(ep, ep.usedOf(drawn), label);
          agreements.push_back(d.agreement);
          return d.kappa;
        });
    const auto ci_a = stats::percentileInterval(agreements), ci_k = stats::percentileInterval(kappas);
    t.rows.push_back({name, g.n, g.both, g.first_only, g.second_only, g.neither, g.agreement, ci_a.lo, ci_a.hi,
                      g.kappa, ci_k.lo, ci_k.hi});
    const bool clean = std::string(name) == "clean";
    (clean ? headline->clean_agreement : headline->held_agreement) = g.agreement;
    (clean ? headline->clean_kappa : headline->held_kappa) = g.kappa;
    (clean ? headline->clean_kappa_lo : headline->held_kappa_lo) = ci_k.lo;
    (clean ? headline->clean_kappa_hi : headline->held_kappa_hi) = ci_k.hi;
    headline->pairs = g.n;
  }
  return t;
}

// A measure of the used pairs where both values are finite (both_held: and both trials held
// or clean), first engine's and second's.
std::array<std::vector<double>, 2> measurePairs(const EnginePairs& ep, const EngineMeasure& m, bool both_held) {
  std::array<std::vector<double>, 2> v;
  for (const auto& p : ep.pairs) {
    if (!p.bothUsed() || (both_held && !(heldLabel(*p.trial[0]) && heldLabel(*p.trial[1])))) continue;
    const double x = m.of(*p.trial[0]), y = m.of(*p.trial[1]);
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    v[0].push_back(x);
    v[1].push_back(y);
  }
  return v;
}

// Bland-Altman bias and limits of agreement of the measures.
ReportTable engineBlandAltmanTable(const EnginePairs& ep) {
  const std::string& a = ep.names[0];
  const std::string& b = ep.names[1];
  ReportTable t{"engines_bland_altman", "Two engines: agreement of the measures",
                "Bland-Altman: for each measure, the differences " + b + " - " + a +
                    " over the pairs where both values are finite, their mean (bias), standard deviation and 95% "
                    "limits of agreement (bias -+ 1.96 sd), over the pairs both engines held (clean or held: the "
                    "measures of a grip) and over every pair whose trials both succeeded or failed (a dropped "
                    "object's tilt and shift describe its fall). Tilt: rotation out of the grasp plane at the end; "
                    "shift: in-hand shift of the object's centre, closing to end; slide: the largest finger slide "
                    "along the object; pad force: the largest finger normal force from the lift on; resisted force: "
                    "the disturbance phase's in-plane force (held grips only).",
                {"measure", "pairs", "n_pairs", "mean_" + a, "mean_" + b, "bias", "sd", "loa_lo", "loa_hi"},
                {}};
  for (const auto& m : kEngineMeasures)
    for (const bool both_held : {true, false}) {
      const auto v = measurePairs(ep, m, both_held);
      const stats::BlandAltman ba = stats::blandAltman(v[0], v[1]);
      t.rows.push_back({m.name, both_held ? "both held or clean" : "all used", ba.n, mean(v[0]), mean(v[1]), ba.bias,
                        ba.sd, ba.lo, ba.hi});
    }
  return t;
}

// The wrench space's measures of the same trials under both engines (not among kEngineMeasures,
// which also order the disagreements).
const std::array<EngineMeasure, 4> kEngineWrenchMeasures{{
    {"wrench_force_n", [](const TrialRecord& r) { return r.result.wrench_force_n; }},
    {"wrench_torque_nmm", [](const TrialRecord& r) { return r.result.wrench_torque_nmm; }},
    {"grip_force_n", [](const TrialRecord& r) { return r.result.grip_force_n; }},
    {"wrench_force_ratio", [](const TrialRecord& r) { return r.result.wrench_force_ratio; }},
}};

double medianRatio(const std::array<std::vector<double>, 2>& v) {
  std::vector<double> r;
  for (std::size_t i = 0; i < v[0].size(); ++i)
    if (v[0][i] > 0 && v[1][i] > 0) r.push_back(v[1][i] / v[0][i]);
  return median(r);
}

// The wrench space under both engines: median ratio and Bland-Altman over the pairs both held.
ReportTable engineWrenchTable(const EnginePairs& ep, const ReportOptions& opt) {
  const std::string& a = ep.names[0];
  const std::string& b = ep.names[1];
  ReportTable t{"engines_wrench", "Two engines: the grip's wrench space",
                "The wrench space's measures of the same trials, over the pairs both engines held (clean or held) "
                "where both have a figure: wrench_force_n (N), the weakest in-plane force the grip balances at the "
                "end of the hold, wrench_torque_nmm (N mm), grip_force_n (N, the sum of the normal forces) and "
                "wrench_force_ratio. median_ratio is the median of " + b + " / " + a + " (pairs with both "
                "positive), with a 95% percentile bootstrap interval over shapes (" + std::to_string(opt.bootstrap) +
                " replicates); within_20pct the share of pairs whose ratio lies in [0.8, 1.25]; bias, sd and the "
                "95% limits of agreement (bias -+ 1.96 sd) are Bland-Altman's on the differences " + b + " - " + a +
                ", and on the ratio (Bland-Altman on the logarithms, pairs with both positive: a few wedged grips "
                "of hundreds of newtons in one engine dominate the differences): ratio_loa_lo and ratio_loa_hi, the "
                "ratio's 95% limits of agreement, exp(mean -+ 1.96 sd of log(" + b + " / " + a + ")). only_" + a +
                " and only_" + b + ": held pairs where one engine alone has a figure (the other's LP had none: its "
                "note says why). The figures are those the campaign stored.",
                {"measure", "n_pairs", "only_" + a, "only_" + b, "mean_" + a, "mean_" + b, "median_ratio", "ratio_lo",
                 "ratio_hi", "within_20pct", "ratio_loa_lo", "ratio_loa_hi", "bias", "sd", "loa_lo", "loa_hi"},
                {}};
  for (const auto& m : kEngineWrenchMeasures) {
    const auto v = measurePairs(ep, m, true);
    long only_a = 0, only_b = 0;
    for (const auto& p : ep.pairs) {
      if (!p.bothUsed() || !(heldLabel(*p.trial[0]) && heldLabel(*p.trial[1]))) continue;
      const bool fa = std::isfinite(m.of(*p.trial[0])), fb = std::isfinite(m.of(*p.trial[1]));
      only_a += fa && !fb;
      only_b += fb && !fa;
    }
    long within = 0, ratios = 0;
    std::array<std::vector<double>, 2> logs;
    for (std::size_t i = 0; i < v[0].size(); ++i)
      if (v[0][i] > 0 && v[1][i] > 0) {
        const double r = v[1][i] / v[0][i];
        ++ratios;
        within += r >= 0.8 && r <= 1.25;
        logs[0].push_back(std::log(v[0][i]));
        logs[1].push_back(std::log(v[1][i]));
      }
    const stats::BlandAltman log_ba = stats::blandAltman(logs[0], logs[1]);
    const auto ci = stats::percentileInterval(stats::bootstrapGroups(
        static_cast<int>(ep.shape_names.size()), opt.bootstrap, opt.seed, [&](const std::vector<int>& drawn) {
          std::array<std::vector<double>, 2> d;
          for (int i : ep.usedOf(drawn)) {
            const EnginePair& p = ep.pairs[static_cast<std::size_t>(i)];
            if (!(heldLabel(*p.trial[0]) && heldLabel(*p.trial[1]))) continue;
            const double x = m.of(*p.trial[0]), y = m.of(*p.trial[1]);
            if (!std::isfinite(x) || !std::isfinite(y)) continue;
            d[0].push_back(x);
            d[1].push_back(y);
          }
          return medianRatio(d);
        }));
    const stats::BlandAltman ba = stats::blandAltman(v[0], v[1]);
    t.rows.push_back({m.name, ba.n, only_a, only_b, mean(v[0]), mean(v[1]), medianRatio(v), ci.lo, ci.hi,
                      ratios > 0 ? double(within) / double(ratios) : kNaN, std::exp(log_ba.lo), std::exp(log_ba.hi),
                      ba.bias, ba.sd, ba.lo, ba.hi});
  }
  return t;
}

// Every predictor's AUC under each engine's labels and the difference, over the used pairs.
ReportTable engineAucTable(const EnginePairs& ep, const std::array<const Prepared*, 2>& prep, const ReportOptions& opt,
                           EngineComparison* headline) {
  const std::string& a = ep.names[0];
  const std::string& b = ep.names[1];
  ReportTable t{"engines_auc", "Two engines: every predictor under each engine",
                "ROC-AUC of every predictor (oriented as the criteria table) for each engine's labels of the same "
                "trials: the pairs whose trials both succeeded or failed and where the predictor has a value. The "
                "criteria, qualities and epsilon are the trial's own, the same under both engines; learned is each "
                "engine's own nested leave-one-shape-out probability, fitted to that engine's clean label. "
                "delta_auc = AUC(" + b + ") - AUC(" + a + "); intervals: 95% percentile bootstrap over shapes (" +
                    std::to_string(opt.bootstrap) + " replicates, seed " + std::to_string(opt.seed) +
                    "), the same draws for both engines and their paired difference.",
                {"predictor", "better", "label", "n_pairs", "n_" + a + "_positive", "n_" + b + "_positive",
                 "auc_" + a, a + "_lo", a + "_hi", "auc_" + b, b + "_lo", b + "_hi", "delta_auc", "delta_lo",
                 "delta_hi"},
                {}};
  for (std::size_t e = 0; e < 2; ++e)
    if (!prep[e]) {
      t.note = "No " + ep.names[e] + " trial succeeded or failed: no AUC to compare.";
      return t;
    }
  const auto& preds0 = prep[0]->preds;
  const auto& preds1 = prep[1]->preds;
  GRIPSIM_DEMAND(preds0.size() == preds1.size());
  const std::size_t n_shapes = ep.shape_names.size();
  for (std::size_t k = 0; k < preds0.size(); ++k) {
    const Predictor& p0 = preds0[k];
    const Predictor& p1 = preds1[k];
    GRIPSIM_DEMAND(p0.name == p1.name && p0.higher_better == p1.higher_better);
    // Per shape and engine: the oriented scores and both labels of its pairs.
    struct Side {
      std::vector<double> score;
      std::vector<int> clean, held;
    };
    std::vector<std::array<Side, 2>> by_shape(n_shapes);
    for (std::size_t s = 0; s < n_shapes; ++s)
      for (int i : ep.shape_used[s]) {
        const EnginePair& pair = ep.pairs[static_cast<std::size_t>(i)];
        const auto u0 = static_cast<std::size_t>(pair.used[0]), u1 = static_cast<std::size_t>(pair.used[1]);
        if (!std::isfinite(p0.value[u0]) || !std::isfinite(p1.value[u1])) continue;
        const std::array<double, 2> score{p0.score(u0), p1.score(u1)};
        for (std::size_t e = 0; e < 2; ++e) {
          by_shape[s][e].score.push_back(score[e]);
          by_shape[s][e].clean.push_back(cleanLabel(*pair.trial[e]));
          by_shape[s][e].held.push_back(heldLabel(*pair.trial[e]));
        }
      }
    struct Aucs {
      std::array<double, 2> clean{kNaN, kNaN}, held{kNaN, kNaN};
      std::array<long, 2> n_clean{}, n_held{};
      long n = 0;
    };
    const auto aucsOf = [&](const std::vector<int>& shapes) {
      std::array<Side, 2> all;
      for (int s : shapes)
        for (std::size_t e = 0; e < 2; ++e) {
          const Side& from = by_shape[static_cast<std::size_t>(s)][e];
          all[e].score.insert(all[e].score.end(), from.score.begin(), from.score.end());
          all[e].clean.insert(all[e].clean.end(), from.clean.begin(), from.clean.end());
          all[e].held.insert(all[e].held.end(), from.held.begin(), from.held.end());
        }
      Aucs r;
      r.n = static_cast<long>(all[0].score.size());
      for (std::size_t e = 0; e < 2 && r.n > 0; ++e) {
        r.clean[e] = stats::rocAuc(all[e].score, all[e].clean);
        r.held[e] = stats::rocAuc(all[e].score, all[e].held);
        r.n_clean[e] = std::count(all[e].clean.begin(), all[e].clean.end(), 1);
        r.n_held[e] = std::count(all[e].held.begin(), all[e].held.end(), 1);
      }
      return r;
    };
    const Aucs whole = aucsOf(ep.allShapes());
    std::array<std::vector<double>, 2> clean_rep, held_rep;
    std::vector<double> held_delta;
    const auto clean_delta = stats::bootstrapGroups(
        static_cast<int>(n_shapes), opt.bootstrap, opt.seed, [&](const std::vector<int>& drawn) {
          const Aucs r = aucsOf(drawn);
          for (std::size_t e = 0; e < 2; ++e) {
            clean_rep[e].push_back(r.clean[e]);
            held_rep[e].push_back(r.held[e]);
          }
          held_delta.push_back(r.held[1] - r.held[0]);
          return r.clean[1] - r.clean[0];
        });
    const auto row = [&](const char* label, const std::array<double, 2>& auc, const std::array<long, 2>& positives,
                         const std::array<std::vector<double>, 2>& reps, const std::vector<double>& deltas) {
      const auto c0 = stats::percentileInterval(reps[0]), c1 = stats::percentileInterval(reps[1]);
      const auto cd = stats::percentileInterval(deltas);
      t.rows.push_back({p0.name, p0.higher_better ? "higher" : "lower", label, whole.n, positives[0], positives[1],
                        auc[0], c0.lo, c0.hi, auc[1], c1.lo, c1.hi, auc[1] - auc[0], cd.lo, cd.hi});
      return cd;
    };
    const stats::Interval cd = row("clean", whole.clean, whole.n_clean, clean_rep, clean_delta);
    row("held_or_clean", whole.held, whole.n_held, held_rep, held_delta);
    if (p0.name == "quality") {
      headline->quality_auc = whole.clean;
      headline->quality_delta = whole.clean[1] - whole.clean[0];
      headline->quality_delta_lo = cd.lo;
      headline->quality_delta_hi = cd.hi;
    }
  }
  return t;
}

// The trials on which the engines disagree most, with the files of their end-state snapshots.
ReportTable engineDisagreementsTable(const EnginePairs& ep, const ReportOptions& opt,
                                     std::vector<EngineSnapshot>* snapshots) {
  const std::string& a = ep.names[0];
  const std::string& b = ep.names[1];
  ReportTable t{"engines_disagreements", "Two engines: the largest disagreements",
                "The " + std::to_string(opt.disagreements) +
                    " trials on which the engines disagree most, ordered by the number of labels they give "
                    "differently (clean and held-or-clean, 0 to 2; an unstable trial or one that threw has neither), "
                    "then by the largest standardised difference of a measure (largest_z = |difference - bias| / sd "
                    "with the bias and sd of the measure's differences over every used pair, the engines_bland_altman "
                    "'all used' rows; over the pairs whose trials both succeeded or failed; largest_z_measure names "
                    "it), then by trial key. reason: why the trial was not clean. The snapshot columns name each "
                    "engine's rendered end state in this folder: tools/engine_snapshots.py DB DIR renders them "
                    "(gripsim snapshot) and rewrites the pages with them.",
                {"shape", "config_id", "rank", "condition_index", "repeat_index", "mu", "weight", "pos_error_mm",
                 "yaw_error_deg", "seed", "outcome_" + a, "reason_" + a, "outcome_" + b, "reason_" + b,
                 "labels_differing", "largest_z", "largest_z_measure", "snapshot_" + a, "snapshot_" + b},
                {}};
  std::array<stats::BlandAltman, kEngineMeasures.size()> all;
  for (std::size_t m = 0; m < kEngineMeasures.size(); ++m) {
    const auto v = measurePairs(ep, kEngineMeasures[m], false);
    all[m] = stats::blandAltman(v[0], v[1]);
  }
  struct Scored {
    int pair = 0, labels = 0;
    double z = kNaN;
    const char* measure = "";
  };
  std::vector<Scored> scored;
  for (std::size_t i = 0; i < ep.pairs.size(); ++i) {
    const EnginePair& p = ep.pairs[i];
    Scored s;
    s.pair = static_cast<int>(i);
    s.labels =
        (cleanLabel(*p.trial[0]) != cleanLabel(*p.trial[1])) + (heldLabel(*p.trial[0]) != heldLabel(*p.trial[1]));
    for (std::size_t m = 0; m < kEngineMeasures.size() && p.bothUsed(); ++m) {
      const double d = kEngineMeasures[m].of(*p.trial[1]) - kEngineMeasures[m].of(*p.trial[0]);
      if (!std::isfinite(d) || !(all[m].sd > 0)) continue;
      const double z = std::abs(d - all[m].bias) / all[m].sd;
      if (!(z <= s.z)) s.z = z, s.measure = kEngineMeasures[m].name;  // s.z starts as NaN
    }
    scored.push_back(s);
  }
  std::stable_sort(scored.begin(), scored.end(), [](const Scored& x, const Scored& y) {
    if (x.labels != y.labels) return x.labels > y.labels;
    const double zx = std::isnan(x.z) ? -1 : x.z, zy = std::isnan(y.z) ? -1 : y.z;
    return zx > zy;  // pairs are in key order already
  });
  scored.resize(std::min(scored.size(), static_cast<std::size_t>(std::max(0, opt.disagreements))));
  for (const Scored& s : scored) {
    const EnginePair& p = ep.pairs[static_cast<std::size_t>(s.pair)];
    const campaign::PlannedTrial& pt = p.trial[0]->trial;
    const auto& c = pt.conditions;
    const std::string stem = "engine_snapshots/" + fileStem(pt.key.shape) + "_config" +
                             std::to_string(pt.key.config_id) + "_c" + std::to_string(pt.key.condition) + "_r" +
                             std::to_string(pt.key.repeat) + "_";
    const std::array<std::string, 2> files{stem + a + ".png", stem + b + ".png"};
    t.rows.push_back({pt.key.shape, pt.key.config_id, pt.rank, pt.key.condition, pt.key.repeat, c.mu, c.weight,
                      c.pos_error_mm, c.yaw_error_deg, std::to_string(c.seed), outcomeText(*p.trial[0]),
                      reasonText(*p.trial[0]), outcomeText(*p.trial[1]), reasonText(*p.trial[1]), s.labels, s.z,
                      s.measure, files[0], files[1]});
    const std::string caption = pt.key.shape + " config " + std::to_string(pt.key.config_id) + ", mu " +
                                formatShortest(c.mu) + ", weight " + formatShortest(c.weight) + ", palm error " +
                                formatShortest(c.pos_error_mm) + " mm / " + formatShortest(c.yaw_error_deg) +
                                " deg, seed " + std::to_string(c.seed) + ": " + a + " " + outcomeText(*p.trial[0]) +
                                ", " + b + " " + outcomeText(*p.trial[1]);
    snapshots->push_back({caption, files});
  }
  return t;
}

// Every used pair with its measures under both engines: for the plots and readers.
ReportTable enginePairsTable(const EnginePairs& ep) {
  const std::string& a = ep.names[0];
  const std::string& b = ep.names[1];
  ReportTable t{"engines_pairs", "Two engines: every pair", "Every pair whose trials both succeeded or failed.",
                {"shape", "config_id", "condition_index", "repeat_index", "outcome_" + a, "outcome_" + b},
                {}};
  t.page_rows = 0;
  for (const auto& m : kEngineMeasures) {
    t.columns.push_back(std::string(m.name) + "_" + a);
    t.columns.push_back(std::string(m.name) + "_" + b);
  }
  for (const auto& m : kEngineWrenchMeasures) {
    t.columns.push_back(std::string(m.name) + "_" + a);
    t.columns.push_back(std::string(m.name) + "_" + b);
  }
  for (const auto& p : ep.pairs) {
    if (!p.bothUsed()) continue;
    const auto& k = p.trial[0]->trial.key;
    std::vector<ReportCell> row{k.shape, k.config_id, k.condition, k.repeat, outcomeText(*p.trial[0]),
                                outcomeText(*p.trial[1])};
    for (const auto& m : kEngineMeasures) {
      row.emplace_back(m.of(*p.trial[0]));
      row.emplace_back(m.of(*p.trial[1]));
    }
    for (const auto& m : kEngineWrenchMeasures) {
      row.emplace_back(m.of(*p.trial[0]));
      row.emplace_back(m.of(*p.trial[1]));
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

// ---- The verdict: plain sentences from the figures above, the page's top ----

// Three decimals with the sign of a difference; one that rounds to zero gets none.
std::string signedFmt(double x) {
  if (std::isfinite(x) && std::abs(x) < 5e-4) return fmt(0.0);
  return std::isfinite(x) && x > 0 ? "+" + fmt(x) : fmt(x);
}
std::string withInterval(double v, double lo, double hi, bool sign = false) {
  return (sign ? signedFmt(v) : fmt(v)) + " [" + (sign ? signedFmt(lo) : fmt(lo)) + ", " +
         (sign ? signedFmt(hi) : fmt(hi)) + "]";
}

// A predictor's name in a sentence.
std::string spoken(const std::string& name) {
  if (name == "quality") return "the merged quality (sum of ten criteria)";
  if (name == "grasp_quality") return "the grasp quality (sum of the six grasp criteria)";
  if (name == "epsilon") return "the Ferrari-Canny epsilon";
  if (name == "learned") return "the learned weights";
  if (name == "c1_c3") return "C1 + C3 (the system before the thesis)";
  std::string code = name;
  for (char& c : code) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return code + " alone";
}

// The paired bootstrap interval of a's within-shape AUC minus b's (the same shapes drawn).
stats::Interval withinDifference(const PredictorStats& a, const PredictorStats& b) {
  std::vector<double> d;
  for (std::size_t r = 0; r < a.within_replicates.size() && r < b.within_replicates.size(); ++r)
    d.push_back(a.within_replicates[r] - b.within_replicates[r]);
  return stats::percentileInterval(d);
}

// "ahead of" / "behind" / "not distinguishable from", by the interval of a difference.
std::string judged(const stats::Interval& ci, const char* ahead, const char* behind) {
  return ci.lo > kRoundingTie ? ahead : ci.hi < -kRoundingTie ? behind : "not distinguishable from";
}

std::vector<std::string> verdictSentences(const Report& rep, const SelectionTest& test, const Selection& by_sum) {
  std::vector<std::string> v;
  const PredictorStats& q = *rep.predictor("quality");
  if (!std::isfinite(q.auc_within)) {
    v.push_back("No within-shape verdict: " + (q.why_undefined.empty() ? "no pair of trials" : q.why_undefined) + ".");
  } else {
    v.push_back("Within shapes (" + std::to_string(q.n_shapes_both) + " of " + std::to_string(rep.shapes) +
                " shapes have both clean and not-clean trials), " + spoken("quality") + " ranks a shape's holding "
                "grip above its failing one with AUC " + withInterval(q.auc_within, q.auc_within_lo, q.auc_within_hi) +
                " (0.5: chance) and Spearman " +
                withInterval(q.spearman_within, q.spearman_within_lo, q.spearman_within_hi) +
                " with the configurations' clean rates; pooled over shapes, which mixes how hard a shape is with "
                "how its grips rank, its AUC is " + withInterval(q.auc, q.auc_lo, q.auc_hi) + ".");
    const PredictorStats* best = &q;
    for (const auto& p : rep.predictors)
      if (std::isfinite(p.auc_within) && p.auc_within > best->auc_within) best = &p;
    if (best == &q) {
      const PredictorStats* second = nullptr;
      for (const auto& p : rep.predictors)
        if (&p != &q && std::isfinite(p.auc_within) && (!second || p.auc_within > second->auc_within)) second = &p;
      if (second) {
        const auto ci = withinDifference(q, *second);
        v.push_back("It is the best predictor within shapes, " +
                    withInterval(q.auc_within - second->auc_within, ci.lo, ci.hi, true) + " ahead of the next, " +
                    spoken(second->name) + " (" + fmt(second->auc_within) + "; paired bootstrap over shapes): " +
                    (ci.lo > kRoundingTie ? "clearly ahead." : "not distinguishable from it."));
      }
    } else {
      const auto ci = withinDifference(*best, q);
      v.push_back("The best predictor within shapes is " + spoken(best->name) + ", AUC " +
                  withInterval(best->auc_within, best->auc_within_lo, best->auc_within_hi) + ", " +
                  withInterval(best->auc_within - q.auc_within, ci.lo, ci.hi, true) +
                  " against the merged quality (paired bootstrap over shapes): " +
                  judged(ci, "ahead of", "behind") + " it.");
    }
    for (const char* other : {"grasp_quality", "epsilon"}) {
      const PredictorStats& o = *rep.predictor(other);
      if (!std::isfinite(o.auc_within)) continue;
      const auto ci = withinDifference(q, o);
      const bool grasp = std::string(other) == "grasp_quality";
      v.push_back(std::string(grasp ? "The ten-criteria sum against the six grasp criteria alone: "
                                    : "The ten-criteria sum against the Ferrari-Canny epsilon: ") +
                  "within-shape AUC " + fmt(q.auc_within) + " against " + fmt(o.auc_within) + ", difference " +
                  withInterval(q.auc_within - o.auc_within, ci.lo, ci.hi, true) + ": the sum is " +
                  judged(ci, "better than", "worse than") + (grasp ? " the grasp criteria" : " epsilon") +
                  (grasp && ci.hi < 0 ? " (adding the six configuration criteria makes the prediction worse)" : "") +
                  ".");
    }
  }
  if (!by_sum.shapes.empty())
    v.push_back("Choosing each shape's rank-1 tried grip by the sum is clean in " +
                fmt(by_sum.meanOverShapes(&ShapeSelection::top1_rate)) + " of trials (mean over " +
                std::to_string(by_sum.shapes.size()) + " shapes), against " +
                fmt(by_sum.meanOverShapes(&ShapeSelection::random_rate)) + " for a random tried grip and " +
                fmt(by_sum.meanOverShapes(&ShapeSelection::oracle_top1)) +
                " for the most successful tried grip (the ceiling; intervals in the selection table).");
  if (!rep.learned_fitted) {
    v.push_back("No learned weights: " + rep.learned_note + ".");
  } else if (test.n_shapes > 0) {
    v.push_back("Learned weights against the sum on held-out shapes (leave-one-shape-out selection over " +
                std::to_string(test.n_shapes) + " shapes): top-1 clean rate " + fmt(test.learned[0]) + " against " +
                fmt(test.sum[0]) + ", difference " + withInterval(test.delta[0], test.lo[0], test.hi[0], true) +
                "; top-" + std::to_string(test.k) + " " + fmt(test.learned[1]) + " against " + fmt(test.sum[1]) +
                ", " + withInterval(test.delta[1], test.lo[1], test.hi[1], true) + ". " +
                (test.recommend() ? "Both intervals lie above zero: the learned weights (weights.json) are recommended "
                                    "over the plain sum."
                                  : "Not both intervals lie above zero: the learned weights are NOT recommended over "
                                    "the plain sum (weights.json is written, for trying them)."));
  }
  if (rep.engines) {
    const EngineComparison& c = *rep.engines;
    v.push_back("The two engines, " + c.engines[0] + " and " + c.engines[1] + ", give different clean labels to " +
                fmt(100 * (1 - c.clean_agreement), 1) + " % of the " + std::to_string(c.pairs) + " paired trials (kappa " +
                withInterval(c.clean_kappa, c.clean_kappa_lo, c.clean_kappa_hi) +
                "); the merged quality's within-shape AUC is " + fmt(c.quality_within[0]) + " under " +
                c.engines[0] + " and " + fmt(c.quality_within[1]) + " under " + c.engines[1] + " (difference " +
                withInterval(c.within_delta, c.within_delta_lo, c.within_delta_hi, true) + "; every headline "
                "figure under each engine is in the engines_headline table). Every other figure here is " +
                rep.engine + "'s.");
  } else {
    v.push_back("One engine, " + rep.engine + ", ran every trial of this store: no second engine to compare with.");
  }
  if (!rep.intervals_meaningful)
    v.push_back("With " + std::to_string(rep.shapes) + (rep.shapes == 1 ? " shape" : " shapes") + " (fewer than " +
                std::to_string(kMinBootstrapShapes) +
                ") the bootstrap intervals over shapes are not meaningful: read the figures as a description of "
                "these shapes, not as estimates.");
  return v;
}

}  // namespace

// ---------------------------------------------------------------------------------------

ReportData loadReportData(const std::string& db_path) {
  campaign::StoredTrials stored = campaign::readTrials(db_path);
  if (stored.trials.empty()) throw InputError(db_path, "the campaign database holds no trials");
  return {db_path, stored.meta.campaign, std::move(stored.trials)};
}

const PredictorStats* Report::predictor(const std::string& name) const {
  for (const auto& p : predictors)
    if (p.name == name) return &p;
  return nullptr;
}
const ReportTable* Report::table(const std::string& name) const {
  for (const auto& t : tables)
    if (t.name == name) return &t;
  return nullptr;
}

const std::vector<std::string>& twoEngineTableNames() {
  static const std::vector<std::string> names{"engines",     "engines_headline", "engines_outcomes", "engines_agreement",
                                              "engines_bland_altman", "engines_wrench", "engines_auc", "engines_disagreements",
                                              "engines_pairs"};
  return names;
}

Report computeReport(const ReportData& all, const ReportOptions& opt) {
  Report rep;
  rep.db_path = all.db_path;
  rep.campaign = all.campaign;
  // One engine's trials for every table but the Two engines section: never pooled.
  const std::array<ReportData, 2> by_engine{engineData(all, physics::kEngines[0]),
                                            engineData(all, physics::kEngines[1])};
  std::string present;
  for (std::size_t k = 0; k < 2; ++k)
    if (!by_engine[k].trials.empty()) {
      rep.engine_trials.emplace_back(physics::engineName(physics::kEngines[k]),
                                     static_cast<long>(by_engine[k].trials.size()));
      present += (present.empty() ? "" : ", ") + rep.engine_trials.back().first;
    }
  const std::size_t primary =
      opt.engine ? (*opt.engine == physics::kEngines[0] ? 0 : 1) : (by_engine[0].trials.empty() ? 1 : 0);
  rep.engine = physics::engineName(physics::kEngines[primary]);
  const ReportData& data = by_engine[primary];
  if (data.trials.empty())
    throw InputError(all.db_path, "holds no " + rep.engine + " trials (its engines: " + present + ")");
  const bool two_engines = rep.engine_trials.size() == 2;
  rep.trials = static_cast<long>(data.trials.size());
  const Prepared prep = prepare(data, opt, two_engines ? rep.engine + " " : "");
  rep.used = static_cast<long>(prep.n());
  rep.unstable = prep.unstable;
  rep.errors = prep.errors;
  rep.successes = prep.successes;
  rep.held_or_clean = prep.held_or_clean;
  rep.resisted = prep.resisted;
  rep.shapes = prep.shapes();
  rep.configs = static_cast<int>(prep.g.config_id.size());
  // Before the tables: the criteria and baselines tables read these, replicates included.
  for (const auto& p : prep.preds) rep.predictors.push_back(predictorStats(p, prep, opt));

  const LearnedFit& fit = prep.models.fit;
  rep.learned_fitted = prep.models.fitted;
  rep.learned_note = prep.models.note;
  rep.intervals_meaningful = prep.shapes() >= kMinBootstrapShapes;
  if (rep.learned_fitted) {
    rep.learned = fit.weights;
    rep.learned.campaign = data.campaign;
    auto& v = rep.learned.validation;
    v.emplace_back("n_trials", static_cast<double>(prep.n()));
    v.emplace_back("n_shapes", static_cast<double>(prep.shapes()));
    v.emplace_back("penalty", fit.choice.penalty);
    v.emplace_back("sum_auc", rep.predictor("quality")->auc);
    v.emplace_back("in_sample_auc", stats::rocAuc(prep.models.learned_p, prep.y));
    v.emplace_back("choice_loso_auc", fit.choice_loso_auc);
    v.emplace_back("nested_loso_auc", stats::rocAuc(prep.models.learned_cv, prep.y));
    v.emplace_back("nested_loso_brier", stats::brierScore(prep.models.learned_cv, prep.y));
    v.emplace_back("nested_loso_log_loss", stats::logLoss(prep.models.learned_cv, prep.y));
    for (int k = 0; k < kNumQualityCriteria; ++k) {
      const double w = fit.weights.criteria[static_cast<std::size_t>(k)].weight;
      if (w * fit.feature_sd[static_cast<std::size_t>(k)] <= -kWeightRounding)
        rep.warnings.push_back(std::string("the learned weight of ") + criterionName(k) + " is negative (" +
                               formatSignificant(w, 3) + "): the fit rewards a worse " + criterionName(k) +
                               " (report --nonneg-weights constrains the weights to >= 0)");
    }
  }

  // The tables in page order; the selection feeds the baselines and both selection tables.
  const std::vector<Selection> selections = selectPerShape(prep, opt);
  const SelectionTest test = learnedSelectionTest(selections, opt);
  rep.tables.push_back(criteriaTable(prep, rep, opt));
  rep.tables.push_back(criteriaLegendTable());
  rep.tables.push_back(shapesTable(prep, data, opt));
  rep.tables.push_back(galleryTable(prep, &rep.gallery));
  rep.tables.push_back(criteriaDetailTable(prep, rep, opt));
  rep.tables.push_back(outcomesTable(data));
  rep.tables.push_back(labelsTable(rep, opt));
  rep.tables.push_back(resistanceTable(rep, opt));
  rep.tables.push_back(wrenchTable(prep, opt));
  rep.tables.push_back(baselinesTable(rep, selections));
  rep.tables.push_back(selectionSummaryTable(selections, opt));
  rep.tables.push_back(selectionShapesTable(prep, selections, opt));
  rep.tables.push_back(learnedSelectionTable(test, prep, opt));
  rep.tables.push_back(selectionTable(prep, selections));
  rep.tables.push_back(calibrationTable(prep));
  rep.tables.push_back(reliabilityTable(prep));
  rep.tables.push_back(learnedWeightsTable(prep));
  rep.tables.push_back(learnedFoldsTable(prep));
  rep.tables.push_back(conditionsTable(prep, opt));
  rep.tables.push_back(measuresTable(prep));
  rep.tables.push_back(rocTable(prep));
  rep.tables.push_back(prTable(prep));
  rep.tables.push_back(configurationsTable(prep));
  rep.tables.push_back(statusTable(prep));
  if (two_engines) {
    // The other engine's predictors (its own learned fit), when it has used trials.
    const std::size_t other = 1 - primary;
    std::optional<Prepared> other_prep;
    if (std::any_of(by_engine[other].trials.begin(), by_engine[other].trials.end(), usedTrial))
      other_prep = prepare(by_engine[other], opt);
    std::array<const Prepared*, 2> preps{};
    preps[primary] = &prep;
    preps[other] = other_prep ? &*other_prep : nullptr;
    const EnginePairs ep = pairEngines({&by_engine[0], &by_engine[1]}, preps);
    EngineComparison cmp;
    cmp.engines = ep.names;
    rep.tables.push_back(enginesTable({&by_engine[0], &by_engine[1]}, rep.engine));
    rep.tables.push_back(engineHeadlineTable(preps, ep.names, opt, &cmp));
    rep.tables.push_back(engineOutcomesTable(ep));
    rep.tables.push_back(engineAgreementTable(ep, opt, &cmp));
    rep.tables.push_back(engineBlandAltmanTable(ep));
    rep.tables.push_back(engineWrenchTable(ep, opt));
    rep.tables.push_back(engineAucTable(ep, preps, opt, &cmp));
    rep.tables.push_back(engineDisagreementsTable(ep, opt, &rep.engine_snapshots));
    rep.tables.push_back(enginePairsTable(ep));
    rep.engines = cmp;
  }
  rep.verdict = verdictSentences(rep, test, *std::find_if(selections.begin(), selections.end(),
                                                          [](const Selection& s) { return s.predictor == "quality"; }));
  return rep;
}

}  // namespace gripsim::report
