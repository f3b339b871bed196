// The criterion-versus-success report on a synthetic campaign database, written through the
// campaign store, where success is a known function of one criterion (c3): the report must
// recover it, its AUC must agree with an independent pair count, and bad databases must get
// a clear one-line error through the command.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <regex>
#include <sstream>

#include "gripsim/analysis.hpp"
#include "gripsim/error.hpp"
#include "gripsim/campaign/campaign_store.hpp"
#include "gripsim/io/weights_file.hpp"
#include "gripsim/report/report.hpp"
#include "temp_dir.hpp"
#include "file_util.hpp"

using namespace gripsim;
using namespace gripsim::physics;
using namespace gripsim::campaign;
using namespace gripsim::report;
using gripsim::physics::EngineKind;
namespace fs = std::filesystem;

namespace {

fs::path tempDir(const std::string& name) {
  const fs::path d = gripsim::testing::processTempDir() / "report" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

StoreMeta syntheticMeta() {
  StoreMeta m;
  m.definition = "synthetic";
  m.version = "gripsim test";
  m.selection = "mu=0.4";
  m.campaign = "synthetic";
  m.shard = "1/1";
  return m;
}

// 8 shapes x 12 configurations x 10 trials. Criteria drawn per configuration; a trial
// succeeds (clean) when c3 plus small noise is below 0.5 (so c3 predicts, c5 does not), else
// it is dropped; every 23rd trial is unstable; epsilon is stored for two configurations in
// three. No trial is held, and none has a resisted force (the disturbance phase was off).
std::vector<TrialRecord> syntheticRecords() {
  std::mt19937_64 gen(2026);
  std::uniform_real_distribution<double> u;
  std::normal_distribution<double> noise(0, 0.05);
  std::vector<TrialRecord> out;
  int count = 0;
  for (int s = 0; s < 8; ++s)
    for (int c = 0; c < 12; ++c) {
      CriteriaValues v{};
      for (auto& x : v) x = u(gen);
      double quality = 0, grasp = 0;
      for (int k = 0; k < 10; ++k) quality += v[static_cast<std::size_t>(k)];
      for (int k = S1; k <= G2; ++k) grasp += v[static_cast<std::size_t>(k)];
      for (int t = 0; t < 10; ++t) {
        TrialRecord r;
        r.trial.key = {"shape" + std::to_string(s), c, t % 5, t / 5};
        r.trial.rank = c + 1;
        r.trial.grasp_id = c;
        r.trial.criteria = v;
        r.trial.quality = quality;
        r.trial.grasp_quality = grasp;
        if (c % 3 != 0) r.trial.epsilon = u(gen);
        r.trial.conditions.mu = 0.3 + 0.2 * (t % 5);
        r.trial.conditions.weight = 1 + t / 5;
        r.trial.conditions.pos_error_mm = 1;
        r.trial.conditions.seed = static_cast<std::uint64_t>(++count);
        const bool ok = v[C3] + noise(gen) < 0.5;
        r.result.status = count % 23 == 0 ? TrialStatus::Unstable : ok ? TrialStatus::Success : TrialStatus::Failure;
        r.result.success = r.result.status == TrialStatus::Success;
        r.result.outcome = count % 23 == 0 ? TrialOutcome::Unstable : ok ? TrialOutcome::Clean : TrialOutcome::Dropped;
        r.result.com_displacement_grasp_mm = 10 * v[C3] + u(gen);
        r.result.finger_slide_mm = {u(gen), u(gen), u(gen)};
        r.result.contact_force_n = {1, 2, 3};
        out.push_back(r);
      }
    }
  return out;
}

std::string syntheticDb(const fs::path& dir) {
  const std::string db = (dir / "synthetic.db").string();
  CampaignStore store(db, syntheticMeta());
  store.insert(syntheticRecords());
  return db;
}

// Seven used trials, one shape each, small enough to work out by hand; c1 = quality = 1 -
// epsilon, the other criteria 0. In order of c1 (lower is better):
//   c1     0.1    0.2    0.3    0.4    0.45   0.5      0.6
//   outcome clean held   held   clean  held   dropped  dropped
//   force   40     30     20     10    NaN    99       NaN
//   torque 100    300    200    400    NaN    99       NaN
// Clean AUC: of the 2 x 5 (clean, other) pairs, 0.1 wins 5 and 0.4 wins 3: 0.8. Held-or-clean
// AUC: the five held or clean trials all beat both dropped ones: 1. Resistance over the four
// held trials with both values (not the dropped one's 99, not the NaN): force ranks reversed,
// Spearman -1; torque ranks 1 3 2 4, 1 - 6 (0 + 1 + 1 + 0) / (4 (16 - 1)) = 0.8. Besides, an
// unstable trial and one that threw; the first held trial is a jam.
std::vector<TrialRecord> handRecords() {
  struct Row {
    double c1;
    TrialOutcome outcome;
    double force, torque, tilt, shift, shove;
  };
  const Row rows[] = {{0.1, TrialOutcome::Clean, 40, 100, 2, 1, 0.5},
                      {0.2, TrialOutcome::Held, 30, 300, 10, 5, 2},
                      {0.3, TrialOutcome::Held, 20, 200, 20, 6, 4},
                      {0.4, TrialOutcome::Clean, 10, 400, 4, 3, 1.5},
                      {0.45, TrialOutcome::Held, NAN, NAN, 30, 7, 8},
                      {0.5, TrialOutcome::Dropped, 99, 99, 80, 50, 9},
                      {0.6, TrialOutcome::Dropped, NAN, NAN, 90, 60, 9},
                      {0.7, TrialOutcome::Unstable, NAN, NAN, 0, 0, 0},   // left out
                      {0.8, TrialOutcome::Dropped, NAN, NAN, 0, 0, 0}};   // threw (below)
  std::vector<TrialRecord> out;
  for (std::size_t i = 0; i < std::size(rows); ++i) {
    const Row& row = rows[i];
    TrialRecord r;
    r.trial.key = {"s" + std::to_string(i), 0, 0, 0};
    r.trial.rank = 1;
    r.trial.criteria[C1] = row.c1;
    r.trial.quality = row.c1;
    r.trial.epsilon = 1 - row.c1;
    r.trial.conditions.seed = i + 1;
    r.result.outcome = row.outcome;
    r.result.status = row.outcome == TrialOutcome::Clean      ? TrialStatus::Success
                      : row.outcome == TrialOutcome::Unstable ? TrialStatus::Unstable
                                                              : TrialStatus::Failure;
    r.result.success = row.outcome == TrialOutcome::Clean;
    r.result.resisted_force_n = row.force;
    r.result.resisted_torque_nmm = row.torque;
    r.result.rotation_out_of_plane_deg = row.tilt;
    r.result.in_hand_shift_mm = row.shift;
    r.result.shove_mm = row.shove;
    r.result.jam = i == 1;
    if (i == 8) r.error = "the trial threw";
    out.push_back(r);
  }
  return out;
}

std::string handDb(const fs::path& dir) {
  const std::string db = (dir / "hand.db").string();
  CampaignStore store(db, syntheticMeta());
  store.insert(handRecords());
  return db;
}

// Eight trials, one shape each, run by both engines; c1 = quality = 1 - epsilon. Only the
// tilt differs between engines among the measures compared (the shift, slide and pad force
// are equal, the resisted force absent):
//   shape  c1    bullet   tilt   mujoco    tilt
//   s0     0.1   clean     2     clean      3
//   s1     0.2   clean     4     held      20
//   s2     0.3   held     10     held      12
//   s3     0.4   dropped  80     clean      5
//   s4     0.5   dropped  85     dropped   88
//   s5     0.6   clean     0     unstable   0
//   s6     0.7   held      0     (threw)    0
//   s7     0.15  clean     1     clean      2
// Six pairs are used by both (not s5, s6). Clean labels (bullet, mujoco) 11 10 00 01 00 11:
// 4 of 6 alike, each half clean, kappa (4/6 - 1/2) / (1/2) = 1/3. Held-or-clean 11 11 11 01 00
// 11: 5 of 6 alike, shares 4/6 and 5/6, p_e 22/36, kappa (30/36 - 22/36) / (14/36) = 4/7.
// Clean AUC of c1 (lower better): bullet 1; mujoco positives 0.1 0.15 0.4 against 0.2 0.3 0.5:
// 7 of 9 pairs. Held-or-clean AUC 1 under both.
std::vector<TrialRecord> twoEngineRecords() {
  struct Row {
    double c1;
    TrialOutcome bullet;
    double tilt_b;
    TrialOutcome mujoco;
    double tilt_m;
    bool mujoco_threw;
  };
  const Row rows[] = {{0.1, TrialOutcome::Clean, 2, TrialOutcome::Clean, 3, false},
                      {0.2, TrialOutcome::Clean, 4, TrialOutcome::Held, 20, false},
                      {0.3, TrialOutcome::Held, 10, TrialOutcome::Held, 12, false},
                      {0.4, TrialOutcome::Dropped, 80, TrialOutcome::Clean, 5, false},
                      {0.5, TrialOutcome::Dropped, 85, TrialOutcome::Dropped, 88, false},
                      {0.6, TrialOutcome::Clean, 0, TrialOutcome::Unstable, 0, false},
                      {0.7, TrialOutcome::Held, 0, TrialOutcome::Dropped, 0, true},
                      {0.15, TrialOutcome::Clean, 1, TrialOutcome::Clean, 2, false}};
  std::vector<TrialRecord> out;
  for (std::size_t i = 0; i < std::size(rows); ++i)
    for (const EngineKind e : {EngineKind::Bullet, EngineKind::Mujoco}) {
      const Row& row = rows[i];
      const TrialOutcome o = e == EngineKind::Bullet ? row.bullet : row.mujoco;
      TrialRecord r;
      r.trial.key = {"s" + std::to_string(i), 2, 0, 0, e};
      r.trial.rank = 1;
      r.trial.criteria[C1] = row.c1;
      r.trial.quality = row.c1;
      r.trial.epsilon = 1 - row.c1;
      r.trial.conditions.mu = 0.5;
      r.trial.conditions.weight = 2;
      r.trial.conditions.pos_error_mm = 1;
      r.trial.conditions.seed = 100 + i;
      r.result.outcome = o;
      r.result.status = o == TrialOutcome::Clean      ? TrialStatus::Success
                        : o == TrialOutcome::Unstable ? TrialStatus::Unstable
                                                      : TrialStatus::Failure;
      r.result.success = o == TrialOutcome::Clean;
      if (o == TrialOutcome::Dropped) r.result.failure_reason = "dropped during lift";
      if (o == TrialOutcome::Held) r.result.failure_reason = "tilt over 15 deg";
      if (o == TrialOutcome::Unstable) r.result.unstable_reason = "non-finite state at step 9";
      r.result.rotation_out_of_plane_deg = e == EngineKind::Bullet ? row.tilt_b : row.tilt_m;
      r.result.in_hand_shift_mm = 1;
      if (e == EngineKind::Mujoco && row.mujoco_threw) r.error = "the engine threw";
      out.push_back(r);
    }
  return out;
}

std::string twoEngineDb(const fs::path& dir) {
  const std::string db = (dir / "engines.db").string();
  CampaignStore store(db, syntheticMeta());
  store.insert(twoEngineRecords());
  return db;
}

// The synthetic campaign run by both engines: Bullet's trials as syntheticRecords(), MuJoCo's
// decided by c5 instead of c3 (so the engines disagree and c3's AUC differs between them).
std::string syntheticTwoEngineDb(const fs::path& dir, std::vector<TrialRecord>* bullet_only = nullptr) {
  std::vector<TrialRecord> bullet = syntheticRecords(), both = bullet;
  for (TrialRecord r : bullet) {
    r.trial.key.engine = EngineKind::Mujoco;
    if (r.result.status != TrialStatus::Unstable) {
      const bool ok = r.trial.criteria[C5] < 0.5;
      r.result.status = ok ? TrialStatus::Success : TrialStatus::Failure;
      r.result.success = ok;
      r.result.outcome = ok ? TrialOutcome::Clean : TrialOutcome::Dropped;
      r.result.com_displacement_grasp_mm += 1;
    }
    both.push_back(r);
  }
  if (bullet_only) *bullet_only = bullet;
  const std::string db = (dir / "synthetic_engines.db").string();
  CampaignStore store(db, syntheticMeta());
  store.insert(both);
  return db;
}

// The row of `table` whose first cell is `first`.
const std::vector<ReportCell>& rowOf(const ReportTable& table, const std::string& first) {
  for (const auto& row : table.rows)
    if (row[0].text == first) return row;
  throw std::runtime_error(table.name + " has no row " + first);
}

// The text of `page` from the heading with id `id` to the next heading.
std::string section(const std::string& page, const std::string& id) {
  const auto from = page.find("<h2 id=\"" + id + "\">");
  if (from == std::string::npos) return "";
  return page.substr(from, page.find("<h2", from + 1) - from);
}

double pairCountAuc(const std::vector<double>& score, const std::vector<int>& label) {
  double wins = 0, pairs = 0;
  for (std::size_t i = 0; i < score.size(); ++i)
    for (std::size_t j = 0; j < score.size(); ++j)
      if (label[i] && !label[j]) {
        pairs += 1;
        wins += score[i] > score[j] ? 1 : score[i] == score[j] ? 0.5 : 0;
      }
  return wins / pairs;
}

std::vector<std::vector<std::string>> readCsv(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

ReportOptions fastOptions() {
  ReportOptions o;
  o.bootstrap = 200;
  o.plots = false;
  return o;
}

}  // namespace

TEST(Report, RecoversTheCriterionThatDecidesSuccess) {
  const auto dir = tempDir("recover");
  const ReportData data = loadReportData(syntheticDb(dir));
  ASSERT_EQ(data.trials.size(), 960u);
  const Report rep = computeReport(data, fastOptions());
  EXPECT_EQ(rep.unstable, 960 / 23);
  EXPECT_EQ(rep.used, 960 - 960 / 23);
  EXPECT_EQ(rep.shapes, 8);
  EXPECT_EQ(rep.configs, 96);

  const auto* c3 = rep.predictor("c3");
  const auto* c5 = rep.predictor("c5");
  ASSERT_TRUE(c3 && c5);
  EXPECT_GT(c3->auc, 0.95);
  EXPECT_GT(c3->auc_lo, 0.9);
  EXPECT_GT(c3->spearman, 0.8);
  EXPECT_GT(c3->average_precision, 0.9);
  EXPECT_NEAR(c5->auc, 0.5, 0.08);
  EXPECT_LT(c5->auc_lo, 0.5);
  EXPECT_GT(c5->auc_hi, 0.5);
  EXPECT_LE(c3->auc_lo, c3->auc);
  EXPECT_GE(c3->auc_hi, c3->auc);
  // The learned weights find c3 on held-out shapes and the other nine barely matter.
  EXPECT_GT(rep.predictor("learned")->auc, 0.9);
  const ReportTable* w = rep.table("learned_weights");
  ASSERT_TRUE(w);
  ASSERT_EQ(w->columns[5], "weight_per_sd");
  for (const auto& row : w->rows) {
    if (row[0].text == "c3" || row[0].text == "intercept") continue;
    EXPECT_LT(std::abs(row[5].number), std::abs(w->rows[C3][5].number) / 3) << row[0].text;
  }
  EXPECT_GT(w->rows[C3][4].number, 0);  // lower c3, more success: a positive weight
  EXPECT_EQ(w->rows[C3][6].text, "lower is better");
  // What weights.json gets: the model of the table, its campaign and its validation figures.
  EXPECT_EQ(rep.learned.campaign, data.campaign);
  EXPECT_DOUBLE_EQ(rep.learned.criteria[C3].weight, w->rows[C3][4].number);
  const auto figure = [&](const std::string& name) {
    for (const auto& [k, v] : rep.learned.validation)
      if (k == name) return v;
    return std::nan("");
  };
  EXPECT_DOUBLE_EQ(figure("nested_loso_auc"), rep.predictor("learned")->auc);
  EXPECT_DOUBLE_EQ(figure("sum_auc"), rep.predictor("quality")->auc);
  EXPECT_EQ(figure("n_shapes"), 8);
  const auto& nested = rowOf(*rep.table("calibration"), "learned");
  EXPECT_EQ(nested[1].text, "nested leave-one-shape-out");
  EXPECT_DOUBLE_EQ(nested[3].number, rep.predictor("learned")->auc);
  EXPECT_LT(nested[4].number, rowOf(*rep.table("calibration"), "base rate")[4].number);  // Brier beats the base rate
  EXPECT_EQ(rep.table("learned_folds")->rows.size(), 8u);
  // Ten equal-count bins of the nested probability.
  const ReportTable* rel = rep.table("reliability");
  ASSERT_EQ(rel->rows.size(), 10u);
  long binned = 0;
  for (const auto& row : rel->rows) binned += static_cast<long>(row[4].number);
  EXPECT_EQ(binned, rep.used);
  // Epsilon was stored for two thirds of the configurations only.
  EXPECT_EQ(rep.predictor("epsilon")->n_configs, 64);
}

TEST(Report, AucAgreesWithAnIndependentPairCount) {
  const auto dir = tempDir("paircount");
  const ReportData data = loadReportData(syntheticDb(dir));
  const Report rep = computeReport(data, fastOptions());
  for (const std::string name : {"c3", "c5", "quality", "epsilon"}) {
    std::vector<double> score;
    std::vector<int> label;
    for (const auto& t : data.trials) {
      if (t.result.status == TrialStatus::Unstable) continue;
      const double v = name == "quality"   ? t.trial.quality
                       : name == "epsilon" ? t.trial.epsilon.value_or(NAN)
                       : name == "c3"      ? t.trial.criteria[C3] : t.trial.criteria[C5];
      if (std::isnan(v)) continue;
      score.push_back(name == "epsilon" ? v : -v);  // lower is better, epsilon higher
      label.push_back(t.result.success ? 1 : 0);
    }
    EXPECT_NEAR(rep.predictor(name)->auc, pairCountAuc(score, label), 1e-12) << name;
    EXPECT_EQ(rep.predictor(name)->n_trials, static_cast<long>(score.size())) << name;
  }
}

TEST(Report, WritesCriteriaCsvWithTheIssuesColumnsAndRows) {
  const auto dir = tempDir("csv");
  const std::string db = syntheticDb(dir);
  const ReportOptions opt = fastOptions();
  const Report rep = computeReport(loadReportData(db), opt);
  const PlotOutcome plots = writeReport(rep, (dir / "out").string(), opt);
  EXPECT_FALSE(plots.ok);
  const auto rows = readCsv(dir / "out" / "criteria.csv");
  ASSERT_EQ(rows.size(), 17u);
  // Within shapes first; the pooled figures labelled as such.
  EXPECT_EQ(rows[0], (std::vector<std::string>{"criterion", "auc_within", "auc_within_lo", "auc_within_hi",
                                               "spearman_within", "n_shapes_both", "auc_pooled", "auc_pooled_lo",
                                               "auc_pooled_hi", "average_precision_pooled", "spearman_pooled",
                                               "why_undefined"}));
  const std::vector<std::string> names{"c1", "c2", "c3", "c4", "c5", "c6", "s1", "s2", "s3", "s4", "g1", "g2",
                                       "quality", "grasp_quality", "epsilon", "learned"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    ASSERT_EQ(rows[i + 1].size(), 12u) << names[i];
    EXPECT_EQ(rows[i + 1][0], names[i]);
    EXPECT_NEAR(std::stod(rows[i + 1][1]), rep.predictor(names[i])->auc_within, 1e-5) << names[i];
    EXPECT_NEAR(std::stod(rows[i + 1][6]), rep.predictor(names[i])->auc, 1e-5) << names[i];
    EXPECT_EQ(rows[i + 1][11], "") << names[i];
  }
  for (const char* f : {"index.html", "summary.md", "outcomes.csv", "labels.csv", "resistance.csv", "baselines.csv",
                        "selection.csv", "selection_summary.csv",
                        "calibration.csv", "reliability.csv", "conditions.csv", "learned_weights.csv", "learned_folds.csv",
                        "selection_shapes.csv", "measures.csv",
                        "roc.csv", "configurations.csv", "status.csv"})
    EXPECT_TRUE(fs::is_regular_file(dir / "out" / f)) << f;
  // weights.json: the learned model, read back as written.
  const LearnedWeights w = io::readWeightsFile((dir / "out" / "weights.json").string());
  EXPECT_EQ(w.campaign, rep.learned.campaign);
  EXPECT_EQ(w.intercept, rep.learned.intercept);
  for (std::size_t k = 0; k < w.criteria.size(); ++k) EXPECT_EQ(w.criteria[k].weight, rep.learned.criteria[k].weight);
  EXPECT_EQ(w.validation.size(), rep.learned.validation.size());
  EXPECT_NE(slurp(dir / "out" / "summary.md").find("41 unstable"), std::string::npos);
  EXPECT_NE(slurp(dir / "out" / "index.html").find("Plots are missing"), std::string::npos);
}

TEST(Report, HeldOrCleanAucAndResistanceMatchTheHandComputedFigures) {
  const auto dir = tempDir("hand");
  const Report rep = computeReport(loadReportData(handDb(dir)), fastOptions());
  EXPECT_EQ(rep.used, 7);
  EXPECT_EQ(rep.successes, 2);
  EXPECT_EQ(rep.held_or_clean, 5);
  EXPECT_EQ(rep.resisted, 4);
  for (const std::string name : {"c1", "quality", "epsilon"}) {
    const PredictorStats& p = *rep.predictor(name);
    EXPECT_DOUBLE_EQ(p.auc, 0.8) << name;
    EXPECT_DOUBLE_EQ(p.auc_held, 1.0) << name;
    // Every replicate with both classes ranks the held-or-clean trials first.
    EXPECT_DOUBLE_EQ(p.auc_held_lo, 1.0) << name;
    EXPECT_DOUBLE_EQ(p.auc_held_hi, 1.0) << name;
    EXPECT_EQ(p.n_held, 5) << name;
    EXPECT_EQ(p.n_resisted, 4) << name;
    // Raw values: epsilon = 1 - c1 turns both signs.
    const double sign = name == "epsilon" ? -1 : 1;
    EXPECT_NEAR(p.spearman_force, -sign, 1e-12) << name;
    EXPECT_NEAR(p.spearman_torque, 0.8 * sign, 1e-12) << name;
    EXPECT_NEAR(p.force_lo, -sign, 1e-12) << name;
    EXPECT_NEAR(p.force_hi, -sign, 1e-12) << name;
    EXPECT_LE(p.torque_lo, p.torque_hi) << name;
  }
  // A constant predictor: chance under both labels, no rank correlation.
  const PredictorStats& c2 = *rep.predictor("c2");
  EXPECT_DOUBLE_EQ(c2.auc, 0.5);
  EXPECT_DOUBLE_EQ(c2.auc_held, 0.5);
  EXPECT_TRUE(std::isnan(c2.spearman_force));

  // labels: predictor, better, n_trials, n_clean, n_held_or_clean, auc_clean, clean_lo, clean_hi,
  // auc_held_or_clean, held_or_clean_lo, held_or_clean_hi; one row per predictor.
  const ReportTable& labels = *rep.table("labels");
  EXPECT_EQ(labels.rows.size(), rep.predictors.size());
  const auto& q = rowOf(labels, "quality");
  EXPECT_EQ(q[1].text, "lower");
  EXPECT_EQ(q[2].number, 7);
  EXPECT_EQ(q[3].number, 2);
  EXPECT_EQ(q[4].number, 5);
  EXPECT_DOUBLE_EQ(q[5].number, 0.8);
  EXPECT_DOUBLE_EQ(q[8].number, 1.0);
  EXPECT_EQ(rowOf(labels, "epsilon")[1].text, "higher");
  // resistance: predictor, better, n, spearman_force, force_lo, force_hi, spearman_torque, ...
  const ReportTable& res = *rep.table("resistance");
  EXPECT_EQ(res.rows.size(), rep.predictors.size());
  EXPECT_EQ(rowOf(res, "c1")[2].number, 4);
  EXPECT_NEAR(rowOf(res, "c1")[3].number, -1, 1e-12);
  EXPECT_NEAR(rowOf(res, "c1")[6].number, 0.8, 1e-12);
  EXPECT_NE(res.note.find("NEGATIVE"), std::string::npos) << res.note;

  // outcomes: outcome, n_trials, share, n_jam, median tilt, shift, shove, force, torque.
  const ReportTable& out = *rep.table("outcomes");
  const std::vector<std::pair<std::string, long>> counts{{"clean", 2}, {"held", 3},  {"dropped", 2},
                                                         {"unstable", 1}, {"error", 1}, {"all", 9}};
  ASSERT_EQ(out.rows.size(), counts.size());
  for (std::size_t i = 0; i < counts.size(); ++i) {
    EXPECT_EQ(out.rows[i][0].text, counts[i].first);
    EXPECT_EQ(out.rows[i][1].number, counts[i].second) << counts[i].first;
    EXPECT_DOUBLE_EQ(out.rows[i][2].number, counts[i].second / 9.0) << counts[i].first;
  }
  EXPECT_EQ(rowOf(out, "held")[3].number, 1);
  EXPECT_EQ(rowOf(out, "clean")[3].number, 0);
  EXPECT_EQ(rowOf(out, "all")[3].number, 1);
  const std::vector<double> clean{3, 2, 1, 25, 250}, held{20, 6, 4, 25, 250};
  for (std::size_t k = 0; k < clean.size(); ++k) {
    EXPECT_DOUBLE_EQ(rowOf(out, "clean")[4 + k].number, clean[k]) << out.columns[4 + k];
    EXPECT_DOUBLE_EQ(rowOf(out, "held")[4 + k].number, held[k]) << out.columns[4 + k];
    EXPECT_TRUE(std::isnan(rowOf(out, "dropped")[4 + k].number)) << out.columns[4 + k];
  }
}

TEST(Report, WithoutHeldTrialsOrResistanceTheLabelsAgreeAndTheTableSaysSo) {
  const auto dir = tempDir("no_resistance");
  const ReportOptions opt = fastOptions();
  const Report rep = computeReport(loadReportData(syntheticDb(dir)), opt);
  EXPECT_EQ(rep.held_or_clean, rep.successes);
  EXPECT_EQ(rep.resisted, 0);
  for (const auto& p : rep.predictors) {
    EXPECT_EQ(p.auc_held, p.auc) << p.name;
    EXPECT_EQ(p.auc_held_lo, p.auc_lo) << p.name;
    EXPECT_EQ(p.n_resisted, 0) << p.name;
  }
  const ReportTable& res = *rep.table("resistance");
  EXPECT_TRUE(res.rows.empty());
  EXPECT_NE(res.note.find("disturbance phase was off"), std::string::npos) << res.note;

  writeReport(rep, (dir / "out").string(), opt);
  EXPECT_EQ(readCsv(dir / "out" / "resistance.csv").size(), 1u);  // the header only
  const std::string page = section(slurp(dir / "out" / "index.html"), "resistance");
  EXPECT_NE(page.find("No trial in this database has a resisted force"), std::string::npos) << page;
  EXPECT_EQ(page.find("<table>"), std::string::npos) << page;
  const std::string md = slurp(dir / "out" / "summary.md");
  EXPECT_NE(md.find("In-plane resistance: no trial has a resisted force or torque"), std::string::npos);
  EXPECT_FALSE(std::regex_search(md, std::regex("\\bnan\\b", std::regex::icase)));
}

TEST(Report, SelectionPrefersTheDecidingCriterion) {
  const auto dir = tempDir("selection");
  const Report rep = computeReport(loadReportData(syntheticDb(dir)), fastOptions());
  const ReportTable* t = rep.table("selection_summary");
  ASSERT_TRUE(t);
  // Columns: predictor, n_shapes, k, random_rate, top1_rate, topk_rate, precision_at_k.
  int seen = 0;
  for (const auto& row : t->rows)
    if (row[0].text == "learned" || row[0].text == "c1_c3") {
      ++seen;
      EXPECT_EQ(row[1].number, 8);
      EXPECT_GT(row[4].number, row[3].number + 0.3) << row[0].text;
      EXPECT_GT(row[6].number, 0.8) << row[0].text;
    }
  EXPECT_EQ(seen, 2);
}

TEST(Report, SelectionPerShapeHasTheBaselinesAndTheirMean) {
  const auto dir = tempDir("selection_shapes");
  const Report rep = computeReport(loadReportData(syntheticDb(dir)), fastOptions());
  const ReportTable* t = rep.table("selection_shapes");
  ASSERT_TRUE(t);
  ASSERT_EQ(t->rows.size(), 9u);  // eight shapes and the mean
  EXPECT_EQ(t->columns, (std::vector<std::string>{"shape", "n_configs", "random_rate", "quality_top1", "quality_topk",
                                                  "learned_top1", "learned_topk"}));
  const auto& mean_row = t->rows.back();
  EXPECT_EQ(mean_row[0].text, "mean over shapes");
  for (const auto& [predictor, col] : {std::pair<std::string, int>{"quality", 3}, {"learned", 5}}) {
    const auto& summary = rowOf(*rep.table("selection_summary"), predictor);
    EXPECT_NEAR(mean_row[static_cast<std::size_t>(col)].number, summary[4].number, 1e-12) << predictor;
    EXPECT_NEAR(mean_row[static_cast<std::size_t>(col) + 1].number, summary[5].number, 1e-12) << predictor;
    EXPECT_NEAR(mean_row[2].number, summary[3].number, 1e-12);
  }
}

// No model column that prints only zeros (as the old thesis-weight column did).
// (Counts and medians of the measures may be zero in the synthetic data: not checked.)
TEST(Report, NoModelTableHasANumericColumnOfOnlyZeros) {
  const auto dir = tempDir("zeros");
  const Report rep = computeReport(loadReportData(syntheticDb(dir)), fastOptions());
  for (const char* name : {"calibration", "reliability", "learned_weights", "learned_folds", "selection_shapes",
                           "selection_summary", "baselines", "criteria"}) {
    const ReportTable& t = *rep.table(name);
    for (std::size_t c = 0; c < t.columns.size() && !t.rows.empty(); ++c) {
      bool numeric = false, all_zero = true;
      for (const auto& row : t.rows) {
        if (!row[c].numeric || !std::isfinite(row[c].number)) continue;
        numeric = true;
        all_zero = all_zero && std::abs(row[c].number) < 5e-4;  // prints 0.000
      }
      EXPECT_FALSE(numeric && all_zero) << t.name << "." << t.columns[c];
    }
  }
}

TEST(Report, EmptyAndForeignDatabasesAreClearInputErrors) {
  const auto dir = tempDir("errors");
  const std::string empty = (dir / "empty.db").string();
  { CampaignStore store(empty, syntheticMeta()); }
  try {
    loadReportData(empty);
    FAIL() << "no error for an empty campaign";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), empty);
    EXPECT_NE(e.problem().find("no trials"), std::string::npos) << e.what();
  }
  const std::string foreign = (dir / "foreign.db").string();
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(foreign.c_str(), &db), SQLITE_OK);
  sqlite3_exec(db, "CREATE TABLE meta(key TEXT, value TEXT); INSERT INTO meta VALUES('format', 'other');"
                   "CREATE TABLE trials(x);", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  const std::string text = (dir / "text.db").string();
  std::ofstream(text) << "shape,config_id\nduck,1\n";
  for (const auto& p : {foreign, text}) {
    try {
      loadReportData(p);
      FAIL() << "no error for " << p;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), p + ": not a gripsim campaign database");
    }
  }
  EXPECT_THROW(loadReportData((dir / "missing.db").string()), InputError);
}

