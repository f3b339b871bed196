// The SQLite campaign store: schema and meta, refusal of other campaigns, resume keys, CSV
// export order and content, merge of shards.
#include <gtest/gtest.h>

#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "campaign_fakes.hpp"
#include "gripsim/error.hpp"

using namespace gripsim;

using namespace gripsim::physics;
using namespace gripsim::campaign;
using namespace gripsim::campaign::testing;

namespace {

std::vector<TrialRecord> records(const Plan& plan, std::size_t from, std::size_t to) {
  std::vector<TrialRecord> out;
  for (std::size_t i = from; i < to; ++i) {
    TrialRecord r;
    r.trial = plan.trials[i];
    r.result = fakeTrialResult(plan.rankings[static_cast<std::size_t>(r.trial.shape_index)]
                                   .configs[static_cast<std::size_t>(r.trial.key.config_id)].config,
                               r.trial.conditions);
    r.wall_s = 0.001 * static_cast<double>(i);
    out.push_back(r);
  }
  return out;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void exec(sqlite3* h, const std::string& sql) {
  char* msg = nullptr;
  ASSERT_EQ(sqlite3_exec(h, sql.c_str(), nullptr, nullptr, &msg), SQLITE_OK) << (msg ? msg : "") << "\n" << sql;
}

// Rewrites a store into the layout of the builds before engines: the same trials table
// without the engine column, keyed by the other four.
void toLayoutBeforeEngines(const std::string& db) {
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(h, "SELECT sql FROM sqlite_master WHERE name = 'trials'", -1, &st, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  std::string ddl = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
  sqlite3_finalize(st);
  for (const std::string cut : {", engine TEXT NOT NULL", ", engine)"}) {
    const auto at = ddl.find(cut);
    ASSERT_NE(at, std::string::npos) << ddl;
    ddl.replace(at, cut.size(), cut.back() == ')' ? ")" : "");
  }
  std::string cols;
  ASSERT_EQ(sqlite3_prepare_v2(h, "PRAGMA table_info(trials)", -1, &st, nullptr), SQLITE_OK);
  while (sqlite3_step(st) == SQLITE_ROW) {
    const std::string name = reinterpret_cast<const char*>(sqlite3_column_text(st, 1));
    if (name != "engine") cols += (cols.empty() ? "" : ", ") + name;
  }
  sqlite3_finalize(st);
  exec(h, "ALTER TABLE trials RENAME TO trials_new; " + ddl + "; INSERT INTO trials SELECT " + cols +
              " FROM trials_new; DROP TABLE trials_new;");
  sqlite3_close(h);
}

std::vector<std::string> columnsOf(const std::string& db) {
  sqlite3* h = nullptr;
  sqlite3_open(db.c_str(), &h);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(h, "PRAGMA table_info(trials)", -1, &st, nullptr);
  std::vector<std::string> names;
  while (sqlite3_step(st) == SQLITE_ROW) names.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(st, 1)));
  sqlite3_finalize(st);
  sqlite3_close(h);
  return names;
}

bool hasColumn(const std::string& db, const std::string& name) {
  const auto names = columnsOf(db);
  return std::find(names.begin(), names.end(), name) != names.end();
}

Campaign twoEngineCampaign() { return parseCampaign(fakeCampaignText() + "engines: [bullet, mujoco]\n", "fake.yaml", "."); }

}  // namespace

TEST(CampaignStore, ReopensAndResumesFinishedKeys) {
  const auto db = tempPath("reopen.db").string();
  const Campaign c = fakeCampaign();
  const Plan plan = fakePlan(c);
  ASSERT_EQ(plan.trials.size(), 240u);
  const StoreMeta meta = makeStoreMeta(c, "gripsim test", 1, 1);
  {
    CampaignStore s(db, meta);
    EXPECT_EQ(s.trialCount(), 0);
    s.insert(records(plan, 0, 50));
    s.insert(records(plan, 100, 120));
  }
  CampaignStore s(db, meta);
  EXPECT_EQ(s.trialCount(), 70);
  const auto keys = s.finishedKeys();
  ASSERT_EQ(keys.size(), 70u);
  EXPECT_TRUE(keys.count(plan.trials[0].key));
  EXPECT_TRUE(keys.count(plan.trials[119].key));
  EXPECT_FALSE(keys.count(plan.trials[50].key));
  // A key stored twice is a bug, refused by the UNIQUE key.
  EXPECT_THROW(s.insert(records(plan, 10, 11)), std::runtime_error);
  EXPECT_EQ(s.trialCount(), 70);

  const StoreMeta read = readStoreMeta(db);
  EXPECT_EQ(read.definition, c.canonical());
  EXPECT_EQ(read.version, "gripsim test");
  EXPECT_EQ(read.campaign, "fake");
  EXPECT_NE(read.selection.find("mu=0.4"), std::string::npos);
  EXPECT_EQ(integrityCheck(db), "ok");
}

