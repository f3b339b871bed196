// The report's data: the used trials grouped by shape and configuration, the learned fit, the
// predictors and each one's discrimination with its bootstrap intervals over shapes; and the small
// helpers every section shares.
#include "report_internal.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>

#include "gripsim/analysis.hpp"
#include "gripsim/error.hpp"
#include "gripsim/format.hpp"
#include "gripsim/physics/trial_fields.hpp"

namespace gripsim::report::detail {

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

namespace {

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

}  // namespace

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

namespace {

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

}  // namespace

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

std::string fmt(double x, int digits) { return std::isfinite(x) ? formatFixed(x, digits) : "-"; }

void addConditionColumns(std::vector<std::string>& columns) {
  for (const auto& f : physics::conditionColumns()) columns.push_back(f.name);
}

void addConditionCells(std::vector<ReportCell>& row, const physics::TrialConditions& c) {
  for (const auto& f : physics::conditionColumns()) {
    const CellValue v = f.get(c);
    if (f.type == physics::FieldType::Real) row.emplace_back(std::get<double>(v));
    else row.emplace_back(std::to_string(static_cast<std::uint64_t>(std::get<long long>(v))));  // the seed
  }
}

namespace {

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

}  // namespace

// which: "" or the engine's name and a space, for the message of a store of several engines.
Prepared prepare(const ReportData& data, const ReportOptions& opt, const std::string& which) {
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

namespace {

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

}  // namespace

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

}  // namespace gripsim::report::detail