TEST(ReportCommand, BadDatabasesExitTwoWithOneLine) {
  const std::string exe = GRIPSIM_EXE;
  if (exe.empty()) GTEST_SKIP() << "gripsim executable not built";
  const auto dir = tempDir("cli_errors");
  const std::string empty = (dir / "empty.db").string();
  { CampaignStore store(empty, syntheticMeta()); }
  const std::string text = (dir / "text.db").string();
  std::ofstream(text) << "not sqlite\n";
  const std::string err = (dir / "stderr.txt").string();
  for (const auto& [db, expect] : {std::pair<std::string, std::string>{empty, "holds no trials"},
                                   {text, "not a gripsim campaign database"},
                                   {(dir / "missing.db").string(), "no such database"}}) {
    EXPECT_EQ(run(exe + " report " + db + " --out " + (dir / "out").string() + " 2>" + err), 2) << db;
    const std::string msg = slurp(err);
    EXPECT_EQ(msg, "gripsim: error: " + db + ": " + msg.substr(16 + db.size() + 2));
    EXPECT_NE(msg.find(expect), std::string::npos) << msg;
    EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << msg;
  }
}

TEST(ReportCommand, PrintsTheHeldOrCleanAucAndTheResistance) {
  const std::string exe = GRIPSIM_EXE;
  if (exe.empty()) GTEST_SKIP() << "gripsim executable not built";
  const auto dir = tempDir("cli_oracle");
  const std::string out = (dir / "stdout.txt").string();
  ASSERT_EQ(run(exe + " report " + handDb(dir) + " --out " + (dir / "hand").string() +
                " --bootstrap 50 --no-plots >" + out),
            0);
  std::string text = slurp(out);
  EXPECT_NE(text.find("quality AUC held-or-clean 1.000 [1.000, 1.000] (pooled; 5 of 7 used trials clean or held)"),
            std::string::npos) << text;
  EXPECT_NE(text.find("quality spearman with resisted force -1.000 [-1.000, -1.000], torque 0.800"),
            std::string::npos) << text;
  ASSERT_EQ(run(exe + " report " + syntheticDb(dir) + " --out " + (dir / "synthetic").string() +
                " --bootstrap 10 --no-plots >" + out),
            0);
  text = slurp(out);
  EXPECT_NE(text.find("in-plane resistance: none stored (disturbance phase off)"), std::string::npos) << text;
}