TEST(CampaignStore, UsesWriteAheadLogging) {
  const auto db = tempPath("wal.db").string();
  const Campaign c = fakeCampaign();
  CampaignStore s(db, makeStoreMeta(c, "v", 1, 1));
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(h, "PRAGMA journal_mode", -1, &st, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "wal");
  sqlite3_finalize(st);
  sqlite3_close(h);
}

TEST(CampaignStore, RefusesAnotherCampaignOrVersion) {
  const auto db = tempPath("refuse.db").string();
  const Campaign c = fakeCampaign();
  { CampaignStore s(db, makeStoreMeta(c, "gripsim 1", 1, 1)); }
  std::string other_text = fakeCampaignText();
  other_text.replace(other_text.find("seed: 99"), 8, "seed: 98");
  const Campaign other = parseCampaign(other_text, "fake.yaml", ".");
  const std::string e1 = errorOf([&] { CampaignStore s(db, makeStoreMeta(other, "gripsim 1", 1, 1)); });
  EXPECT_EQ(e1, db + ": holds campaign 'fake' with a different definition than the campaign being run; "
                     "use another database or delete this one");
  const std::string e2 = errorOf([&] { CampaignStore s(db, makeStoreMeta(c, "gripsim 2", 1, 1)); });
  EXPECT_NE(e2.find("was written by gripsim 1, not gripsim 2"), std::string::npos) << e2;
  // Another shard of the same campaign is the same definition: accepted.
  EXPECT_NO_THROW(CampaignStore(db, makeStoreMeta(c, "gripsim 1", 2, 3)));

  // The same definition ranked differently by another build: refused.
  const auto db2 = tempPath("refuse_plan.db").string();
  Plan plan = fakePlan(c);
  StoreMeta m = makeStoreMeta(c, "gripsim 1", 1, 1);
  m.plan = planFingerprint(plan);
  EXPECT_EQ(m.plan.rfind("240 trials ", 0), 0u) << m.plan;
  { CampaignStore s(db2, m); }
  EXPECT_NO_THROW(CampaignStore(db2, m));
  plan.trials[17].criteria[3] += 1e-9;
  StoreMeta moved = m;
  moved.plan = planFingerprint(plan);
  EXPECT_NE(moved.plan, m.plan);
  const std::string e3 = errorOf([&] { CampaignStore s(db2, moved); });
  EXPECT_NE(e3.find("whose ranking differs from the campaign being run"), std::string::npos) << e3;
  EXPECT_EQ(readStoreMeta(db2).plan, m.plan);
}

