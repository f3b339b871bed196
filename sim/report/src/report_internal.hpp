// The report's own vocabulary, shared by its sources and by no other room (sim/README.md): the
// used trials grouped by shape and configuration, the predictors, the selection per shape, and
// the table functions of each section, one source file per section in page order:
//   report_prepare.cpp    the trials grouped, the learned fit, the predictors and their statistics
//   report_criteria.cpp   criteria, legend, outcomes, labels, resistance, the wrench space
//   report_selection.cpp  selection, baselines, calibration and the learned weights
//   report_shapes.cpp     conditions, measures, curves, configurations, shapes, gallery, status
//   report_engines.cpp    the Two engines section
//   report_verdict.cpp    the page's verdict in sentences
//   report.cpp            computeReport: the tables in page order
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gripsim/report/learned_model.hpp"
#include "gripsim/report/report.hpp"
#include "gripsim/report/report_stats.hpp"
#include "gripsim/units.hpp"

namespace gripsim::report::detail {

using campaign::TrialRecord;

// ---- Small helpers (report_prepare.cpp) ----

double mean(const std::vector<double>& v);
// The median of the finite values (NaN when there is none).
double median(std::vector<double> v);
// A file-name-safe form of a shape's name (a built-in name, or a path as written).
std::string fileStem(const std::string& shape);
// Fixed digits, "-" for NaN.
std::string fmt(double x, int digits = 3);
// A trial's conditions as table columns (physics::conditionColumns: mu ... seed, the seed as text)
// appended to a header or a row.
void addConditionColumns(std::vector<std::string>& columns);
void addConditionCells(std::vector<ReportCell>& row, const physics::TrialConditions& c);

// ---- The trials and the predictors (report_prepare.cpp) ----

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

// The learned weights (thesis 7.3.1): fitted on every used trial, evaluated by nested
// leave-one-shape-out (learned_model.hpp).
struct Models {
  bool fitted = false;            // false below kMinLearnShapes or kMinLearnOutcome: `note` says why
  std::string note;
  LearnedFit fit;
  std::vector<double> learned_p;  // in-sample probability of the final model, per used trial (NaN unfitted)
  std::vector<double> learned_cv; // nested leave-one-shape-out probability (NaN unfitted)
};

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

// A predictor's mean value per configuration (NaN when none of its trials has one).
std::vector<double> configValues(const Predictor& p, const Grouping& g);
WithinShapes withinShapes(const Predictor& p, const std::vector<double>& config_value, const Grouping& g,
                          const std::vector<int>& y);
// which: "" or the engine's name and a space, for the message of a store of several engines.
Prepared prepare(const ReportData& data, const ReportOptions& opt, const std::string& which = "");
// Discrimination of one predictor over every shape, with 95% bootstrap intervals over shapes.
PredictorStats predictorStats(const Predictor& p, const Prepared& prep, const ReportOptions& opt);

// ---- The criteria tables (report_criteria.cpp) ----

ReportTable criteriaTable(const Prepared& prep, const Report& rep, const ReportOptions& opt);
ReportTable criteriaDetailTable(const Prepared& prep, const Report& rep, const ReportOptions& opt);
ReportTable criteriaLegendTable();
ReportTable outcomesTable(const ReportData& data);
ReportTable labelsTable(const Report& rep, const ReportOptions& opt);
ReportTable resistanceTable(const Report& rep, const ReportOptions& opt);
ReportTable wrenchTable(const Prepared& prep, const ReportOptions& opt);

// ---- Selection, baselines and the learned weights (report_selection.cpp) ----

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

// A learned weight per sd of its criterion below this prints as 0.000: no sign to warn about.
constexpr double kWeightRounding = 5e-4;

std::optional<ShapeSelection> selectOnShape(const Predictor& p, const std::vector<double>& cv, const Grouping& g,
                                            int s, int top_k);
// Per shape, the top-1 and top-k grips of each baseline predictor against a random one.
std::vector<Selection> selectPerShape(const Prepared& prep, const ReportOptions& opt);
SelectionTest learnedSelectionTest(const std::vector<Selection>& selections, const ReportOptions& opt);
ReportTable selectionTable(const Prepared& prep, const std::vector<Selection>& selections);
ReportTable selectionSummaryTable(const std::vector<Selection>& selections, const ReportOptions& opt);
ReportTable learnedSelectionTable(const SelectionTest& test, const Prepared& prep, const ReportOptions& opt);
ReportTable selectionShapesTable(const Prepared& prep, const std::vector<Selection>& selections,
                                 const ReportOptions& opt);
ReportTable baselinesTable(const Report& rep, const std::vector<Selection>& selections);
ReportTable calibrationTable(const Prepared& prep);
ReportTable reliabilityTable(const Prepared& prep);
ReportTable learnedWeightsTable(const Prepared& prep);
ReportTable learnedFoldsTable(const Prepared& prep);

// ---- Conditions, measures, curves, shapes, gallery (report_shapes.cpp) ----

ReportTable conditionsTable(const Prepared& prep, const ReportOptions& opt);
ReportTable measuresTable(const Prepared& prep);
ReportTable rocTable(const Prepared& prep);
ReportTable prTable(const Prepared& prep);
ReportTable configurationsTable(const Prepared& prep);
ReportTable shapesTable(const Prepared& prep, const ReportData& data, const ReportOptions& opt);
ReportTable galleryTable(const Prepared& prep, std::vector<GalleryGrip>* gallery);
ReportTable statusTable(const Prepared& prep);

// ---- Two engines (report_engines.cpp) ----

// The store's trials of one engine, as report data of their own.
ReportData engineData(const ReportData& data, physics::EngineKind e);
// One engine's trials, under its name.
struct EngineTrials {
  std::string name;
  ReportData data;
};
// The pairs (i, j), i < j, of n engines, in order: (0, 1), (0, 2), ..., (1, 2), ...
std::vector<std::pair<std::size_t, std::size_t>> enginePairIndices(std::size_t n);
// The Two engines section's tables appended to rep.tables, rep.engine_pairs and
// rep.engine_snapshots set: engines[k] the trials of the store's engine k (two or more, in
// registry order), prep the prepared trials of engines[primary].
void addEngineSection(Report& rep, const std::vector<EngineTrials>& engines, std::size_t primary, const Prepared& prep,
                      const ReportOptions& opt);

// ---- The verdict (report_verdict.cpp) ----

// Plain sentences from the figures of the tables, the page's top.
std::vector<std::string> verdictSentences(const Report& rep, const SelectionTest& test, const Selection& by_sum);

}  // namespace gripsim::report::detail
