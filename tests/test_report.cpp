// The criterion-versus-success report on a synthetic campaign database, written through the
// campaign store, where success is a known function of one criterion (c3): the report must
// recover it, its AUC must agree with an independent pair count, and bad databases must get
// a clear one-line error through the command.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "gripsim/error.hpp"
#include "gripsim/campaign/campaign_store.hpp"
#include "gripsim/report/report.hpp"
#include "temp_dir.hpp"

using namespace gripsim;
using namespace gripsim::physics;
using namespace gripsim::campaign;
using namespace gripsim::report;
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
// succeeds when c3 plus small noise is below 0.5 (so c3 predicts, c5 does not); every 23rd
// trial is unstable; epsilon is stored for two configurations in three.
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

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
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
  // The learned weights find c3 (leave-one-shape-out) and the other nine barely matter.
  EXPECT_GT(rep.predictor("learned")->auc, 0.9);
  const ReportTable* w = rep.table("learned_weights");
  ASSERT_TRUE(w);
  for (const auto& row : w->rows) {
    if (row[0].text == "c3" || row[0].text == "intercept") continue;
    EXPECT_LT(std::abs(row[3].number), std::abs(w->rows[C3][3].number) / 3) << row[0].text;  // per sd
  }
  EXPECT_LT(w->rows[C3][2].number, 0);  // lower c3, more success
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
  EXPECT_EQ(rows[0], (std::vector<std::string>{"criterion", "auc", "auc_lo", "auc_hi", "average_precision", "spearman"}));
  const std::vector<std::string> names{"c1", "c2", "c3", "c4", "c5", "c6", "s1", "s2", "s3", "s4", "g1", "g2",
                                       "quality", "grasp_quality", "epsilon", "learned"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    ASSERT_EQ(rows[i + 1].size(), 6u) << names[i];
    EXPECT_EQ(rows[i + 1][0], names[i]);
    EXPECT_NEAR(std::stod(rows[i + 1][1]), rep.predictor(names[i])->auc, 1e-5) << names[i];
  }
  for (const char* f : {"index.html", "summary.md", "baselines.csv", "selection.csv", "selection_summary.csv",
                        "calibration.csv", "reliability.csv", "conditions.csv", "learned_weights.csv", "measures.csv",
                        "roc.csv", "configurations.csv", "status.csv"})
    EXPECT_TRUE(fs::is_regular_file(dir / "out" / f)) << f;
  EXPECT_NE(slurp(dir / "out" / "summary.md").find("41 unstable"), std::string::npos);
  EXPECT_NE(slurp(dir / "out" / "index.html").find("Plots are missing"), std::string::npos);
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
  for (const char* png : {"auc.png", "roc.png", "selection.png", "reliability.png", "conditions.png",
                          "learned_weights.png", "measures.png", "spearman.png"}) {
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