TEST(CampaignStore, NeverMixesTrialsRankedByLearnedWeightsAndByTheSum) {
  const Campaign c = fakeCampaign();
  StoreMeta sum = makeStoreMeta(c, "gripsim 1", 1, 1);
  EXPECT_EQ(sum.ranking, "quality");
  StoreMeta learned = sum;
  learned.ranking = "learned_score weights=w.json campaign=x fnv1a64=0123456789abcdef";
  learned.definition += "ranking " + learned.ranking + "\n";
  const auto db = tempPath("ranking.db").string();
  { CampaignStore s(db, learned); }
  EXPECT_EQ(readStoreMeta(db).ranking, learned.ranking);
  EXPECT_NO_THROW(CampaignStore(db, learned));  // resumes itself
  EXPECT_EQ(errorOf([&] { CampaignStore s(db, sum); }),
            db + ": holds trials of campaign 'fake' ranked by " + learned.ranking +
                ", not by quality as the campaign being run: a campaign ranked by learned weights is never mixed "
                "with one ranked otherwise; use another database");
  // Merge: the same refusal between shards.
  const auto a = tempPath("ranking_a.db").string(), out = tempPath("ranking_out.db").string();
  { CampaignStore s(a, sum); }
  EXPECT_NE(errorOf([&] { mergeStores(out, {a, db}); }).find(db + ": holds trials of campaign 'fake' ranked by"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CampaignStore, RefusesFilesThatAreNotCampaignDatabases) {
  const auto junk = tempPath("junk.db").string();
  std::ofstream(junk) << "this is not sqlite, not at all; it is long enough to have a header........";
  const Campaign c = fakeCampaign();
  EXPECT_NE(errorOf([&] { CampaignStore s(junk, makeStoreMeta(c, "v", 1, 1)); }).find(junk + ": "), std::string::npos);
  EXPECT_NE(errorOf([&] { exportText(junk); }).find(junk + ": "), std::string::npos);
  EXPECT_EQ(errorOf([&] { exportText("/nonexistent/x.db"); }), "/nonexistent/x.db: no such database");
  // An SQLite file of some other program.
  const auto foreign = tempPath("foreign.db").string();
  sqlite3* h = nullptr;
  sqlite3_open(foreign.c_str(), &h);
  sqlite3_exec(h, "CREATE TABLE meta(key, value)", nullptr, nullptr, nullptr);
  sqlite3_close(h);
  EXPECT_NE(errorOf([&] { exportText(foreign); }).find("not a gripsim campaign database"), std::string::npos);
}

// A database without tables (an empty file, or one a run left when the disk filled while
// creating it) is started afresh; one with tables is not; a file that is not SQLite is refused.
TEST(CampaignStore, StartsADatabaseWithoutTablesAfresh) {
  const Campaign c = fakeCampaign();
  const Plan plan = fakePlan(c);
  EXPECT_TRUE(isFreshStore(tempPath("missing.db").string()));
  const auto empty = tempPath("empty.db").string();
  std::ofstream(empty).flush();
  const auto wal_only = tempPath("wal_only.db").string();  // page 1 written, no schema
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(wal_only.c_str(), &h), SQLITE_OK);
  sqlite3_exec(h, "PRAGMA journal_mode=WAL; CREATE TABLE t(x); DROP TABLE t;", nullptr, nullptr, nullptr);
  sqlite3_close(h);
  for (const auto& db : {empty, wal_only}) {
    EXPECT_TRUE(isFreshStore(db)) << db;
    {
      CampaignStore s(db, makeStoreMeta(c, "v", 1, 1));
      s.insert(records(plan, 0, 3));
    }
    EXPECT_FALSE(isFreshStore(db)) << db;
    EXPECT_EQ(lines(exportText(db)).size(), 4u) << db;
  }
  const auto junk = tempPath("junk_fresh.db").string();
  std::ofstream(junk) << "this is not sqlite, not at all; it is long enough to have a header........";
  EXPECT_NE(errorOf([&] { isFreshStore(junk); }).find(junk + ": "), std::string::npos);
}

// Two runs that start on the same new database together: one creates it, the other waits
// for that and then resumes it (never "database is locked" or "table meta already exists").
TEST(CampaignStore, TwoStoresCreatingOneDatabaseTogetherBothOpenIt) {
  const Campaign c = fakeCampaign();
  const auto db = tempPath("together.db").string();
  for (int round = 0; round < 20; ++round) {
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(db + suffix);
    std::string errors[2];
    auto open = [&](std::string& error) {
      try {
        CampaignStore s(db, makeStoreMeta(c, "v", 1, 1));
      } catch (const std::exception& e) {
        error = e.what();
      }
    };
    std::thread a(open, std::ref(errors[0])), b(open, std::ref(errors[1]));
    a.join();
    b.join();
    EXPECT_EQ(errors[0] + errors[1], "") << "round " << round;
  }
  EXPECT_EQ(readStoreMeta(db).campaign, c.name);
}

TEST(CampaignStore, ExportIsOrderedByKeyWithTheIssueColumns) {
  const auto db = tempPath("export.db").string();
  const Campaign c = fakeCampaign();
  const Plan plan = fakePlan(c);
  {
    CampaignStore s(db, makeStoreMeta(c, "v", 1, 1));
    auto recs = records(plan, 0, plan.trials.size());
    std::reverse(recs.begin(), recs.end());  // insertion order must not matter
    s.insert(recs);
  }
  const auto rows = lines(exportText(db));
  ASSERT_EQ(rows.size(), 241u);
  const std::string header = rows[0];
  // The export's leading columns, in their documented order (scenes/campaigns/README.md), among
  // the others.
  std::size_t at = 0;
  for (const char* col : {"shape", "config_id", "rank", "quality", "grasp_quality", "c1", "c2", "c3", "c4", "c5", "c6",
                          "s1", "s2", "s3", "s4", "g1", "g2", "mu", "weight", "pos_error_mm", "seed", "status",
                          "success"}) {
    const std::size_t p = ("," + header + ",").find("," + std::string(col) + ",", at);
    ASSERT_NE(p, std::string::npos) << col << " in " << header;
    at = p;
  }
  EXPECT_EQ(header.find("wall"), std::string::npos);  // no wall-clock values
  EXPECT_NE(header.find("com_displacement_grasp_mm"), std::string::npos);
  EXPECT_NE(header.find("epsilon"), std::string::npos);
  // Rows in trial-key order: the plan's order.
  for (std::size_t i = 0; i < plan.trials.size(); ++i) {
    const auto& k = plan.trials[i].key;
    EXPECT_EQ(rows[i + 1].rfind(k.shape + "," + std::to_string(k.config_id) + "," + std::to_string(k.condition) + "," +
                                    std::to_string(k.repeat) + ",",
                                0),
              0u)
        << rows[i + 1];
  }
  // Quoted reasons, success as 0/1, empty epsilon (none computed here).
  const std::string all = exportText(db);
  EXPECT_NE(all.find(",failure,0,\"slipped, then \"\"dropped\"\" during lift\","), std::string::npos);
  EXPECT_NE(all.find(",success,1,,"), std::string::npos);
}

// One row per trial and engine, the engine the last column; the rows of a trial adjacent.
TEST(CampaignStore, ExportHasOneRowPerTrialAndEngineWithTheEngineLast) {
  const auto db = tempPath("export_engines.db").string(), single = tempPath("export_single.db").string();
  const Campaign c = twoEngineCampaign();
  const Plan plan = fakePlan(c);
  ASSERT_EQ(plan.trials.size(), 480u);
  {
    CampaignStore s(db, makeStoreMeta(c, "v", 1, 1));
    auto recs = records(plan, 0, plan.trials.size());
    std::reverse(recs.begin(), recs.end());
    s.insert(recs);
    const Campaign one = fakeCampaign();
    CampaignStore s1(single, makeStoreMeta(one, "v", 1, 1));
    s1.insert(records(fakePlan(one), 0, 240));
  }
  const auto rows = lines(exportText(db));
  ASSERT_EQ(rows.size(), 481u);
  const auto one_rows = lines(exportText(single));
  // The columns of before, in their places, then the engine, then the prism simulated.
  EXPECT_EQ(rows[0], one_rows[0]);
  const auto withoutObject = [](const std::string& row) {  // the row up to the engine
    std::string r = row.substr(0, row.rfind(','));
    return r.substr(0, r.rfind(','));
  };
  const auto last = [](const std::string& row) { return row.substr(row.rfind(',') + 1); };
  EXPECT_EQ(rows[0].substr(withoutObject(rows[0]).size()), ",object_height_mm,object_mass_kg");
  EXPECT_EQ(last(withoutObject(rows[0])), "engine");
  for (std::size_t i = 0; i < 240; ++i) {
    const std::string b = withoutObject(rows[1 + 2 * i]);
    const std::string m = withoutObject(rows[2 + 2 * i]);
    EXPECT_EQ(last(b), "bullet") << b;
    EXPECT_EQ(last(m), "mujoco") << m;
    EXPECT_EQ(rows[1 + 2 * i], one_rows[1 + i]);  // the fake ignores the engine: the bullet rows are the single run's
    EXPECT_EQ(b.substr(0, b.rfind(',')), m.substr(0, m.rfind(',')));
  }
  CampaignStore s(db, makeStoreMeta(c, "v", 1, 1));
  const auto keys = s.finishedKeys();
  EXPECT_EQ(keys.size(), 480u);
  for (const auto& t : plan.trials) EXPECT_TRUE(keys.count(t.key)) << t.key.label();
  // Stored twice under one engine is refused; the message names the engine.
  try {
    s.insert(records(plan, 1, 2));
    FAIL() << "a trial stored twice";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("storing trial " + plan.trials[1].key.label()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("|mujoco"), std::string::npos) << e.what();
  }
}

// A store of the builds before engines (results/campaigns/reference.db, a user's campaign)
// reads as Bullet trials, resumes (gaining the column), exports and merges.
TEST(CampaignStore, AStoreWrittenBeforeEnginesReadsAsBulletAndResumes) {
  const Campaign c = fakeCampaign();
  const Plan plan = fakePlan(c);
  const auto old_db = tempPath("before_engines.db").string(), now_db = tempPath("with_engines.db").string();
  StoreMeta meta = makeStoreMeta(c, "v", 1, 1);
  meta.plan = planFingerprint(plan);
  {
    CampaignStore s(old_db, meta);
    s.insert(records(plan, 0, 100));
    CampaignStore n(now_db, meta);
    n.insert(records(plan, 0, 240));
  }
  toLayoutBeforeEngines(old_db);
  ASSERT_FALSE(hasColumn(old_db, "engine"));
  // Read without changing it.
  const StoredTrials read = readTrials(old_db);
  ASSERT_EQ(read.trials.size(), 100u);
  for (const auto& t : read.trials) EXPECT_EQ(t.trial.key.engine, EngineKind::Bullet);
  const auto now_rows = lines(exportText(now_db));
  const auto old_rows = lines(exportText(old_db));
  ASSERT_EQ(old_rows.size(), 101u);
  for (std::size_t i = 0; i < old_rows.size(); ++i) EXPECT_EQ(old_rows[i], now_rows[i]);
  EXPECT_FALSE(hasColumn(old_db, "engine"));  // reading did not change it
  // A merge of it with a shard of today.
  const auto shard = tempPath("shard_with_engines.db").string(), merged = tempPath("merged_layouts.db").string();
  {
    CampaignStore s(shard, meta);
    s.insert(records(plan, 100, 240));
  }
  EXPECT_EQ(mergeStores(merged, {old_db, shard}), 240);
  EXPECT_EQ(exportText(merged), exportText(now_db));
  const std::string dup = errorOf([&] { mergeStores(tempPath("merged_dup.db").string(), {now_db, old_db}); });
  EXPECT_NE(dup.find(old_db + ": trial " + plan.trials[0].key.label() + " is also in an earlier shard"),
            std::string::npos) << dup;
  // Resumed by the same campaign: the column is added, the old trials are Bullet's, the rest
  // is stored beside them.
  {
    CampaignStore s(old_db, meta);
    EXPECT_EQ(s.finishedKeys().size(), 100u);
    EXPECT_TRUE(s.finishedKeys().count(plan.trials[99].key));
    s.insert(records(plan, 100, 240));
  }
  EXPECT_EQ(columnsOf(old_db).back(), "engine");
  EXPECT_EQ(exportText(old_db), exportText(now_db));
  EXPECT_EQ(integrityCheck(old_db), "ok");
  // Another campaign, two engines say, is refused before anything is changed.
  EXPECT_NE(errorOf([&] { CampaignStore s(merged, makeStoreMeta(twoEngineCampaign(), "v", 1, 1)); })
                .find("with a different definition"),
            std::string::npos);
}

// A store written before the prism's columns (object_height_mm, object_mass_kg) reads them as
// not known (NaN, empty in the export) and gains them, last, when resumed.
TEST(CampaignStore, AStoreWrittenBeforeTheObjectColumnsReadsThemAsUnknownAndResumes) {
  const Campaign c = fakeCampaign();
  const Plan plan = fakePlan(c);
  const auto old_db = tempPath("before_object.db").string();
  StoreMeta meta = makeStoreMeta(c, "v", 1, 1);
  meta.plan = planFingerprint(plan);
  {
    CampaignStore s(old_db, meta);
    s.insert(records(plan, 0, 100));
  }
  {
    sqlite3* h = nullptr;
    ASSERT_EQ(sqlite3_open(old_db.c_str(), &h), SQLITE_OK);
    exec(h, "ALTER TABLE trials DROP COLUMN object_height_mm; ALTER TABLE trials DROP COLUMN object_mass_kg;");
    sqlite3_close(h);
  }
  ASSERT_FALSE(hasColumn(old_db, "object_height_mm"));
  const StoredTrials read = readTrials(old_db);
  ASSERT_EQ(read.trials.size(), 100u);
  for (const auto& t : read.trials) {
    EXPECT_TRUE(std::isnan(t.result.object_height_mm));
    EXPECT_TRUE(std::isnan(t.result.object_mass_kg));
  }
  const auto rows = lines(exportText(old_db));
  ASSERT_EQ(rows.size(), 101u);
  EXPECT_EQ(rows[0].substr(rows[0].size() - 32), ",object_height_mm,object_mass_kg");
  EXPECT_EQ(rows[1].substr(rows[1].size() - 9), ",bullet,,");
  EXPECT_FALSE(hasColumn(old_db, "object_height_mm"));  // reading did not change it
  {
    CampaignStore s(old_db, meta);
    EXPECT_EQ(s.finishedKeys().size(), 100u);
    s.insert(records(plan, 100, 240));
  }
  EXPECT_EQ(columnsOf(old_db).back(), "object_mass_kg");
  const StoredTrials all = readTrials(old_db);
  ASSERT_EQ(all.trials.size(), 240u);
  int known = 0;
  for (const auto& t : all.trials) known += t.result.object_height_mm == 50;
  EXPECT_EQ(known, 140);
  EXPECT_EQ(integrityCheck(old_db), "ok");
}

TEST(CampaignStore, AnUnknownEngineInTheStoreIsNamed) {
  const auto db = tempPath("bad_engine.db").string();
  const Campaign c = fakeCampaign();
  {
    CampaignStore s(db, makeStoreMeta(c, "v", 1, 1));
    s.insert(records(fakePlan(c), 0, 3));
  }
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  exec(h, "UPDATE trials SET engine = 'ode' WHERE rowid = 2");
  sqlite3_close(h);
  EXPECT_EQ(errorOf([&] { readTrials(db); }),
            db + ": column engine: unknown engine 'ode' (expected bullet or mujoco)");
  EXPECT_EQ(errorOf([&] { CampaignStore(db, makeStoreMeta(c, "v", 1, 1)).finishedKeys(); }),
            db + ": column engine: unknown engine 'ode' (expected bullet or mujoco)");
}

// The reader gives back every record as it was written, through the same columns: NaN
// measures, a trial that threw, a seed above 2^63, the wall time.
TEST(CampaignStore, ReadTrialsGivesBackWhatWasStored) {
  const auto db = tempPath("read_back.db").string();
  const Campaign c = fakeCampaign();
  const Plan plan = fakePlan(c);
  std::vector<TrialRecord> written = records(plan, 0, 40);
  written[3].result.contact_force_n[1] = NAN;
  written[3].result.finger_slide_mm[2] = INFINITY;  // stored as NULL, read as NaN
  written[5].result = TrialResult{};
  written[5].error = "the hand's URDF vanished";
  written[7].trial.conditions.seed = 0xfedcba9876543210ULL;
  written[8].trial.epsilon = 0.125;
  {
    CampaignStore store(db, makeStoreMeta(c, "v", 1, 1));
    // Inserted out of key order: the reader returns trial-key order.
    std::vector<TrialRecord> shuffled(written.rbegin(), written.rend());
    store.insert(shuffled);
  }
  const StoredTrials back = readTrials(db);
  EXPECT_EQ(back.meta.campaign, c.name);
  ASSERT_EQ(back.trials.size(), written.size());
  std::vector<TrialRecord> expected = written;
  std::sort(expected.begin(), expected.end(),
            [](const TrialRecord& a, const TrialRecord& b) { return a.trial.key < b.trial.key; });
  auto same = [](double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; };
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const TrialRecord &e = expected[i], &r = back.trials[i];
    SCOPED_TRACE(e.trial.key.text());
    EXPECT_EQ(r.trial.key, e.trial.key);
    EXPECT_EQ(r.trial.rank, e.trial.rank);
    EXPECT_EQ(r.trial.grasp_id, e.trial.grasp_id);
    EXPECT_EQ(r.trial.two_finger, e.trial.two_finger);
    EXPECT_EQ(r.trial.quality, e.trial.quality);
    EXPECT_EQ(r.trial.grasp_quality, e.trial.grasp_quality);
    for (std::size_t k = 0; k < e.trial.criteria.size(); ++k) EXPECT_TRUE(same(r.trial.criteria[k], e.trial.criteria[k]));
    EXPECT_EQ(r.trial.epsilon, e.trial.epsilon);
    EXPECT_EQ(r.trial.conditions.mu, e.trial.conditions.mu);
    EXPECT_EQ(r.trial.conditions.weight, e.trial.conditions.weight);
    EXPECT_EQ(r.trial.conditions.pos_error_mm, e.trial.conditions.pos_error_mm);
    EXPECT_EQ(r.trial.conditions.yaw_error_deg, e.trial.conditions.yaw_error_deg);
    EXPECT_EQ(r.trial.conditions.seed, e.trial.conditions.seed);
    EXPECT_EQ(r.error, e.error);
    EXPECT_EQ(storedStatus(r), storedStatus(e));
    if (!e.error.empty()) continue;
    EXPECT_EQ(r.result.status, e.result.status);
    EXPECT_EQ(r.result.success, e.result.success);
    EXPECT_EQ(r.result.failure_reason, e.result.failure_reason);
    EXPECT_EQ(r.result.unstable_reason, e.result.unstable_reason);
    EXPECT_EQ(r.result.slip_time_s, e.result.slip_time_s);
    EXPECT_EQ(r.result.com_displacement_grasp_mm, e.result.com_displacement_grasp_mm);
    EXPECT_EQ(r.result.com_displacement_transport_mm, e.result.com_displacement_transport_mm);
    EXPECT_EQ(r.result.rotation_out_of_plane_deg, e.result.rotation_out_of_plane_deg);
    for (std::size_t f = 0; f < 3; ++f) {
      EXPECT_TRUE(same(r.result.finger_slide_mm[f], std::isfinite(e.result.finger_slide_mm[f]) ? e.result.finger_slide_mm[f] : NAN));
      EXPECT_TRUE(same(r.result.contact_force_n[f], e.result.contact_force_n[f]));
      EXPECT_TRUE(same(r.result.contact_error_mm[f], e.result.contact_error_mm[f]));
    }
    EXPECT_EQ(r.result.applied_palm_offset_mm, e.result.applied_palm_offset_mm);
    EXPECT_EQ(r.result.steps, e.result.steps);
    EXPECT_EQ(r.result.simulated_s, e.result.simulated_s);
    EXPECT_EQ(r.wall_s, e.wall_s);
  }
  EXPECT_EQ(errorOf([&] { readTrials("/nonexistent/x.db"); }), "/nonexistent/x.db: no such database");
}