TEST(ReportCommand, WritesPlotsAndIsDeterministic) {
  const std::string exe = GRIPSIM_EXE;
  if (exe.empty()) GTEST_SKIP() << "gripsim executable not built";
  const auto dir = tempDir("cli");
  const std::string db = syntheticDb(dir);
  const std::string a = (dir / "a").string(), b = (dir / "b").string();
  ASSERT_EQ(run(exe + " report " + db + " --out " + a + " --bootstrap 100 -q"), 0);
  ASSERT_EQ(run(exe + " report " + db + " --out " + b + " --bootstrap 100 -q --no-plots"), 0);
  for (const char* f : {"criteria.csv", "criteria_detail.csv", "baselines.csv", "selection.csv", "conditions.csv"})
    EXPECT_EQ(slurp(fs::path(a) / f), slurp(fs::path(b) / f)) << f;
  // Plots come from matplotlib under /usr/bin/python3 (Debian's python3-matplotlib).
  for (const char* png : {"auc.png", "forest.png", "resistance.png", "roc.png", "pr.png", "selection.png",
                          "reliability.png", "conditions.png", "learned_weights.png", "measures.png", "spearman.png"}) {
    EXPECT_TRUE(fs::is_regular_file(fs::path(a) / png)) << png;
    EXPECT_FALSE(fs::exists(fs::path(b) / png)) << png;
  }
  EXPECT_NE(slurp(fs::path(a) / "index.html").find("<img src=\"auc.png\""), std::string::npos);
  // A broken interpreter: the tables are still written and the pages say the plots are missing.
  const std::string c = (dir / "c").string();
  EXPECT_EQ(run("GRIPSIM_PYTHON=/nonexistent/python3 " + exe + " report " + db + " --out " + c +
                " --bootstrap 10 -q 2>/dev/null"),
            0);
  EXPECT_TRUE(fs::is_regular_file(fs::path(c) / "criteria.csv"));
  EXPECT_NE(slurp(fs::path(c) / "summary.md").find("Plots are missing"), std::string::npos);
}

