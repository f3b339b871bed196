// The report's Two engines section over a list of engines: the pairs it compares, and that a
// pair's tables are the same whether the store holds two engines or more (then each pair's
// tables carry the pair's names).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "gripsim/report/report.hpp"
#include "report_internal.hpp"

using namespace gripsim;
using namespace gripsim::physics;
using namespace gripsim::report;
using gripsim::campaign::TrialRecord;

namespace {

// Eight shapes, two configurations each, run by Bullet and MuJoCo: a trial is clean when its c1
// is below the engine's threshold (0.5 Bullet, 0.6 MuJoCo), else dropped.
std::vector<TrialRecord> records() {
  std::vector<TrialRecord> out;
  for (int shape = 0; shape < 8; ++shape)
    for (int config = 0; config < 2; ++config)
      for (const EngineKind e : {EngineKind::Bullet, EngineKind::Mujoco}) {
        TrialRecord r;
        const double c1 = 0.1 * shape + 0.15 * config;
        r.trial.key = {"s" + std::to_string(shape), config + 1, 0, 0, e};
        r.trial.rank = config + 1;
        r.trial.criteria[C1] = c1;
        r.trial.quality = c1;
        r.trial.epsilon = 1 - c1;
        r.trial.conditions.seed = static_cast<std::uint64_t>(10 * shape + config);
        const bool clean = c1 < (e == EngineKind::Bullet ? 0.5 : 0.6);
        r.result.outcome = clean ? TrialOutcome::Clean : TrialOutcome::Dropped;
        r.result.status = clean ? TrialStatus::Success : TrialStatus::Failure;
        r.result.success = clean;
        if (!clean) r.result.failure_reason = "dropped during lift";
        r.result.rotation_out_of_plane_deg = clean ? 2 + c1 : 80;
        r.result.in_hand_shift_mm = e == EngineKind::Bullet ? 1 : 1.5;
        out.push_back(r);
      }
  return out;
}

ReportOptions options() {
  ReportOptions o;
  o.bootstrap = 50;
  o.plots = false;
  return o;
}

// The section over the named engines, engines[0] the primary; [k] takes the trials of kinds[k].
Report section(const std::vector<std::string>& names, const std::vector<EngineKind>& kinds) {
  const ReportData all{"test.db", "test", records()};
  std::vector<detail::EngineTrials> engines;
  for (std::size_t k = 0; k < names.size(); ++k) engines.push_back({names[k], detail::engineData(all, kinds[k])});
  Report rep;
  rep.engine = names[0];
  const detail::Prepared prep = detail::prepare(engines[0].data, options(), names[0] + " ");
  detail::addEngineSection(rep, engines, 0, prep, options());
  return rep;
}

bool sameCell(const ReportCell& a, const ReportCell& b) {
  return a.text == b.text && a.numeric == b.numeric &&
         (a.number == b.number || (std::isnan(a.number) && std::isnan(b.number)));
}

void expectSameRows(const ReportTable& a, const ReportTable& b) {
  ASSERT_EQ(a.rows.size(), b.rows.size()) << a.name;
  for (std::size_t r = 0; r < a.rows.size(); ++r) {
    ASSERT_EQ(a.rows[r].size(), b.rows[r].size()) << a.name;
    for (std::size_t c = 0; c < a.rows[r].size(); ++c)
      EXPECT_TRUE(sameCell(a.rows[r][c], b.rows[r][c])) << a.name << " row " << r << " column " << c;
  }
}

}  // namespace

TEST(EngineSection, PairsAreEveryTwoEnginesInOrder) {
  using P = std::vector<std::pair<std::size_t, std::size_t>>;
  EXPECT_EQ(detail::enginePairIndices(1), P{});
  EXPECT_EQ(detail::enginePairIndices(2), (P{{0, 1}}));
  EXPECT_EQ(detail::enginePairIndices(3), (P{{0, 1}, {0, 2}, {1, 2}}));
  EXPECT_EQ(detail::enginePairIndices(4).size(), 6u);
}