TEST(CampaignStore, MergesShardsAndRefusesDuplicatesAndStrangers) {
  const Campaign c = fakeCampaign();
  const Plan plan = fakePlan(c);
  const auto whole = tempPath("whole.db").string(), a = tempPath("a.db").string(), b = tempPath("b.db").string(),
             out = tempPath("merged.db").string();
  {
    CampaignStore s(whole, makeStoreMeta(c, "v", 1, 1));
    s.insert(records(plan, 0, plan.trials.size()));
    CampaignStore sa(a, makeStoreMeta(c, "v", 1, 2));
    sa.insert(records(plan, 0, 100));
    CampaignStore sb(b, makeStoreMeta(c, "v", 2, 2));
    sb.insert(records(plan, 100, plan.trials.size()));
  }
  EXPECT_EQ(mergeStores(out, {b, a}), 240);
  EXPECT_EQ(exportText(out), exportText(whole));
  EXPECT_EQ(readStoreMeta(out).definition, c.canonical());
  EXPECT_EQ(integrityCheck(out), "ok");
  // The output exists now: refused unless overwriting.
  EXPECT_EQ(errorOf([&] { mergeStores(out, {a, b}); }), out + ": exists; merge writes a new database (remove it first)");
  EXPECT_EQ(mergeStores(out, {a, b}, true), 240);

  const auto out2 = tempPath("dup.db").string();
  const std::string dup = errorOf([&] { mergeStores(out2, {a, whole}); });
  EXPECT_NE(dup.find(whole + ": trial "), std::string::npos) << dup;
  EXPECT_NE(dup.find("is also in an earlier shard"), std::string::npos) << dup;
  EXPECT_FALSE(std::filesystem::exists(out2));  // nothing half-merged left behind

  std::string other_text = fakeCampaignText();
  other_text.replace(other_text.find("repeats: 2"), 10, "repeats: 3");
  const Campaign other = parseCampaign(other_text, "fake.yaml", ".");
  const auto stranger = tempPath("stranger.db").string();
  { CampaignStore s(stranger, makeStoreMeta(other, "v", 1, 1)); }
  const std::string e = errorOf([&] { mergeStores(out2, {a, stranger}); });
  EXPECT_NE(e.find(stranger + ": holds campaign 'fake' with a different definition than " + a), std::string::npos) << e;
}