namespace {

// The row of `table` whose first two cells are `first` and `second`... by column name.
const std::vector<ReportCell>& rowWhere(const ReportTable& t, const std::string& column, const std::string& value,
                                        const std::string& column2 = "", const std::string& value2 = "") {
  const auto col = [&](const std::string& name) {
    const auto it = std::find(t.columns.begin(), t.columns.end(), name);
    if (it == t.columns.end()) throw std::runtime_error(t.name + " has no column " + name);
    return static_cast<std::size_t>(it - t.columns.begin());
  };
  for (const auto& row : t.rows)
    if (row[col(column)].text == value && (column2.empty() || row[col(column2)].text == value2)) return row;
  throw std::runtime_error(t.name + " has no row " + value + " " + value2);
}

double cell(const ReportTable& t, const std::vector<ReportCell>& row, const std::string& column) {
  const auto it = std::find(t.columns.begin(), t.columns.end(), column);
  if (it == t.columns.end()) throw std::runtime_error(t.name + " has no column " + column);
  return row[static_cast<std::size_t>(it - t.columns.begin())].number;
}

bool sameCell(const ReportCell& a, const ReportCell& b) {
  return a.text == b.text && a.numeric == b.numeric &&
         (a.number == b.number || (std::isnan(a.number) && std::isnan(b.number)));
}

}  // namespace

