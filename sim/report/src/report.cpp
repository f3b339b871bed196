// The criterion-versus-success report (docs/design.md §Report): tables from a campaign database.
// The question is the thesis's open one (section 7.2): do its criteria predict which grips hold?
// computeReport puts the tables in page order; each section's tables are in their own source
// (report_internal.hpp lists them).
#include "gripsim/report/report.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "gripsim/error.hpp"
#include "gripsim/format.hpp"
#include "gripsim/physics/engine.hpp"
#include "report_internal.hpp"

namespace gripsim::report {
namespace {

using namespace detail;

// The counts of the primary engine's trials and the learned fit's summary (weights.json, the
// warnings of negative weights).
void summarise(Report& rep, const Prepared& prep, const ReportData& data, const ReportOptions& opt) {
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
}

// The one engine's tables in page order; the selection feeds the baselines and both selection tables.
void addTables(Report& rep, const Prepared& prep, const ReportData& data, const std::vector<Selection>& selections,
               const SelectionTest& test, const ReportOptions& opt) {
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
}

}  // namespace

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

const std::vector<std::string>& engineSectionTableNames() {
  static const std::vector<std::string> names{"engines",     "engines_headline", "engines_outcomes", "engines_agreement",
                                              "engines_bland_altman", "engines_wrench", "engines_auc", "engines_disagreements",
                                              "engines_pairs"};
  return names;
}

bool inEngineSection(const std::string& table) {
  return table == "engines" || table.compare(0, std::string("engines_").size(), "engines_") == 0;
}

Report computeReport(const ReportData& all, const ReportOptions& opt) {
  Report rep;
  rep.db_path = all.db_path;
  rep.campaign = all.campaign;
  // One engine's trials for every table but the Two engines section: never pooled.
  std::vector<EngineTrials> by_engine;  // the registry's engines whose trials the store holds
  std::string present;
  for (const auto& e : physics::engineRegistry()) {
    ReportData d = engineData(all, e.kind);
    if (d.trials.empty()) continue;
    rep.engine_trials.emplace_back(e.name, static_cast<long>(d.trials.size()));
    present += (present.empty() ? "" : ", ") + rep.engine_trials.back().first;
    by_engine.push_back({e.name, std::move(d)});
  }
  rep.engine = opt.engine               ? physics::engineName(*opt.engine)
               : by_engine.empty()      ? physics::engineRegistry().front().name
                                        : by_engine.front().name;
  const auto primary = std::find_if(by_engine.begin(), by_engine.end(),
                                    [&](const EngineTrials& e) { return e.name == rep.engine; });
  if (primary == by_engine.end())
    throw InputError(all.db_path, "holds no " + rep.engine + " trials (its engines: " + present + ")");
  const ReportData& data = primary->data;
  const bool several_engines = by_engine.size() > 1;
  rep.trials = static_cast<long>(data.trials.size());
  const Prepared prep = prepare(data, opt, several_engines ? rep.engine + " " : "");
  summarise(rep, prep, data, opt);

  const std::vector<Selection> selections = selectPerShape(prep, opt);
  const SelectionTest test = learnedSelectionTest(selections, opt);
  addTables(rep, prep, data, selections, test, opt);
  if (several_engines)
    addEngineSection(rep, by_engine, static_cast<std::size_t>(primary - by_engine.begin()), prep, opt);
  rep.verdict = verdictSentences(rep, test, *std::find_if(selections.begin(), selections.end(),
                                                          [](const Selection& s) { return s.predictor == "quality"; }));
  return rep;
}

}  // namespace gripsim::report
