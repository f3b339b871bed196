// The criterion-versus-success report (docs/design.md §Report): does the thesis's ranking predict
// which grips really hold? Reads a campaign database, computes the tables (discrimination of
// every criterion under the clean and the held-or-clean label, in-plane resistance, outcomes,
// baselines, selection, calibration, conditions, learned weights, measures) over the trials of
// one engine, and, for a store whose trials several engines ran, the Two engines section over
// each pair of them (label agreement, Bland-Altman limits of the measures, every predictor's
// AUC under each engine, the largest disagreements); writes them as CSV, a Markdown summary and an HTML page with matplotlib
// plots beside it.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "gripsim/campaign/campaign_store.hpp"
#include "gripsim/criteria.hpp"
#include "gripsim/learned_weights.hpp"
#include "gripsim/units.hpp"

namespace gripsim::report {

struct ReportData {
  std::string db_path, campaign;
  std::vector<campaign::TrialRecord> trials;  // every stored trial, in trial-key order
};

// Reads the trials of a gripsim campaign database. Throws InputError(db_path, ...) for a
// missing file, a foreign or corrupt database ("not a gripsim campaign database") and a
// database without trials.
ReportData loadReportData(const std::string& db_path);

// Below these the data are stated, not fitted: no learned weights with fewer shapes or fewer
// trials of either outcome (a fit there is an artefact of one shape or of separability), and a
// bootstrap over fewer shapes than kMinBootstrapShapes draws the same few shapes again and again.
constexpr int kMinLearnShapes = 5;
constexpr long kMinLearnOutcome = 20;  // clean trials and not-clean trials, each
constexpr int kMinBootstrapShapes = 5;

struct ReportOptions {
  // The engine whose trials every table but the Two engines section uses; none: the first
  // engine of the registry (physics::engineRegistry(), Bullet first) whose trials the store
  // holds. Engines are never pooled.
  std::optional<physics::EngineKind> engine;
  int disagreements = 20;         // trials listed in engines_disagreements
  int bootstrap = 1000;           // bootstrap replicates (resampling shapes)
  std::uint64_t seed = 1;         // of the bootstrap's generator
  int top_k = 3;                  // k of the selection table and of precision at k
  bool nonneg_weights = false;    // learned weights constrained to >= 0 (learned_model.hpp)
  bool plots = true;              // run the plotting script
  std::string python;             // interpreter of the plotting script (default /usr/bin/python3)
  std::string plot_script;        // default: sim/report/report_plots.py of this source tree
};

// A cell of a report table: text, or a number (NaN: empty in CSV, "-" in the pages).
struct ReportCell {
  ReportCell(std::string t) : text(std::move(t)) {}
  ReportCell(const char* t) : text(t) {}
  ReportCell(double x) : number(x), numeric(true) {}
  ReportCell(int x) : number(x), numeric(true), integer(true) {}
  ReportCell(long x) : number(static_cast<double>(x)), numeric(true), integer(true) {}
  std::string text;
  double number = 0;
  bool numeric = false, integer = false;
};

struct ReportTable {
  std::string name;    // DIR/<name>.csv
  std::string title;   // section heading
  std::string note;    // one paragraph: what the rows are, the sign convention
  std::vector<std::string> columns;
  std::vector<std::vector<ReportCell>> rows;
  int page_rows = 60;  // rows shown in the HTML page (all are in the CSV)
};

// What one predictor predicts: success (the clean label, stored as success), held-or-clean,
// and the in-plane resistance. Every interval comes from the same bootstrap draws of shapes.
struct PredictorStats {
  std::string name;          // "c1" ... "g2", "quality", "grasp_quality", "epsilon", "learned", "c1_c3"
  bool higher_better = false;
  long n_trials = 0, n_success = 0;
  int n_configs = 0;
  // Within shapes, the selector's question (which grip of one object holds?): the AUC over the
  // pairs of trials of the same shape only, pairs weighted (the shapes' Mann-Whitney counts
  // summed), and the mean over shapes of the Spearman of each shape's configurations (values
  // against success rates; shapes with at least three configurations and a defined rho).
  int n_shapes_both = 0;      // shapes whose trials with a value are both clean and not clean
  int n_spearman_shapes = 0;  // shapes in spearman_within
  double auc_within = kNaN, auc_within_lo = kNaN, auc_within_hi = kNaN;
  double spearman_within = kNaN, spearman_within_lo = kNaN, spearman_within_hi = kNaN;  // oriented
  std::vector<double> within_replicates;  // paired across predictors
  std::string why_undefined;              // in words, when an AUC is undefined; "" otherwise
  // Pooled over shapes (mixes how hard a shape is with how its grips rank).
  double auc = 0, auc_lo = 0, auc_hi = 0;
  double average_precision = 0, ap_lo = 0, ap_hi = 0;
  double spearman = 0, spearman_lo = 0, spearman_hi = 0;  // oriented: > 0 means predictive
  std::vector<double> auc_replicates;                     // paired across predictors
  // Under the held-or-clean label (outcome clean or held).
  long n_held = 0;
  double auc_held = kNaN, auc_held_lo = kNaN, auc_held_hi = kNaN;
  // Spearman of the raw value (not oriented: a lower-is-better predictor of resistance is
  // negative) with resisted_force_n and resisted_torque_nmm, over the held-or-clean trials
  // where the value and both are finite.
  long n_resisted = 0;
  double spearman_force = kNaN, force_lo = kNaN, force_hi = kNaN;
  double spearman_torque = kNaN, torque_lo = kNaN, torque_hi = kNaN;
};

// The Two engines section's headline of one pair of engines (in registry order: Bullet
// first; differences the second minus the first).
struct EngineComparison {
  std::array<std::string, 2> engines;  // "bullet", "mujoco"
  std::string tables;                  // the pair's tables: <section name><tables> (report_engines.cpp)
  long pairs = 0;                      // trials both engines ran, both used (not unstable, not errors)
  double clean_agreement = kNaN, clean_kappa = kNaN, clean_kappa_lo = kNaN, clean_kappa_hi = kNaN;
  double held_agreement = kNaN, held_kappa = kNaN, held_kappa_lo = kNaN, held_kappa_hi = kNaN;
  std::array<double, 2> quality_auc{kNaN, kNaN};  // clean label, over those pairs
  double quality_delta = kNaN, quality_delta_lo = kNaN, quality_delta_hi = kNaN;
  // The merged quality's within-shape AUC over each engine's own used trials (engines_headline).
  std::array<double, 2> quality_within{kNaN, kNaN};
  double within_delta = kNaN, within_delta_lo = kNaN, within_delta_hi = kNaN;
};

// A listed disagreement's end states, as tools/engine_snapshots.py renders them.
struct EngineSnapshot {
  std::string caption;
  std::array<std::string, 2> files;  // relative to the report's folder, the pair's first engine's first
  std::string table;                 // the engines_disagreements table that lists it
  std::array<std::string, 2> engines;  // the pair's names, files' order
};

// A grip of the gallery: its 2D drawing and a rendered end of one of its trials, as
// tools/gallery.py draws and renders them (the report runs neither).
struct GalleryGrip {
  std::string shape, caption;
  std::array<std::string, 2> files;  // drawing, snapshot; relative to the report's folder
};

struct Report {
  std::string db_path, campaign;
  std::string engine;  // the engine of every table but the Two engines section
  std::vector<std::pair<std::string, long>> engine_trials;  // stored trials per engine, in registry order
  std::vector<EngineComparison> engine_pairs;  // each pair of the store's engines, in registry order
  std::vector<EngineSnapshot> engine_snapshots;  // of the engines_disagreements tables, in their order
  std::vector<GalleryGrip> gallery;               // of the gallery table, in its order
  long trials = 0, used = 0, unstable = 0, errors = 0, successes = 0;
  long held_or_clean = 0;  // used trials whose outcome is clean or held
  long resisted = 0;       // of those, the ones with a finite resisted force and torque
  int shapes = 0, configs = 0;
  std::vector<PredictorStats> predictors;  // criteria.csv's rows, then c1_c3
  std::vector<ReportTable> tables;         // in page order; criteria.csv first
  LearnedWeights learned;                  // the fitted model of weights.json, validation figures included
  bool learned_fitted = false;             // false: too few shapes or outcomes (learned_note), no weights.json
  std::string learned_note;                // why there is no learned fit
  std::vector<std::string> warnings;       // one sentence each: negative learned weights
  std::vector<std::string> verdict;        // plain sentences computed from the tables: the page's top
  bool intervals_meaningful = true;        // false below kMinBootstrapShapes shapes
  const PredictorStats* predictor(const std::string& name) const;
  const ReportTable* table(const std::string& name) const;
};

// The tables of the Two engines section, in page order: "engines" over every engine of the
// store, then the tables of each pair of engines, named as here when the store holds two
// engines and with "_<first>_<second>" appended when it holds more. A report of a store of
// one engine has none of them; the writer removes stale ones.
const std::vector<std::string>& engineSectionTableNames();
// Whether a table (by name) belongs to the Two engines section.
bool inEngineSection(const std::string& table);

// Throws InputError(db_path, ...) when the store holds no trial of opt.engine.
Report computeReport(const ReportData& data, const ReportOptions& opt);

// What writeReport did about the plots.
struct PlotOutcome {
  bool ok = false;
  std::vector<std::string> written;  // PNG file names in DIR
  std::string problem;               // why plots are missing, when !ok
};

// Writes every table as DIR/<name>.csv, then the plots (DIR/*.png through the plotting
// script; failure is reported, not fatal), then DIR/summary.md and DIR/index.html.
// Throws InputError(out_dir, ...) when DIR cannot be written.
PlotOutcome writeReport(const Report& report, const std::string& out_dir, const ReportOptions& opt);

}  // namespace gripsim::report