TEST(ReportEngines, AgreementKappaBlandAltmanAndAucMatchTheHandComputedFigures) {
  const auto dir = tempDir("engines_hand");
  const Report rep = computeReport(loadReportData(twoEngineDb(dir)), fastOptions());
  EXPECT_EQ(rep.engine, "bullet");
  EXPECT_EQ(rep.engine_trials, (std::vector<std::pair<std::string, long>>{{"bullet", 8}, {"mujoco", 8}}));
  EXPECT_EQ(rep.trials, 8);  // the single-engine tables: Bullet's trials only
  EXPECT_EQ(rep.used, 8);
  ASSERT_EQ(rep.engine_pairs.size(), 1u);
  const EngineComparison& c = rep.engine_pairs.front();
  EXPECT_EQ(c.tables, "");
  EXPECT_EQ(c.engines, (std::array<std::string, 2>{"bullet", "mujoco"}));
  EXPECT_EQ(c.pairs, 6);
  EXPECT_NEAR(c.clean_agreement, 4.0 / 6, 1e-12);
  EXPECT_NEAR(c.clean_kappa, 1.0 / 3, 1e-12);
  EXPECT_NEAR(c.held_agreement, 5.0 / 6, 1e-12);
  EXPECT_NEAR(c.held_kappa, 4.0 / 7, 1e-12);
  EXPECT_LE(c.clean_kappa_lo, c.clean_kappa_hi);
  EXPECT_DOUBLE_EQ(c.quality_auc[0], 1.0);
  EXPECT_NEAR(c.quality_auc[1], 7.0 / 9, 1e-12);
  EXPECT_NEAR(c.quality_delta, -2.0 / 9, 1e-12);

  // The section's tables, last and in order.
  const auto& names = engineSectionTableNames();
  ASSERT_GE(rep.tables.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i)
    EXPECT_EQ(rep.tables[rep.tables.size() - names.size() + i].name, names[i]);

  const ReportTable& engines = *rep.table("engines");
  const std::vector<std::pair<std::string, std::vector<double>>> counts{
      {"bullet", {8, 4, 2, 2, 0, 0, 0.5, 6.0 / 8}}, {"mujoco", {8, 3, 2, 1, 1, 1, 0.5, 5.0 / 6}}};
  for (const auto& [engine, expect] : counts)
    for (std::size_t k = 0; k < expect.size(); ++k)
      EXPECT_NEAR(rowOf(engines, engine)[k + 1].number, expect[k], 1e-12) << engine << " " << engines.columns[k + 1];

  const ReportTable& outcomes = *rep.table("engines_outcomes");
  EXPECT_EQ(outcomes.columns, (std::vector<std::string>{"outcome_bullet", "mujoco_clean", "mujoco_held", "mujoco_dropped",
                                                        "mujoco_unstable", "mujoco_error", "n_pairs"}));
  const std::vector<std::pair<std::string, std::vector<long>>> cross{{"clean", {2, 1, 0, 1, 0, 4}},
                                                                     {"held", {0, 1, 0, 0, 1, 2}},
                                                                     {"dropped", {1, 0, 1, 0, 0, 2}},
                                                                     {"unstable", {0, 0, 0, 0, 0, 0}},
                                                                     {"all", {3, 2, 1, 1, 1, 8}}};
  for (const auto& [row, expect] : cross)
    for (std::size_t k = 0; k < expect.size(); ++k)
      EXPECT_EQ(rowOf(outcomes, row)[k + 1].number, expect[k]) << row << " " << outcomes.columns[k + 1];

  const ReportTable& agree = *rep.table("engines_agreement");
  const std::vector<std::pair<std::string, std::vector<double>>> labels{{"clean", {6, 2, 1, 1, 2, 4.0 / 6}},
                                                                        {"held_or_clean", {6, 4, 0, 1, 1, 5.0 / 6}}};
  for (const auto& [label, expect] : labels)
    for (std::size_t k = 0; k < expect.size(); ++k)
      EXPECT_NEAR(rowOf(agree, label)[k + 1].number, expect[k], 1e-12) << label << " " << agree.columns[k + 1];
  EXPECT_NEAR(cell(agree, rowOf(agree, "held_or_clean"), "kappa"), 4.0 / 7, 1e-12);

  // Tilt over the four pairs both held: differences 1 16 2 1; over the six used: and -75, 3.
  const ReportTable& ba = *rep.table("engines_bland_altman");
  const auto& tilt = rowWhere(ba, "measure", "rotation_out_of_plane_deg", "pairs", "both held or clean");
  EXPECT_EQ(cell(ba, tilt, "n_pairs"), 4);
  EXPECT_DOUBLE_EQ(cell(ba, tilt, "mean_bullet"), 4.25);
  EXPECT_DOUBLE_EQ(cell(ba, tilt, "mean_mujoco"), 9.25);
  EXPECT_DOUBLE_EQ(cell(ba, tilt, "bias"), 5);
  EXPECT_NEAR(cell(ba, tilt, "sd"), std::sqrt(54.0), 1e-12);
  EXPECT_NEAR(cell(ba, tilt, "loa_hi"), 5 + 1.96 * std::sqrt(54.0), 1e-12);
  const auto& tilt_all = rowWhere(ba, "measure", "rotation_out_of_plane_deg", "pairs", "all used");
  EXPECT_EQ(cell(ba, tilt_all, "n_pairs"), 6);
  EXPECT_NEAR(cell(ba, tilt_all, "bias"), -52.0 / 6, 1e-12);
  EXPECT_DOUBLE_EQ(cell(ba, rowWhere(ba, "measure", "in_hand_shift_mm", "pairs", "all used"), "bias"), 0);
  EXPECT_EQ(cell(ba, rowWhere(ba, "measure", "resisted_force_n", "pairs", "all used"), "n_pairs"), 0);
  EXPECT_EQ(ba.rows.size(), 10u);

  const ReportTable& auc = *rep.table("engines_auc");
  EXPECT_EQ(auc.rows.size(), 2 * rep.predictors.size());
  for (const std::string name : {"quality", "c1", "epsilon"}) {
    const auto& clean = rowWhere(auc, "predictor", name, "label", "clean");
    EXPECT_EQ(cell(auc, clean, "n_pairs"), 6) << name;
    EXPECT_EQ(cell(auc, clean, "n_bullet_positive"), 3) << name;
    EXPECT_EQ(cell(auc, clean, "n_mujoco_positive"), 3) << name;
    EXPECT_DOUBLE_EQ(cell(auc, clean, "auc_bullet"), 1) << name;
    EXPECT_NEAR(cell(auc, clean, "auc_mujoco"), 7.0 / 9, 1e-12) << name;
    EXPECT_NEAR(cell(auc, clean, "delta_auc"), -2.0 / 9, 1e-12) << name;
    EXPECT_LE(cell(auc, clean, "delta_lo"), cell(auc, clean, "delta_hi")) << name;
    const auto& held = rowWhere(auc, "predictor", name, "label", "held_or_clean");
    EXPECT_DOUBLE_EQ(cell(auc, held, "auc_bullet"), 1) << name;
    EXPECT_DOUBLE_EQ(cell(auc, held, "auc_mujoco"), 1) << name;
    EXPECT_DOUBLE_EQ(cell(auc, held, "delta_auc"), 0) << name;
  }
}

TEST(ReportEngines, DisagreementsAreOrderedByLabelsThenByTheLargestStandardisedDifference) {
  const auto dir = tempDir("engines_disagree");
  ReportOptions opt = fastOptions();
  opt.disagreements = 5;
  const Report rep = computeReport(loadReportData(twoEngineDb(dir)), opt);
  const ReportTable& d = *rep.table("engines_disagreements");
  ASSERT_EQ(d.rows.size(), 5u);
  // Two labels apart: s3 (dropped against clean), then s5 (the unstable one has no measure to
  // compare); one: s1 (clean against held), then s6 (MuJoCo threw); then the pair of none
  // whose tilt lies farthest from the bias: s4 (3 against a bias of -52/6).
  const std::vector<std::string> shapes{"s3", "s5", "s1", "s6", "s4"};
  const std::vector<double> differing{2, 2, 1, 1, 0};
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    EXPECT_EQ(d.rows[i][0].text, shapes[i]) << i;
    EXPECT_EQ(cell(d, d.rows[i], "labels_differing"), differing[i]) << i;
  }
  const std::vector<double> diffs{1, 16, 2, -75, 3, 1};
  double bias = 0, ss = 0;
  for (double x : diffs) bias += x / 6;
  for (double x : diffs) ss += (x - bias) * (x - bias);
  const double sd = std::sqrt(ss / 5);
  const auto& first = d.rows[0];
  EXPECT_NEAR(cell(d, first, "largest_z"), std::abs(-75 - bias) / sd, 1e-12);
  EXPECT_EQ(rowWhere(d, "shape", "s3")[16].text, "rotation_out_of_plane_deg");
  EXPECT_NEAR(cell(d, d.rows[4], "largest_z"), std::abs(3 - bias) / sd, 1e-12);
  EXPECT_TRUE(std::isnan(cell(d, d.rows[1], "largest_z")));
  const auto& s3 = rowWhere(d, "shape", "s3");
  const auto text = [&](const std::vector<ReportCell>& row, const std::string& column) {
    return row[static_cast<std::size_t>(std::find(d.columns.begin(), d.columns.end(), column) - d.columns.begin())].text;
  };
  EXPECT_EQ(text(s3, "outcome_bullet"), "dropped");
  EXPECT_EQ(text(s3, "reason_bullet"), "dropped during lift");
  EXPECT_EQ(text(s3, "outcome_mujoco"), "clean");
  EXPECT_EQ(text(s3, "reason_mujoco"), "");
  EXPECT_EQ(text(s3, "seed"), "103");
  EXPECT_EQ(cell(d, s3, "config_id"), 2);
  EXPECT_EQ(cell(d, s3, "weight"), 2);
  EXPECT_EQ(cell(d, s3, "pos_error_mm"), 1);
  EXPECT_EQ(text(rowWhere(d, "shape", "s5"), "reason_mujoco"), "non-finite state at step 9");
  EXPECT_EQ(text(rowWhere(d, "shape", "s6"), "outcome_mujoco"), "error");
  EXPECT_EQ(text(rowWhere(d, "shape", "s6"), "reason_mujoco"), "the engine threw");
  EXPECT_EQ(text(s3, "snapshot_bullet"), "engine_snapshots/s3_config2_c0_r0_bullet.png");
  EXPECT_EQ(text(s3, "snapshot_mujoco"), "engine_snapshots/s3_config2_c0_r0_mujoco.png");
  ASSERT_EQ(rep.engine_snapshots.size(), 5u);
  EXPECT_EQ(rep.engine_snapshots[0].files[1], "engine_snapshots/s3_config2_c0_r0_mujoco.png");
  EXPECT_NE(rep.engine_snapshots[0].caption.find("s3 config 2, mu 0.5, weight 2"), std::string::npos)
      << rep.engine_snapshots[0].caption;
  EXPECT_NE(rep.engine_snapshots[0].caption.find("bullet dropped, mujoco clean"), std::string::npos);
}

