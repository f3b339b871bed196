// The criterion-versus-success report (issue 7): tables from a campaign database. The
// question is the thesis's open one (section 7.2): do its criteria predict which grips hold?
#include "gripsim/report/report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <optional>

#include "gripsim/analysis.hpp"
#include "gripsim/error.hpp"
#include "gripsim/format.hpp"
#include "gripsim/report/learned_model.hpp"
#include "gripsim/report/report_stats.hpp"

namespace gripsim::report {
namespace {

using campaign::TrialRecord;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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
  LearnedFit fit;
  std::vector<double> learned_p;  // in-sample probability of the final model, per used trial
  std::vector<double> learned_cv; // nested leave-one-shape-out probability (NaN with < 3 shapes)
};

Models fitModels(const std::vector<const TrialRecord*>& used, const Grouping& g, const std::vector<int>& y,
                 const ReportOptions& opt) {
  const std::size_t n = used.size();
  Eigen::MatrixXd features(static_cast<Eigen::Index>(n), kNumQualityCriteria);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < kNumQualityCriteria; ++k)
      features(static_cast<Eigen::Index>(i), k) = used[i]->trial.criteria[static_cast<std::size_t>(k)];
  LearnedModelOptions lo;
  lo.nonneg = opt.nonneg_weights;
  Models m;
  m.fit = fitLearnedWeights(features, y, g.shape_of, static_cast<int>(g.shape_names.size()), lo);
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

Prepared prepare(const ReportData& data, const ReportOptions& opt) {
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
    throw InputError(data.db_path, "no trial succeeded or failed (" + std::to_string(p.unstable) + " unstable, " +
                                       std::to_string(p.errors) + " errors): nothing to report");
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
  // The same seed for every predictor: the replicates draw the same shapes (paired).
  std::vector<double> aps, rhos, aucs_held, forces, torques;
  const auto replicate = [&](const std::vector<int>& drawn) {
    const Discrimination b = discriminate(p, cv, g, prep.y, prep.y_held, drawn);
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
  return ps;
}

// ---- The tables, in the report's order ----

std::string signNote(const ReportOptions& opt) {
  return "Lower criterion values count as better (the thesis's convention), except epsilon and the learned "
         "probability (higher is better): AUC > 0.5 and Spearman > 0 mean that better values go with success. "
         "Spearman is over configurations (predictor against the configuration's success rate); AUC and average "
         "precision over trials. Intervals: 95% percentile bootstrap over shapes (" +
         std::to_string(opt.bootstrap) + " replicates, seed " + std::to_string(opt.seed) + ").";
}

// criteria.csv: the headline discrimination of every criterion row (not c1_c3).
ReportTable criteriaTable(const Prepared& prep, const Report& rep, const ReportOptions& opt) {
  ReportTable t{"criteria", "Criteria against success", signNote(opt),
                {"criterion", "auc", "auc_lo", "auc_hi", "average_precision", "spearman"}, {}};
  for (std::size_t k = 0; k < prep.criteria_rows; ++k) {
    const auto& p = rep.predictors[k];
    t.rows.push_back({p.name, p.auc, p.auc_lo, p.auc_hi, p.average_precision, p.spearman});
  }
  return t;
}

ReportTable criteriaDetailTable(const Prepared& prep, const Report& rep, const ReportOptions& opt) {
  ReportTable t{"criteria_detail", "Criteria against success, with counts and every interval", signNote(opt),
                {"criterion", "better", "n_trials", "n_success", "n_configs", "auc", "auc_lo", "auc_hi",
                 "average_precision", "ap_lo", "ap_hi", "spearman", "spearman_lo", "spearman_hi"},
                {}};
  for (std::size_t k = 0; k < prep.criteria_rows; ++k) {
    const auto& p = rep.predictors[k];
    t.rows.push_back({p.name, p.higher_better ? "higher" : "lower", p.n_trials, p.n_success, p.n_configs, p.auc,
                      p.auc_lo, p.auc_hi, p.average_precision, p.ap_lo, p.ap_hi, p.spearman, p.spearman_lo,
                      p.spearman_hi});
  }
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

// The predictors of the baselines, selection and ROC tables, in their rows' order.
constexpr std::array<const char*, 6> kBaselines{"quality", "epsilon", "c1", "c1_c3", "grasp_quality", "learned"};

// Selection on one shape: its configurations ordered by a predictor, best first.
struct ShapeSelection {
  int shape = 0, n_configs = 0, k = 0;
  double random_rate = 0, top1_rate = 0, topk_rate = 0, precision_at_k = 0;
};
struct Selection {
  std::string predictor;
  std::vector<ShapeSelection> shapes;  // the shapes on which the predictor has a value
  double meanOverShapes(double ShapeSelection::*rate) const {
    std::vector<double> v;
    for (const auto& s : shapes) v.push_back(s.*rate);
    return mean(v);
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
    "For each shape, its configurations ordered by the predictor (best first): the success rate of "
    "the best one (top1), the mean success rate of the best k (topk), the mean over all tried "
    "configurations (what a random pick of them gets), and precision at k (the share of the best k "
    "whose success rate is at least 0.5).";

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
  ReportTable t{"selection_summary", "Selection, mean over shapes", kSelectionNote,
                {"predictor", "n_shapes", "k", "random_rate", "top1_rate", "topk_rate", "precision_at_k"}, {}};
  for (const auto& sel : selections)
    t.rows.push_back({sel.predictor, static_cast<int>(sel.shapes.size()), opt.top_k,
                      sel.meanOverShapes(&ShapeSelection::random_rate),
                      sel.meanOverShapes(&ShapeSelection::top1_rate),
                      sel.meanOverShapes(&ShapeSelection::topk_rate),
                      sel.meanOverShapes(&ShapeSelection::precision_at_k)});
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

// The merged quality against epsilon, C1 alone and C1 with C3, with a paired bootstrap difference.
ReportTable baselinesTable(const Report& rep, const std::vector<Selection>& selections) {
  const PredictorStats& q = *rep.predictor("quality");
  ReportTable t{"baselines", "Baselines",
                "The thesis's merged ten-criteria quality against the Ferrari-Canny epsilon, C1 alone and C1 + C3 "
                "(the criteria of the system before the thesis). delta_auc = AUC(quality) - AUC(predictor), with a "
                "paired bootstrap interval over shapes; top1_rate from the selection summary.",
                {"predictor", "n_trials", "auc", "auc_lo", "auc_hi", "average_precision", "spearman", "top1_rate",
                 "delta_auc", "delta_lo", "delta_hi"},
                {}};
  for (const auto& sel : selections) {
    const PredictorStats& p = *rep.predictor(sel.predictor);
    std::vector<double> diff;
    for (std::size_t r = 0; r < p.auc_replicates.size() && r < q.auc_replicates.size(); ++r)
      diff.push_back(q.auc_replicates[r] - p.auc_replicates[r]);
    const auto ci = stats::percentileInterval(diff);
    t.rows.push_back({sel.predictor, p.n_trials, p.auc, p.auc_lo, p.auc_hi, p.average_precision, p.spearman,
                      sel.meanOverShapes(&ShapeSelection::top1_rate), q.auc - p.auc, ci.lo, ci.hi});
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
  if (m.fit.validated) {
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
  const bool cv = prep.models.fit.validated;
  ReportTable t{"reliability", "Reliability diagram of the learned probability",
                std::to_string(kReliabilityBins) + " bins of equal count of the trials ordered by the learned "
                "probability (" + std::string(cv ? "nested leave-one-shape-out" : "in-sample: fewer than three shapes") +
                "): the range and mean of the prediction against the observed clean rate (a calibrated model lies "
                "on the diagonal).",
                {"model", "bin", "p_lo", "p_hi", "n_trials", "mean_predicted", "observed_rate"},
                {}};
  const auto bins = stats::reliability(cv ? prep.models.learned_cv : prep.models.learned_p, prep.y, kReliabilityBins);
  const std::string model = cv ? "learned (nested leave-one-shape-out)" : "learned (in-sample)";
  for (std::size_t b = 0; b < bins.size(); ++b)
    t.rows.push_back({model, static_cast<int>(b + 1), bins[b].p_lo, bins[b].p_hi, bins[b].n, bins[b].mean_predicted,
                      bins[b].observed_rate});
  return t;
}

// The learned weights (thesis 7.3.1): what weights.json holds.
ReportTable learnedWeightsTable(const Prepared& prep) {
  const LearnedFit& fit = prep.models.fit;
  ReportTable t{"learned_weights", "Learned weights",
                "P(clean) = 1 / (1 + exp(-(intercept - sum of weight x transformed criterion))), L2-regularised "
                "logistic regression on every used trial. Each criterion is bounded first: clip = min(x, clip_at), "
                "log1p_clip = log(1 + min(x, clip_at)), clip_at the criterion's percentile over the trials. "
                "Transform, percentile and penalty: " + choiceText(fit.choice) +
                (fit.validated ? ", chosen by the best leave-one-shape-out AUC (" + fmt(fit.choice_loso_auc) +
                                     ") over a grid of both transforms, the 90th and 99th percentiles and penalties "
                                     "0.1 to 10000"
                               : " (fewer than three shapes: no validation, the default)") +
                ". weight: per unit of the transformed criterion; weight_per_sd: per standard deviation (sd) of it "
                "over the trials, comparable between criteria. The thesis's plain sum is one weight per unit of "
                "every raw criterion. Every criterion is lower-is-better, so a weight should be positive; a "
                "negative one is marked (warning: the fit rewards a worse value). " +
                "Its honest performance is the nested leave-one-shape-out row of the calibration table.",
                {"criterion", "transform", "clip_at", "sd", "weight", "weight_per_sd", "direction"},
                {}};
  for (int k = 0; k < kNumQualityCriteria; ++k) {
    const CriterionWeight& c = fit.weights.criteria[static_cast<std::size_t>(k)];
    const double sd = fit.feature_sd[static_cast<std::size_t>(k)];
    t.rows.push_back({criterionName(k), transformName(c.transform), c.clip_at, sd, c.weight, c.weight * sd,
                      c.weight > 0 ? "lower is better" : c.weight < 0 ? "WARNING: negative" : "unused"});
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
  if (!fit.validated) {
    t.note = "Fewer than three shapes: no nested validation.";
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

// Quartiles of the overall quality over the used trials (quartile 0: the best, lowest values).
struct QualityQuartiles {
  std::vector<int> of;         // per used trial
  std::vector<double> lo, hi;  // per quartile: its range of quality
};

QualityQuartiles qualityQuartiles(const Prepared& prep) {
  std::vector<double> qs;
  for (const auto* t : prep.used) qs.push_back(t->trial.quality);
  std::vector<double> sorted = qs;
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> cuts;
  for (int q = 1; q < 4; ++q) cuts.push_back(sorted[(sorted.size() - 1) * static_cast<std::size_t>(q) / 4]);
  QualityQuartiles out{std::vector<int>(prep.n()), std::vector<double>(4, kNaN), std::vector<double>(4, kNaN)};
  for (std::size_t i = 0; i < prep.n(); ++i) {
    int q = 0;
    while (q < 3 && qs[i] > cuts[static_cast<std::size_t>(q)]) ++q;
    out.of[i] = q;
    auto& lo = out.lo[static_cast<std::size_t>(q)];
    auto& hi = out.hi[static_cast<std::size_t>(q)];
    lo = std::isnan(lo) ? qs[i] : std::min(lo, qs[i]);
    hi = std::isnan(hi) ? qs[i] : std::max(hi, qs[i]);
  }
  return out;
}

// Success rate against friction, weight and positioning error, per quality quartile (thesis 5.4).
ReportTable conditionsTable(const Prepared& prep) {
  const QualityQuartiles quartile = qualityQuartiles(prep);
  ReportTable t{"conditions", "Conditions",
                "Success rate against friction coefficient, weight index and palm positioning error, per quartile "
                "of the overall quality over the trials (quartile 1 = best quality). The thesis (5.4) expects "
                "better quality to hold up under worse conditions.",
                {"condition", "value_lo", "value_hi", "quality_quartile", "quality_lo", "quality_hi", "n_trials",
                 "n_success", "success_rate"},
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
        long cnt = 0, ok = 0;
        for (std::size_t i = 0; i < prep.n(); ++i) {
          const double v = prep.used[i]->trial.conditions.*member;
          const bool in = v >= bins[b].first && (v <= bins[b].second) && (b == 0 || v > bins[b - 1].second);
          if (in && quartile.of[i] == q) {
            ++cnt;
            ok += prep.y[i];
          }
        }
        if (cnt == 0) continue;
        t.rows.push_back({cname, bins[b].first, bins[b].second, q + 1, quartile.lo[static_cast<std::size_t>(q)],
                          quartile.hi[static_cast<std::size_t>(q)], cnt, ok,
                          static_cast<double>(ok) / static_cast<double>(cnt)});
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

ReportTable shapesTable(const Prepared& prep, const ReportData& data) {
  const Grouping& g = prep.g;
  ReportTable t{"shapes", "Shapes", "Trials per shape (unstable and failed-to-run trials counted apart).",
                {"shape", "n_configs", "n_trials", "n_success", "success_rate", "n_unstable", "n_error"},
                {}};
  std::map<std::string, std::pair<long, long>> left_out;
  for (const auto& tr : data.trials) {
    const std::string status = campaign::storedStatus(tr);
    if (status == "unstable") left_out[tr.trial.key.shape].first += 1;
    else if (status != "success" && status != "failure") left_out[tr.trial.key.shape].second += 1;
  }
  for (int s = 0; s < prep.shapes(); ++s) {
    long ok = 0;
    for (int i : g.shape_trials[static_cast<std::size_t>(s)]) ok += prep.y[static_cast<std::size_t>(i)];
    const long cnt = static_cast<long>(g.shape_trials[static_cast<std::size_t>(s)].size());
    const auto& lo = left_out[g.shape_names[static_cast<std::size_t>(s)]];
    t.rows.push_back({g.shape_names[static_cast<std::size_t>(s)],
                      static_cast<int>(g.shape_configs[static_cast<std::size_t>(s)].size()), cnt, ok,
                      static_cast<double>(ok) / static_cast<double>(cnt), lo.first, lo.second});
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

Report computeReport(const ReportData& data, const ReportOptions& opt) {
  Report rep;
  rep.db_path = data.db_path;
  rep.campaign = data.campaign;
  rep.trials = static_cast<long>(data.trials.size());
  const Prepared prep = prepare(data, opt);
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
  rep.learned = fit.weights;
  rep.learned.campaign = data.campaign;
  auto& v = rep.learned.validation;
  v.emplace_back("n_trials", static_cast<double>(prep.n()));
  v.emplace_back("n_shapes", static_cast<double>(prep.shapes()));
  v.emplace_back("penalty", fit.choice.penalty);
  v.emplace_back("sum_auc", rep.predictor("quality")->auc);
  v.emplace_back("in_sample_auc", stats::rocAuc(prep.models.learned_p, prep.y));
  if (fit.validated) {
    v.emplace_back("choice_loso_auc", fit.choice_loso_auc);
    v.emplace_back("nested_loso_auc", stats::rocAuc(prep.models.learned_cv, prep.y));
    v.emplace_back("nested_loso_brier", stats::brierScore(prep.models.learned_cv, prep.y));
    v.emplace_back("nested_loso_log_loss", stats::logLoss(prep.models.learned_cv, prep.y));
  }
  for (int k = 0; k < kNumQualityCriteria; ++k)
    if (const double w = fit.weights.criteria[static_cast<std::size_t>(k)].weight; w < 0)
      rep.warnings.push_back(std::string("the learned weight of ") + criterionName(k) + " is negative (" +
                             formatSignificant(w, 3) + "): the fit rewards a worse " + criterionName(k) +
                             " (report --nonneg-weights constrains the weights to >= 0)");

  // The tables in page order; the selection feeds the baselines and both selection tables.
  const std::vector<Selection> selections = selectPerShape(prep, opt);
  rep.tables.push_back(criteriaTable(prep, rep, opt));
  rep.tables.push_back(criteriaDetailTable(prep, rep, opt));
  rep.tables.push_back(outcomesTable(data));
  rep.tables.push_back(labelsTable(rep, opt));
  rep.tables.push_back(resistanceTable(rep, opt));
  rep.tables.push_back(baselinesTable(rep, selections));
  rep.tables.push_back(selectionSummaryTable(selections, opt));
  rep.tables.push_back(selectionShapesTable(prep, selections, opt));
  rep.tables.push_back(selectionTable(prep, selections));
  rep.tables.push_back(calibrationTable(prep));
  rep.tables.push_back(reliabilityTable(prep));
  rep.tables.push_back(learnedWeightsTable(prep));
  rep.tables.push_back(learnedFoldsTable(prep));
  rep.tables.push_back(conditionsTable(prep));
  rep.tables.push_back(measuresTable(prep));
  rep.tables.push_back(rocTable(prep));
  rep.tables.push_back(configurationsTable(prep));
  rep.tables.push_back(shapesTable(prep, data));
  rep.tables.push_back(statusTable(prep));
  return rep;
}

}  // namespace gripsim::report