TEST(EngineSection, TwoEnginesGetTheSectionsNamesAsTheyAre) {
  const Report rep = section({"bullet", "mujoco"}, {EngineKind::Bullet, EngineKind::Mujoco});
  std::vector<std::string> names;
  for (const auto& t : rep.tables) names.push_back(t.name);
  EXPECT_EQ(names, engineSectionTableNames());
  for (const auto& name : names) EXPECT_TRUE(inEngineSection(name)) << name;
  EXPECT_FALSE(inEngineSection("engine"));
  EXPECT_FALSE(inEngineSection("criteria"));
  ASSERT_EQ(rep.engine_pairs.size(), 1u);
  EXPECT_EQ(rep.engine_pairs[0].engines, (std::array<std::string, 2>{"bullet", "mujoco"}));
  EXPECT_EQ(rep.engine_pairs[0].tables, "");
  EXPECT_EQ(rep.table("engines_headline")->title, "Two engines: the headline figures under each");
  // c1 0.5 and 0.55 are clean under MuJoCo only: 14 of 16 labels alike.
  EXPECT_EQ(rep.engine_pairs[0].pairs, 16);
  EXPECT_NEAR(rep.engine_pairs[0].clean_agreement, 14.0 / 16, 1e-12);
}

TEST(EngineSection, ThreeEnginesCompareEachPairUnderItsNames) {
  const Report two = section({"bullet", "mujoco"}, {EngineKind::Bullet, EngineKind::Mujoco});
  // A third engine that graded every trial as MuJoCo did.
  const Report three = section({"bullet", "mujoco", "third"}, {EngineKind::Bullet, EngineKind::Mujoco, EngineKind::Mujoco});
  ASSERT_EQ(three.engine_pairs.size(), 3u);
  const std::vector<std::array<std::string, 2>> expected{{"bullet", "mujoco"}, {"bullet", "third"}, {"mujoco", "third"}};
  for (std::size_t p = 0; p < expected.size(); ++p) {
    EXPECT_EQ(three.engine_pairs[p].engines, expected[p]);
    EXPECT_EQ(three.engine_pairs[p].tables, "_" + expected[p][0] + "_" + expected[p][1]);
  }
  // Every engine's counts in one table; then each pair's tables, in the section's order.
  ASSERT_EQ(three.tables.size(), 1 + 3 * (engineSectionTableNames().size() - 1));
  EXPECT_EQ(three.tables[0].name, "engines");
  EXPECT_EQ(three.tables[0].rows.size(), 3u);
  expectSameRows(*two.table("engines"), ReportTable{"", "", "", {}, {three.tables[0].rows[0], three.tables[0].rows[1]}});
  for (std::size_t p = 0; p < expected.size(); ++p)
    for (std::size_t k = 1; k < engineSectionTableNames().size(); ++k) {
      const ReportTable& t = three.tables[1 + p * (engineSectionTableNames().size() - 1) + (k - 1)];
      EXPECT_EQ(t.name, engineSectionTableNames()[k] + three.engine_pairs[p].tables);
      EXPECT_TRUE(inEngineSection(t.name)) << t.name;
      EXPECT_EQ(t.title.rfind("Two engines, " + expected[p][0] + " and " + expected[p][1] + ":", 0), 0u) << t.title;
    }
  // Bullet against MuJoCo: the tables of the store of two, under their names.
  for (const auto& name : engineSectionTableNames()) {
    if (name == "engines") continue;
    const ReportTable* of_three = three.table(name + "_bullet_mujoco");
    ASSERT_TRUE(of_three) << name;
    EXPECT_EQ(of_three->columns, two.table(name)->columns) << name;
    expectSameRows(*two.table(name), *of_three);
  }
  // The third agrees with MuJoCo on every label; against Bullet it is MuJoCo.
  EXPECT_DOUBLE_EQ(three.engine_pairs[2].clean_agreement, 1.0);
  EXPECT_EQ(three.engine_pairs[1].clean_agreement, three.engine_pairs[0].clean_agreement);
  EXPECT_EQ(three.engine_pairs[1].quality_auc, three.engine_pairs[0].quality_auc);
  // The listed disagreements' snapshots point to their pair's table, under the pair's names.
  ASSERT_FALSE(three.engine_snapshots.empty());
  for (const auto& s : three.engine_snapshots) {
    ASSERT_TRUE(three.table(s.table)) << s.table;
    EXPECT_EQ(s.table, "engines_disagreements_" + s.engines[0] + "_" + s.engines[1]);
  }
}