// Not pooled: the tables outside the section are those of a store of the one engine's trials.
TEST(ReportEngines, TheSingleEngineTablesAreOneEnginesOwn) {
  const auto dir = tempDir("engines_own");
  std::vector<TrialRecord> bullet;
  const ReportOptions opt = fastOptions();
  const Report two = computeReport(loadReportData(syntheticTwoEngineDb(dir, &bullet)), opt);
  const Report one = computeReport(loadReportData(syntheticDb(dir)), opt);
  EXPECT_TRUE(one.engine_pairs.empty());
  EXPECT_TRUE(one.engine_snapshots.empty());
  EXPECT_EQ(one.engine, "bullet");
  for (const auto& name : engineSectionTableNames()) EXPECT_FALSE(one.table(name)) << name;
  ASSERT_EQ(two.tables.size(), one.tables.size() + engineSectionTableNames().size());
  for (const auto& t : one.tables) {
    const ReportTable* u = two.table(t.name);
    ASSERT_TRUE(u) << t.name;
    EXPECT_EQ(u->columns, t.columns) << t.name;
    ASSERT_EQ(u->rows.size(), t.rows.size()) << t.name;
    for (std::size_t r = 0; r < t.rows.size(); ++r)
      for (std::size_t k = 0; k < t.rows[r].size(); ++k)
        EXPECT_TRUE(sameCell(u->rows[r][k], t.rows[r][k])) << t.name << " row " << r << " " << t.columns[k];
  }
  // The other engine by --engine: MuJoCo decided by c5.
  ReportOptions on_mujoco = opt;
  on_mujoco.engine = EngineKind::Mujoco;
  const Report m = computeReport(loadReportData(dir / "synthetic_engines.db"), on_mujoco);
  EXPECT_EQ(m.engine, "mujoco");
  EXPECT_GT(m.predictor("c5")->auc, 0.95);
  EXPECT_NEAR(m.predictor("c3")->auc, 0.5, 0.1);
  ASSERT_EQ(m.engine_pairs.size(), 1u);
  EXPECT_EQ(m.engine_pairs[0].clean_kappa, two.engine_pairs[0].clean_kappa);  // the section does not depend on it
  // The AUC of each deciding criterion under each engine, and their difference.
  const ReportTable& auc = *two.table("engines_auc");
  const auto& c3 = rowWhere(auc, "predictor", "c3", "label", "clean");
  EXPECT_GT(cell(auc, c3, "auc_bullet"), 0.95);
  EXPECT_NEAR(cell(auc, c3, "auc_mujoco"), 0.5, 0.1);
  EXPECT_LT(cell(auc, c3, "delta_hi"), -0.3);
  EXPECT_GT(cell(auc, rowWhere(auc, "predictor", "c5", "label", "clean"), "delta_lo"), 0.3);
  // The learned probability is each engine's own fit: it finds c3 under Bullet and c5 under MuJoCo.
  const auto& learned = rowWhere(auc, "predictor", "learned", "label", "clean");
  EXPECT_GT(cell(auc, learned, "auc_bullet"), 0.9);
  EXPECT_GT(cell(auc, learned, "auc_mujoco"), 0.9);
}

TEST(ReportEngines, PagesShowTheSectionAndTheSnapshotsWhenRendered) {
  const auto dir = tempDir("engines_pages");
  const ReportOptions opt = fastOptions();
  const Report rep = computeReport(loadReportData(twoEngineDb(dir)), opt);
  const fs::path out = dir / "out";
  writeReport(rep, out.string(), opt);
  for (const auto& name : engineSectionTableNames()) EXPECT_TRUE(fs::is_regular_file(out / (name + ".csv"))) << name;
  const auto rows = readCsv(out / "engines_disagreements.csv");
  ASSERT_EQ(rows.size(), 1 + 8u);  // every pair, fewer than the default 20
  EXPECT_EQ(rows[0].back(), "snapshot_mujoco");
  std::string page = slurp(out / "index.html");
  EXPECT_NE(page.find("Every table but the Two engines section is over the bullet trials only (8 of the 16 stored)"),
            std::string::npos);
  EXPECT_NE(page.find("Cohen's kappa 0.333"), std::string::npos);
  EXPECT_NE(section(page, "engines_disagreements").find("Not rendered yet"), std::string::npos);
  EXPECT_EQ(page.find("<img src=\"engine_snapshots/"), std::string::npos);
  const std::string md = slurp(out / "summary.md");
  EXPECT_NE(md.find("## Two engines\n"), std::string::npos);
  EXPECT_NE(md.find("the clean label agrees in 0.667 of them, Cohen's kappa 0.333 ["), std::string::npos) << md;
  EXPECT_NE(md.find("## Two engines: the largest disagreements"), std::string::npos);
  EXPECT_EQ(md.find("engines_pairs"), std::string::npos);  // CSV only

  // Rendered (tools/engine_snapshots.py), then the pages written again: the images appear.
  fs::create_directories(out / "engine_snapshots");
  for (const auto& s : rep.engine_snapshots)
    for (const auto& f : s.files) std::ofstream(out / f) << "png";
  writeReport(rep, out.string(), opt);
  page = slurp(out / "index.html");
  EXPECT_NE(page.find("<img src=\"engine_snapshots/s3_config2_c0_r0_bullet.png\""), std::string::npos);
  EXPECT_NE(page.find("<img src=\"engine_snapshots/s3_config2_c0_r0_mujoco.png\""), std::string::npos);
  EXPECT_EQ(page.find("Not rendered yet"), std::string::npos);

  // A one-engine report into the same folder leaves no table of the section behind.
  writeReport(computeReport(loadReportData(syntheticDb(dir)), opt), out.string(), opt);
  for (const auto& name : engineSectionTableNames()) EXPECT_FALSE(fs::exists(out / (name + ".csv"))) << name;
  page = slurp(out / "index.html");
  EXPECT_EQ(page.find("Two engines"), std::string::npos);
  EXPECT_EQ(page.find("bullet trials only"), std::string::npos);
}

TEST(ReportCommand, TwoEnginesPrintTheAgreementAndDrawTheirPlots) {
  const std::string exe = GRIPSIM_EXE;
  if (exe.empty()) GTEST_SKIP() << "gripsim executable not built";
  const auto dir = tempDir("cli_engines");
  const std::string db = twoEngineDb(dir), out = (dir / "stdout.txt").string(), err = (dir / "stderr.txt").string();
  ASSERT_EQ(run(exe + " report " + db + " --out " + (dir / "r").string() + " --bootstrap 50 >" + out), 0);
  const std::string text = slurp(out);
  EXPECT_NE(text.find("report of campaign 'synthetic': 8 bullet trials, 8 used"), std::string::npos) << text;
  EXPECT_NE(text.find("engines bullet and mujoco: 6 paired trials; clean label agreement 0.667, kappa 0.333 ["),
            std::string::npos) << text;
  EXPECT_NE(text.find("quality AUC 1.000 and 0.778, difference -0.222 ["), std::string::npos) << text;
  for (const char* png : {"engines_auc.png", "engines_bland_altman.png", "auc.png"})
    EXPECT_TRUE(fs::is_regular_file(dir / "r" / png)) << png;
  EXPECT_EQ(text.find("without plots"), std::string::npos) << text;
  ASSERT_EQ(run(exe + " report " + db + " --engine mujoco --out " + (dir / "m").string() + " --bootstrap 20 --no-plots >" + out), 0);
  EXPECT_NE(slurp(out).find("8 mujoco trials, 6 used"), std::string::npos) << slurp(out);
  // Bad engines: one line, exit 2.
  const std::string plain = syntheticDb(dir);
  for (const auto& [args, expect] :
       {std::pair<std::string, std::string>{db + " --engine ode", "gripsim: error: --engine: unknown engine 'ode' (expected bullet or mujoco)\n"},
        {plain + " --engine mujoco", "gripsim: error: " + plain + ": holds no mujoco trials (its engines: bullet)\n"}}) {
    EXPECT_EQ(run(exe + " report " + args + " --out " + (dir / "x").string() + " --no-plots 2>" + err), 2) << args;
    EXPECT_EQ(slurp(err), expect);
  }
}

namespace {

// Shape difficulty against grip ranking: 6 shapes x 6 configurations x 8 trials. Shape s's
// configuration c has quality 10 s + c (lower is better) and 6 - s + c / 2 clean trials of 8:
// across shapes the better qualities hold more (pooled AUC above 0.5), within every shape the
// worse ones do (within-shape AUC below 0.5). Epsilon = -quality, the same ranking turned.
std::vector<TrialRecord> difficultyRecords() {
  std::vector<TrialRecord> out;
  std::uint64_t seed = 0;
  for (int s = 0; s < 6; ++s)
    for (int c = 0; c < 6; ++c)
      for (int t = 0; t < 8; ++t) {
        TrialRecord r;
        r.trial.key = {"shape" + std::to_string(s), c, t, 0};
        r.trial.rank = c + 1;
        r.trial.criteria[C1] = 10 * s + c;
        r.trial.criteria[C3] = c % 2;  // a second criterion, so that a fit has something to weigh
        r.trial.quality = 10 * s + c;
        r.trial.grasp_quality = 10 * s + c;
        r.trial.epsilon = -(10 * s + c);
        r.trial.conditions.mu = 0.3 + 0.1 * (t % 4);
        r.trial.conditions.weight = 1;
        r.trial.conditions.seed = ++seed;
        const bool ok = t < 6 - s + c / 2;
        r.result.status = ok ? TrialStatus::Success : TrialStatus::Failure;
        r.result.success = ok;
        r.result.outcome = ok ? TrialOutcome::Clean : TrialOutcome::Dropped;
        out.push_back(r);
      }
  return out;
}

std::string storeOf(const fs::path& dir, const std::string& name, const std::vector<TrialRecord>& records) {
  const std::string db = (dir / (name + ".db")).string();
  CampaignStore store(db, syntheticMeta());
  store.insert(records);
  return db;
}

// The within-shape AUC by brute force: every (clean, not clean) pair of trials of one shape.
double bruteWithinAuc(const std::vector<TrialRecord>& trials, double (*score)(const TrialRecord&)) {
  double wins = 0, pairs = 0;
  for (const auto& a : trials)
    for (const auto& b : trials)
      if (a.trial.key.shape == b.trial.key.shape && a.result.status == TrialStatus::Success &&
          b.result.status == TrialStatus::Failure && std::isfinite(score(a)) && std::isfinite(score(b))) {
        pairs += 1;
        wins += score(a) > score(b) ? 1 : score(a) == score(b) ? 0.5 : 0;
      }
  return wins / pairs;
}

double negQuality(const TrialRecord& r) { return -r.trial.quality; }
double negC3(const TrialRecord& r) { return -r.trial.criteria[C3]; }
double epsilonOf(const TrialRecord& r) { return r.trial.epsilon.value_or(NAN); }

}  // namespace

