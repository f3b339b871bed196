// The report's criteria tables: every criterion's discrimination (within shapes first), the
// codes, the trials' outcomes, the two labels, the in-plane resistance and the wrench space.
#include "report_internal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "gripsim/analysis.hpp"

namespace gripsim::report::detail {

namespace {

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

}  // namespace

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

namespace {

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
    return detail::mean(v);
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

}  // namespace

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

}  // namespace gripsim::report::detail