TEST(Report, WithinShapeAucAgreesWithABrutePairCountAndDiffersFromThePooled) {
  const auto dir = tempDir("within");
  for (const bool difficulty : {true, false}) {
    const std::vector<TrialRecord> records = difficulty ? difficultyRecords() : syntheticRecords();
    const Report rep = computeReport(loadReportData(storeOf(dir, difficulty ? "d" : "s", records)), fastOptions());
    for (const auto& [name, score] : {std::pair<std::string, double (*)(const TrialRecord&)>{"quality", negQuality},
                                      {"c3", negC3},
                                      {"epsilon", epsilonOf}}) {
      const PredictorStats& p = *rep.predictor(name);
      EXPECT_NEAR(p.auc_within, bruteWithinAuc(records, score), 1e-12) << name << " " << difficulty;
      EXPECT_LE(p.auc_within_lo, p.auc_within) << name;
      EXPECT_GE(p.auc_within_hi, p.auc_within) << name;
      EXPECT_EQ(p.within_replicates.size(), 200u) << name;
    }
    if (!difficulty) continue;
    const PredictorStats& q = *rep.predictor("quality");
    EXPECT_GT(q.auc, 0.7);         // pooled: the easy shapes have the good qualities
    EXPECT_LT(q.auc_within, 0.4);  // within: every shape's worse grips hold more
    EXPECT_LT(q.spearman_within, -0.9);
    EXPECT_EQ(q.n_shapes_both, 6);
    EXPECT_EQ(q.n_spearman_shapes, 6);
    // The verdict says the within-shape figure first, and the pooled one as such.
    ASSERT_FALSE(rep.verdict.empty());
    EXPECT_EQ(rep.verdict[0].rfind("Within shapes (6 of 6 shapes", 0), 0u) << rep.verdict[0];
    EXPECT_NE(rep.verdict[0].find("pooled over shapes"), std::string::npos) << rep.verdict[0];
    // Per shape: each shape's AUC over its own pairs (shape0: 6 6 7 7 8 8 clean of 8, worse
    // configurations holding more), and the table's rows.
    const ReportTable& shapes = *rep.table("shapes");
    ASSERT_EQ(shapes.rows.size(), 6u);
    for (const auto& row : shapes.rows) {
      EXPECT_EQ(cell(shapes, row, "n_trials"), 48);
      EXPECT_EQ(row[5].text, "both");
      std::vector<TrialRecord> own;
      for (const auto& r : records)
        if (r.trial.key.shape == row[0].text) own.push_back(r);
      EXPECT_NEAR(cell(shapes, row, "auc_quality"), bruteWithinAuc(own, negQuality), 1e-12) << row[0].text;
      EXPECT_LE(cell(shapes, row, "auc_quality_lo"), cell(shapes, row, "auc_quality")) << row[0].text;
      EXPECT_GE(cell(shapes, row, "auc_quality_hi"), cell(shapes, row, "auc_quality")) << row[0].text;
    }
    // Selection: the oracle is the ceiling of every pick, and the intervals hold the means.
    const ReportTable& sel = *rep.table("selection_summary");
    for (const auto& row : sel.rows) {
      if (!std::isfinite(cell(sel, row, "top1_rate"))) continue;
      EXPECT_GE(cell(sel, row, "oracle_top1"), cell(sel, row, "top1_rate")) << row[0].text;
      EXPECT_GE(cell(sel, row, "oracle_topk"), cell(sel, row, "topk_rate")) << row[0].text;
      EXPECT_GE(cell(sel, row, "oracle_top1"), cell(sel, row, "random_rate")) << row[0].text;
      EXPECT_LE(cell(sel, row, "top1_lo"), cell(sel, row, "top1_rate")) << row[0].text;
      EXPECT_GE(cell(sel, row, "top1_hi"), cell(sel, row, "top1_rate")) << row[0].text;
    }
    // The learned-against-sum selection test pairs the same picks as the selection summary.
    const ReportTable& test = *rep.table("learned_selection");
    ASSERT_TRUE(rep.learned_fitted);
    ASSERT_EQ(test.rows.size(), 2u);
    EXPECT_DOUBLE_EQ(cell(test, test.rows[0], "sum_rate"), cell(sel, rowOf(sel, "quality"), "top1_rate"));
    EXPECT_DOUBLE_EQ(cell(test, test.rows[0], "learned_rate"), cell(sel, rowOf(sel, "learned"), "top1_rate"));
    EXPECT_DOUBLE_EQ(cell(test, test.rows[1], "learned_rate"), cell(sel, rowOf(sel, "learned"), "topk_rate"));
    EXPECT_DOUBLE_EQ(cell(test, test.rows[0], "delta"),
                     cell(test, test.rows[0], "learned_rate") - cell(test, test.rows[0], "sum_rate"));
    // The gallery: per shape its rank-1 grip (c0, the lowest quality) and its most successful
    // (c4 and c5 hold 8 - s of 8; c4 ranks better), each with a trial of the majority label.
    const ReportTable& gallery = *rep.table("gallery");
    ASSERT_EQ(gallery.rows.size(), 12u);
    ASSERT_EQ(rep.gallery.size(), 12u);
    for (std::size_t i = 0; i < 12; i += 2) {
      EXPECT_EQ(gallery.rows[i][1].text, "rank 1");
      EXPECT_EQ(cell(gallery, gallery.rows[i], "config_id"), 0);
      EXPECT_EQ(gallery.rows[i + 1][1].text, "most successful");
      EXPECT_EQ(cell(gallery, gallery.rows[i + 1], "config_id"), 4);
      EXPECT_EQ(cell(gallery, gallery.rows[i + 1], "n_clean"), 8 - static_cast<double>(i / 2));
      EXPECT_EQ(gallery.rows[i + 1][15].text, i / 2 <= 4 ? "clean" : "dropped");  // shape5's c4: 3 of 8
    }
    EXPECT_EQ(rep.gallery[1].files[1], "gallery/shape0_config4_end.png");
    // Shape s: its best configuration by the sum (c0) holds 6 - s of 8, its most successful (c4, c5) 8 - s.
    EXPECT_DOUBLE_EQ(cell(sel, rowOf(sel, "quality"), "oracle_top1"), 33.0 / 48);
    EXPECT_DOUBLE_EQ(cell(sel, rowOf(sel, "quality"), "top1_rate"), 21.0 / 48);
  }
}

TEST(Report, ASmallAllCleanCampaignIsStatedNotBroken) {
  const auto dir = tempDir("small");
  // 16 trials, all clean: two shapes, two configurations each, four conditions.
  std::vector<TrialRecord> records;
  for (int i = 0; i < 16; ++i) {
    TrialRecord r;
    r.trial.key = {i < 8 ? "duck" : "star", i / 4 % 2, i % 4, 0};
    r.trial.rank = 1 + i / 4 % 2;
    for (int k = 0; k < kNumCriteria; ++k) r.trial.criteria[static_cast<std::size_t>(k)] = 0.1 * (k + 1) + i / 4;
    r.trial.quality = 3 + i / 4;
    r.trial.grasp_quality = 2 + i / 4;
    r.trial.epsilon = 0.1;
    r.trial.conditions.mu = 0.5;
    r.trial.conditions.weight = 1;
    r.trial.conditions.seed = static_cast<std::uint64_t>(i + 1);
    r.result.status = TrialStatus::Success;
    r.result.success = true;
    r.result.outcome = TrialOutcome::Clean;
    records.push_back(r);
  }
  const std::string db = storeOf(dir, "small", records);
  const ReportOptions opt = fastOptions();
  const Report rep = computeReport(loadReportData(db), opt);
  EXPECT_FALSE(rep.learned_fitted);
  EXPECT_NE(rep.learned_note.find("a fit needs at least 5 shapes and 20 trials of each outcome"), std::string::npos)
      << rep.learned_note;
  EXPECT_TRUE(rep.warnings.empty());
  EXPECT_FALSE(rep.intervals_meaningful);
  EXPECT_NE(rep.predictor("quality")->why_undefined.find("one outcome only"), std::string::npos);
  EXPECT_NE(rep.predictor("learned")->why_undefined.find("no learned fit"), std::string::npos);
  for (const char* name : {"calibration", "reliability", "learned_weights", "learned_folds", "learned_selection"})
    EXPECT_NE(rep.table(name)->note.find("No learned fit"), std::string::npos) << name;
  const fs::path out = dir / "out";
  fs::create_directories(out);
  std::ofstream(out / "weights.json") << "{}";  // a stale one: must not be left to read as this campaign's
  writeReport(rep, out.string(), opt);
  EXPECT_FALSE(fs::exists(out / "weights.json"));
  const std::regex nan("\\bnan\\b", std::regex::icase);
  for (const auto& entry : fs::directory_iterator(out)) {
    const std::string text = slurp(entry.path());
    EXPECT_FALSE(std::regex_search(text, nan)) << entry.path();
  }
  const std::string page = slurp(out / "index.html");
  EXPECT_NE(page.find("not meaningful"), std::string::npos);
  EXPECT_NE(page.find("one outcome only"), std::string::npos);
  EXPECT_NE(page.find("No learned weights"), std::string::npos);
  EXPECT_LT(page.find("Verdict"), page.find("Criteria against success"));

  const std::string exe = GRIPSIM_EXE;
  if (exe.empty()) GTEST_SKIP() << "gripsim executable not built";
  const std::string stdout_file = (dir / "stdout.txt").string(), err = (dir / "stderr.txt").string();
  ASSERT_EQ(run(exe + " report " + db + " --out " + (dir / "cli").string() + " --bootstrap 20 >" + stdout_file +
                " 2>" + err),
            0);
  EXPECT_EQ(slurp(err), "");  // no warning, plots drawn
  EXPECT_FALSE(std::regex_search(slurp(stdout_file), nan)) << slurp(stdout_file);
  EXPECT_NE(slurp(stdout_file).find("learned weights: not fitted"), std::string::npos) << slurp(stdout_file);
  EXPECT_FALSE(fs::exists(dir / "cli" / "weights.json"));
}

namespace {

// Three shapes of held or clean trials with wrench figures, c1 = quality = 1 - epsilon:
//   shape a: c1 0.1 ... 0.6, force 60 50 40 30 20 10 (better grips stronger: oriented +1),
//            torque 1 ... 6 (-1), ratio NaN for the first trial, then 0.5 0.4 0.3 0.2 0.1 (+1);
//   shape b: c1 0.1 ... 0.5, force 10 30 20 40 50 (oriented -0.9), torque 5 4 3 2 1 (+1),
//            ratio 1 ... 5 (-1);
//   shape c: four trials (below the five a shape's Spearman needs), force rising with c1.
// Besides, a dropped trial of each shape with a force of 999 (not held: left out), and a
// held trial of shape a without any wrench figure (the LP had none).
std::vector<TrialRecord> wrenchRecords() {
  struct Row {
    const char* shape;
    double c1;
    TrialOutcome outcome;
    double force, torque, ratio;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Row> rows;
  const double fa[] = {60, 50, 40, 30, 20, 10}, ra[] = {nan, 0.5, 0.4, 0.3, 0.2, 0.1};
  for (int i = 0; i < 6; ++i)
    rows.push_back({"a", 0.1 * (i + 1), i % 2 ? TrialOutcome::Held : TrialOutcome::Clean, fa[i], double(i + 1), ra[i]});
  const double fb[] = {10, 30, 20, 40, 50};
  for (int i = 0; i < 5; ++i)
    rows.push_back({"b", 0.1 * (i + 1), TrialOutcome::Clean, fb[i], double(5 - i), double(i + 1)});
  for (int i = 0; i < 4; ++i) rows.push_back({"c", 0.1 * (i + 1), TrialOutcome::Clean, 10.0 * (i + 1), 1.0 * i, 1});
  for (const char* s : {"a", "b", "c"}) rows.push_back({s, 0.05, TrialOutcome::Dropped, 999, 999, 999});
  rows.push_back({"a", 0.65, TrialOutcome::Held, nan, nan, nan});
  std::vector<TrialRecord> out;
  int seed = 0;
  for (const Row& row : rows) {
    TrialRecord r;
    r.trial.key = {row.shape, seed, 0, 0};  // one configuration per trial
    r.trial.rank = 1;
    r.trial.criteria[C1] = row.c1;
    r.trial.quality = row.c1;
    r.trial.epsilon = 1 - row.c1;
    r.trial.conditions.seed = static_cast<std::uint64_t>(++seed);
    r.result.outcome = row.outcome;
    r.result.status = row.outcome == TrialOutcome::Clean ? TrialStatus::Success : TrialStatus::Failure;
    r.result.success = row.outcome == TrialOutcome::Clean;
    r.result.wrench_force_n = row.force;
    r.result.wrench_torque_nmm = row.torque;
    r.result.wrench_force_ratio = row.ratio;
    if (std::isnan(row.force)) r.result.wrench_note = "no contacts";
    out.push_back(r);
  }
  return out;
}

}  // namespace

TEST(Report, WrenchSpaceSpearmanIsWithinShapesOrientedAndOverHeldTrialsWithAFigure) {
  const auto dir = tempDir("wrench");
  const std::vector<TrialRecord> records = wrenchRecords();
  const Report rep = computeReport(loadReportData(storeOf(dir, "wrench", records)), fastOptions());
  const ReportTable& t = *rep.table("wrench");
  // Every criterion row of the criteria table, in its order.
  ASSERT_EQ(t.rows.size(), rep.table("criteria")->rows.size());
  for (const std::string name : {"quality", "c1", "epsilon"}) {
    const auto& row = rowOf(t, name);
    EXPECT_EQ(cell(t, row, "n_trials"), 6 + 5 + 4) << name;  // held or clean, with a force
    EXPECT_EQ(cell(t, row, "n_shapes"), 2) << name;          // shape c has four
    EXPECT_NEAR(cell(t, row, "force_within"), (1 - 0.9) / 2, 1e-12) << name;
    EXPECT_NEAR(cell(t, row, "torque_within"), 0, 1e-12) << name;
    EXPECT_NEAR(cell(t, row, "ratio_within"), 0, 1e-12) << name;
    EXPECT_LE(cell(t, row, "force_within_lo"), cell(t, row, "force_within"));
    EXPECT_GE(cell(t, row, "force_within_hi"), cell(t, row, "force_within"));
    // Pooled: every held trial with a force at once, oriented (better first).
    std::vector<double> score, force;
    for (const auto& r : records)
      if (physics::heldOrClean(r.result.outcome) && std::isfinite(r.result.wrench_force_n)) {
        score.push_back(-r.trial.criteria[C1]);
        force.push_back(r.result.wrench_force_n);
      }
    EXPECT_NEAR(cell(t, row, "force_pooled"), spearmanCorrelation(score, force), 1e-12) << name;
  }
  EXPECT_EQ(rowOf(t, "quality")[1].text, "lower");
  EXPECT_EQ(rowOf(t, "epsilon")[1].text, "higher");
  // A criterion constant within every shape has no Spearman.
  EXPECT_TRUE(std::isnan(cell(t, rowOf(t, "c5"), "force_within")));

  // Without any wrench figure the table says so and has no rows.
  std::vector<TrialRecord> none = records;
  for (auto& r : none) r.result.wrench_force_n = r.result.wrench_torque_nmm = r.result.wrench_force_ratio = NAN;
  const Report bare = computeReport(loadReportData(storeOf(dir, "bare", none)), fastOptions());
  EXPECT_TRUE(bare.table("wrench")->rows.empty());
  EXPECT_NE(bare.table("wrench")->note.find("No clean or held trial"), std::string::npos);
}

// The two engines' wrench figures of twoEngineRecords's trials: the pairs both held are s0, s1,
// s2 and s7; Bullet 10 20 30 40 N, MuJoCo 11 30 27 and none for s7; s3 (Bullet dropped) 5 and 50.
TEST(ReportEngines, WrenchSpaceMedianRatioAndLimitsOfAgreementMatchTheHandComputedFigures) {
  const auto dir = tempDir("engines_wrench");
  std::vector<TrialRecord> records = twoEngineRecords();
  const std::map<std::string, std::pair<double, double>> force{
      {"s0", {10, 11}}, {"s1", {20, 30}}, {"s2", {30, 27}}, {"s7", {40, NAN}}, {"s3", {5, 50}}};
  for (auto& r : records) {
    const auto it = force.find(r.trial.key.shape);
    if (it == force.end()) continue;
    const bool bullet = r.trial.key.engine == EngineKind::Bullet;
    r.result.wrench_force_n = bullet ? it->second.first : it->second.second;
    r.result.grip_force_n = 30;
  }
  const Report rep = computeReport(loadReportData(storeOf(dir, "engines", records)), fastOptions());
  const ReportTable& t = *rep.table("engines_wrench");
  const auto& f = rowOf(t, "wrench_force_n");
  EXPECT_EQ(cell(t, f, "n_pairs"), 3);
  EXPECT_EQ(cell(t, f, "only_bullet"), 1);
  EXPECT_EQ(cell(t, f, "only_mujoco"), 0);
  EXPECT_DOUBLE_EQ(cell(t, f, "mean_bullet"), 20);
  EXPECT_DOUBLE_EQ(cell(t, f, "mean_mujoco"), 68.0 / 3);
  EXPECT_NEAR(cell(t, f, "median_ratio"), 1.1, 1e-12);  // 1.1, 1.5, 0.9
  EXPECT_NEAR(cell(t, f, "within_20pct"), 2.0 / 3, 1e-12);
  EXPECT_NEAR(cell(t, f, "bias"), 8.0 / 3, 1e-12);  // differences 1, 10, -3
  const double sd = std::sqrt((std::pow(1 - 8.0 / 3, 2) + std::pow(10 - 8.0 / 3, 2) + std::pow(-3 - 8.0 / 3, 2)) / 2);
  EXPECT_NEAR(cell(t, f, "sd"), sd, 1e-12);
  EXPECT_NEAR(cell(t, f, "loa_lo"), 8.0 / 3 - 1.96 * sd, 1e-12);
  EXPECT_LE(cell(t, f, "ratio_lo"), cell(t, f, "ratio_hi"));
  // On the ratio: the logarithms of 1.1, 1.5 and 0.9.
  const double l[] = {std::log(1.1), std::log(1.5), std::log(0.9)}, lm = (l[0] + l[1] + l[2]) / 3;
  const double lsd = std::sqrt((std::pow(l[0] - lm, 2) + std::pow(l[1] - lm, 2) + std::pow(l[2] - lm, 2)) / 2);
  EXPECT_NEAR(cell(t, f, "ratio_loa_lo"), std::exp(lm - 1.96 * lsd), 1e-12);
  EXPECT_NEAR(cell(t, f, "ratio_loa_hi"), std::exp(lm + 1.96 * lsd), 1e-12);
  const auto& g = rowOf(t, "grip_force_n");
  EXPECT_EQ(cell(t, g, "n_pairs"), 4);
  EXPECT_DOUBLE_EQ(cell(t, g, "median_ratio"), 1);
  EXPECT_DOUBLE_EQ(cell(t, g, "within_20pct"), 1);
  EXPECT_EQ(cell(t, rowOf(t, "wrench_torque_nmm"), "n_pairs"), 0);
  // The pairs table carries both engines' figures for the plot.
  const ReportTable& pairs = *rep.table("engines_pairs");
  EXPECT_DOUBLE_EQ(cell(pairs, rowOf(pairs, "s1"), "wrench_force_n_mujoco"), 30);
}
