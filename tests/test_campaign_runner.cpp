// The campaign runner with a fake trial function: results independent of the thread count
// and of sharding, clean stop and resume, SIGKILL part-way then resume, error handling;
// and end-to-end runs of the real command (jobs, shards, merge, bad input, SIGINT, MPI).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <map>
#include <fstream>
#include <sstream>

#include "campaign_fakes.hpp"
#include "gripsim/error.hpp"
#include "file_util.hpp"
#include "mesh_fixtures.hpp"

using namespace gripsim;

using namespace gripsim::physics;
using namespace gripsim::campaign;
using namespace gripsim::campaign::testing;

namespace {

long rows(const std::string& db) {
  CampaignStore s(db, makeStoreMeta(fakeCampaign(), "gripsim test", 1, 1));
  return s.trialCount();
}

}  // namespace

TEST(CampaignRunner, SameResultsForOneAndTwoJobs) {
  const auto one = tempPath("jobs1.db").string(), two = tempPath("jobs2.db").string();
  std::atomic<long> calls{0};
  FakeTrial fake;
  fake.calls = &calls;
  const RunSummary s1 = runFake(one, 1, 1, 1, fake);
  EXPECT_EQ(s1.planned, 240);
  EXPECT_EQ(s1.run, 240);
  EXPECT_EQ(s1.jobs, 1);
  EXPECT_EQ(s1.success + s1.failure + s1.unstable, 240);
  EXPECT_GT(s1.unstable, 0);
  EXPECT_FALSE(s1.interrupted);
  const RunSummary s2 = runFake(two, 2, 1, 1, fake);
  EXPECT_EQ(s2.jobs, 2);
  EXPECT_EQ(calls.load(), 480);
  EXPECT_EQ(s1.success, s2.success);
  EXPECT_EQ(exportText(one), exportText(two));
}

TEST(CampaignRunner, ThreeShardsMergedEqualOneRun) {
  const auto whole = tempPath("whole.db").string(), out = tempPath("merged3.db").string();
  runFake(whole, 2);
  std::vector<std::string> shards;
  long total = 0;
  for (int k = 1; k <= 3; ++k) {
    shards.push_back(tempPath("shard" + std::to_string(k) + ".db").string());
    const RunSummary s = runFake(shards.back(), 2, k, 3);
    EXPECT_EQ(s.in_shard, 80);
    total += s.run;
  }
  EXPECT_EQ(total, 240);
  EXPECT_EQ(mergeStores(out, shards), 240);
  EXPECT_EQ(exportText(out), exportText(whole));
}

// Each trial runs on its own engine with the campaign's other settings; resume and shards
// see the engine as part of the key.
TEST(CampaignRunner, TwoEnginesRunEachTrialOnEachEngineAndResumeAndShardByEngine) {
  const Campaign c = parseCampaign(fakeCampaignText() + "engines: [bullet, mujoco]\nphysics: {hold_s: 0.3}\n",
                                   "fake.yaml", ".");
  const Plan plan = fakePlan(c);
  ASSERT_EQ(plan.trials.size(), 480u);
  std::atomic<long> on_mujoco{0}, wrong_settings{0};
  // Mujoco trials tilt 100 degrees more, so the store tells the engines apart.
  const TrialFunction trial = [&](const Contour&, const Configuration& cfg, const TrialConditions& cond,
                                  const PhysicsSettings& p) {
    if (p.hold_s != 0.3) ++wrong_settings;
    TrialResult r = fakeTrialResult(cfg, cond);
    if (p.engine == EngineKind::Mujoco) {
      ++on_mujoco;
      r.rotation_out_of_plane_deg += 100;
    }
    return r;
  };
  RunOptions o;
  o.jobs = 2;
  o.batch_interval_s = 0.05;
  const auto run = [&](const std::string& db, int k, int n) {
    CampaignStore store(db, makeStoreMeta(c, "gripsim test", k, n));
    o.shard_k = k;
    o.shard_n = n;
    return runCampaign(c, plan, store, trial, o);
  };
  const auto whole = tempPath("engines.db").string();
  EXPECT_EQ(run(whole, 1, 1).run, 480);
  EXPECT_EQ(on_mujoco.load(), 240);
  EXPECT_EQ(wrong_settings.load(), 0);
  EXPECT_EQ(run(whole, 1, 1).run, 0);  // resumed: every (trial, engine) is there
  const StoredTrials stored = readTrials(whole);
  ASSERT_EQ(stored.trials.size(), 480u);
  for (std::size_t i = 0; i < 480; i += 2) {
    const TrialRecord& b = stored.trials[i];
    const TrialRecord& m = stored.trials[i + 1];
    ASSERT_EQ(b.trial.key.engine, EngineKind::Bullet) << i;
    ASSERT_EQ(m.trial.key.engine, EngineKind::Mujoco) << i;
    EXPECT_EQ(b.trial.key.text(), m.trial.key.text());
    EXPECT_EQ(b.trial.conditions.seed, m.trial.conditions.seed);
    EXPECT_DOUBLE_EQ(m.result.rotation_out_of_plane_deg - b.result.rotation_out_of_plane_deg, 100);
  }
  std::vector<std::string> shards;
  for (int k = 1; k <= 3; ++k) {
    shards.push_back(tempPath("engines_shard" + std::to_string(k) + ".db").string());
    EXPECT_EQ(run(shards.back(), k, 3).in_shard, 160);
  }
  const auto merged = tempPath("engines_merged.db").string();
  EXPECT_EQ(mergeStores(merged, shards), 480);
  EXPECT_EQ(exportText(merged), exportText(whole));
}

TEST(CampaignRunner, ResumeRunsOnlyWhatIsMissing) {
  const auto db = tempPath("resume.db").string(), ref = tempPath("resume_ref.db").string();
  runFake(ref, 2);
  // Stop after about 60 trials, as SIGINT would: the trials in flight finish and are kept.
  std::atomic<bool> stop{false};
  std::atomic<long> calls{0};
  struct Stopping {
    std::atomic<long>* calls;
    std::atomic<bool>* stop;
    TrialResult operator()(const Contour& c, const Configuration& cfg, const TrialConditions& tc,
                           const PhysicsSettings& p) const {
      if (++*calls >= 60) *stop = true;
      return FakeTrial{}(c, cfg, tc, p);
    }
  };
  const Campaign c = fakeCampaign();
  const Plan plan = fakePlan(c);
  RunSummary first;
  {
    CampaignStore store(db, makeStoreMeta(c, "gripsim test", 1, 1));
    RunOptions o;
    o.jobs = 2;
    o.stop = &stop;
    first = runCampaign(c, plan, store, Stopping{&calls, &stop}, o);
  }
  EXPECT_TRUE(first.interrupted);
  EXPECT_EQ(first.run, calls.load());  // every trial that ran was stored
  EXPECT_GE(first.run, 60);
  EXPECT_LT(first.run, 240);
  EXPECT_EQ(rows(db), first.run);

  std::atomic<long> more{0};
  FakeTrial counting;
  counting.calls = &more;
  const RunSummary second = runFake(db, 2, 1, 1, counting);
  EXPECT_EQ(second.already_done, first.run);
  EXPECT_EQ(second.run, 240 - first.run);
  EXPECT_EQ(more.load(), 240 - first.run);  // none run twice
  EXPECT_FALSE(second.interrupted);
  EXPECT_EQ(exportText(db), exportText(ref));
  // A third run has nothing left to do.
  EXPECT_EQ(runFake(db, 2, 1, 1, counting).run, 0);
}

TEST(CampaignRunner, SigkillPartWayThenResumeGivesTheUninterruptedResult) {
  const auto db = tempPath("kill.db").string(), ref = tempPath("kill_ref.db").string();
  runFake(ref, 2);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    FakeTrial slow;
    slow.sleep_us = 20000;  // 240 trials on 2 threads: about 2.4 s
    runFake(db, 2, 1, 1, slow);
    _exit(0);
  }
  // Kill it once a good part, but not all, is stored.
  long seen = 0;
  for (int i = 0; i < 400 && seen < 60; ++i) {
    usleep(10000);
    if (std::filesystem::exists(db)) {
      try {
        const std::string csv = exportText(db);
        seen = static_cast<long>(std::count(csv.begin(), csv.end(), '\n')) - 1;
      } catch (const InputError&) {  // the child may still be creating the schema
      }
    }
  }
  ASSERT_EQ(kill(child, SIGKILL), 0);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(integrityCheck(db), "ok");
  const long kept = rows(db);
  EXPECT_GE(kept, 60);
  EXPECT_LT(kept, 240);

  std::atomic<long> calls{0};
  FakeTrial counting;
  counting.calls = &calls;
  const RunSummary resumed = runFake(db, 2, 1, 1, counting);
  EXPECT_EQ(resumed.already_done, kept);
  EXPECT_EQ(calls.load(), 240 - kept);
  EXPECT_EQ(rows(db), 240);
  EXPECT_EQ(integrityCheck(db), "ok");
  EXPECT_EQ(exportText(db), exportText(ref));
}

TEST(CampaignRunner, InputErrorStopsTheRunAndKeepsFinishedTrials) {
  const auto db = tempPath("inputerror.db").string();
  std::atomic<long> calls{0};
  auto failing = [&calls](const Contour& c, const Configuration& cfg, const TrialConditions& tc,
                          const PhysicsSettings& p) {
    if (++calls == 30) throw InputError("hand.urdf", "no such file");
    return FakeTrial{}(c, cfg, tc, p);
  };
  const Campaign c = fakeCampaign();
  const Plan plan = fakePlan(c);
  {
    CampaignStore store(db, makeStoreMeta(c, "gripsim test", 1, 1));
    RunOptions o;
    o.jobs = 2;
    EXPECT_THROW(runCampaign(c, plan, store, failing, o), InputError);
  }
  const long kept = rows(db);
  EXPECT_GE(kept, 28);
  EXPECT_LT(kept, 240);
}

TEST(CampaignRunner, OtherExceptionsAreStoredAsErrorTrials) {
  const auto db = tempPath("errors.db").string();
  auto throwing = [](const Contour& c, const Configuration& cfg, const TrialConditions& tc, const PhysicsSettings& p) {
    if (cfg.id % 5 == 0) throw std::runtime_error("scene construction failed");
    return FakeTrial{}(c, cfg, tc, p);
  };
  const Campaign c = fakeCampaign();
  const Plan plan = fakePlan(c);
  CampaignStore store(db, makeStoreMeta(c, "gripsim test", 1, 1));
  RunOptions o;
  o.jobs = 2;
  std::ostringstream progress;
  o.progress = &progress;
  const RunSummary s = runCampaign(c, plan, store, throwing, o);
  EXPECT_GT(s.errors, 0);
  EXPECT_EQ(s.run, 240);
  EXPECT_EQ(s.errors + s.success + s.failure + s.unstable, 240);
  const std::string csv = exportText(db);
  EXPECT_NE(csv.find(",error,0,scene construction failed,"), std::string::npos);
  // A plain progress line when not on a terminal, and the final count.
  EXPECT_NE(progress.str().find("campaign: 240/240 trials"), std::string::npos) << progress.str();
  std::ostringstream summary;
  printSummary(summary, s, db);
  EXPECT_NE(summary.str().find("240 run now"), std::string::npos) << summary.str();
}

// ---- The real command and physics, on a tiny campaign ----

namespace {

}  // namespace

// --jobs 1, --jobs 2 and three merged shards export byte-identical CSV.
TEST(CampaignCommand, RealTrialsAreIndependentOfJobsAndShards) {
  const std::string exe = GRIPSIM_EXE;
  if (exe.empty()) GTEST_SKIP() << "gripsim executable not built";
  const auto dir = tempPath("e2e");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string yaml = (dir / "tiny.yaml").string();
  std::ofstream(yaml) << "shapes: [disk, square]\nconfigurations: {top: 2}\nseed: 5\n"
                         "conditions: {mu: [0.4, 0.9], pos_error_mm: 1}\nphysics: {hold_s: 0.2}\n";
  auto db = [&](const std::string& n) { return (dir / (n + ".db")).string(); };
  auto exportOf = [&](const std::string& n) {
    const std::string csv = (dir / (n + ".csv")).string();
    EXPECT_EQ(run(exe + " export " + db(n) + " --csv " + csv), 0);
    return slurp(csv);
  };
  const std::string quiet = " -q 2>" + (dir / "stderr.txt").string();
  ASSERT_EQ(run(exe + " campaign " + yaml + " --jobs 1 --db " + db("j1") + quiet), 0) << slurp((dir / "stderr.txt").string());
  ASSERT_EQ(run(exe + " campaign " + yaml + " --jobs 2 --db " + db("j2") + quiet), 0);
  std::string shards;
  for (int k = 1; k <= 3; ++k) {
    const std::string s = "shard" + std::to_string(k);
    ASSERT_EQ(run(exe + " campaign " + yaml + " --jobs 2 --shard " + std::to_string(k) + "/3 --db " + db(s) + quiet), 0);
    shards += " " + db(s);
  }
  ASSERT_EQ(run(exe + " merge " + db("merged") + shards + " 2>/dev/null"), 0);
  const std::string one = exportOf("j1");
  EXPECT_EQ(std::count(one.begin(), one.end(), '\n'), 9);  // header + 2 shapes x 2 configs x 2 mu
  EXPECT_EQ(one, exportOf("j2"));
  EXPECT_EQ(one, exportOf("merged"));
  // Running again resumes: nothing left, same result.
  ASSERT_EQ(run(exe + " campaign " + yaml + " --db " + db("j1") + quiet), 0);
  EXPECT_EQ(one, exportOf("j1"));
  EXPECT_EQ(integrityCheck(db("j1")), "ok");
}

// Each shape's prism as the campaign file gives it, stored and exported per trial.
TEST(CampaignCommand, EachShapeIsSimulatedAtItsOwnHeightAndMass) {
  const std::string exe = GRIPSIM_EXE;
  if (exe.empty()) GTEST_SKIP() << "gripsim executable not built";
  const auto dir = tempPath("e2e_object");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  gripsim::testing::writeBoxInMetres(dir / "bottle.obj", {70, 55, 191});
  const std::string yaml = (dir / "object.yaml").string();
  std::ofstream(yaml) << "shapes:\n  - {file: bottle.obj, mesh_unit: m, mass_kg: 0.066}\n"
                         "  - {builtin: disk, height_mm: 80}\n  - square\n"
                         "configurations: {top: 1}\nconditions: {weight: [1, 2]}\n"
                         "physics: {hold_s: 0.1, shake_accel_mps2: 0, disturbance: false}\n";
  const std::string db = (dir / "object.db").string(), csv = (dir / "object.csv").string();
  ASSERT_EQ(run(exe + " campaign " + yaml + " -q --db " + db + " 2>/dev/null"), 0);
  ASSERT_EQ(run(exe + " export " + db + " --csv " + csv), 0);
  std::istringstream in(slurp(csv));
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line.substr(line.size() - 39), ",engine,object_height_mm,object_mass_kg");
  std::map<std::string, std::string> seen;  // shape and weight -> "height mass"
  while (std::getline(in, line)) {
    std::string mass = line.substr(line.rfind(',') + 1), rest = line.substr(0, line.rfind(','));
    const std::string height = rest.substr(rest.rfind(',') + 1);
    const std::string shape = line.substr(0, line.find(','));
    char h[32];
    std::snprintf(h, sizeof h, "%.1f", std::stod(height));  // a float mesh: 190.99999964 mm
    seen[shape + " " + std::to_string(seen.size())] = std::string(h) + " " + mass;
  }
  ASSERT_EQ(seen.size(), 6u);
  std::multiset<std::string> values;
  for (const auto& [k, v] : seen) values.insert(k.substr(0, k.find(' ')) + " " + v);
  const std::multiset<std::string> want = {"bottle.obj 191.0 0.066", "bottle.obj 191.0 0.132", "disk 80.0 0.3",
                                           "disk 80.0 0.6",            "square 50.0 0.3",          "square 50.0 0.6"};
  EXPECT_EQ(values, want);
}

TEST(CampaignCommand, BadInputIsOneLocatedLineAndExitTwo) {
  const std::string exe = GRIPSIM_EXE;
  if (exe.empty()) GTEST_SKIP() << "gripsim executable not built";
  const auto dir = tempPath("e2e_bad");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string bad = (dir / "bad.yaml").string(), err = (dir / "err.txt").string();
  std::ofstream(bad) << "shapes: [disk]\nconditions:\n  mu: lots\n";
  EXPECT_EQ(run(exe + " campaign " + bad + " 2>" + err), 2);
  EXPECT_EQ(slurp(err), "gripsim: error: " + bad +
                            ":3: key 'mu': expected a number, a list of numbers or {uniform|normal|choice: [...]}\n");
  // A database of another campaign is refused before anything runs.
  const std::string a = (dir / "a.yaml").string(), b = (dir / "b.yaml").string(), db = (dir / "x.db").string();
  std::ofstream(a) << "shapes: [square]\nconfigurations: {top: 1}\nphysics: {hold_s: 0.1}\n";
  std::ofstream(b) << "shapes: [square]\nconfigurations: {top: 1}\nphysics: {hold_s: 0.2}\n";
  ASSERT_EQ(run(exe + " campaign " + a + " -q --db " + db + " 2>/dev/null"), 0);
  EXPECT_EQ(run(exe + " campaign " + b + " -q --db " + db + " 2>" + err), 2);
  EXPECT_NE(slurp(err).find("with a different definition than " + b), std::string::npos) << slurp(err);
  EXPECT_EQ(run(exe + " export " + (dir / "none.db").string() + " --csv - 2>" + err), 2);
  EXPECT_EQ(run(exe + " merge " + (dir / "m.db").string() + " " + db + " " + db + " 2>" + err), 2);
  EXPECT_NE(slurp(err).find("is also in an earlier shard"), std::string::npos) << slurp(err);
}

// `mpirun -np 2 gripsim campaign FILE --mpi`: one shard per rank, merged by rank 0 into the
// same database a single process writes.
TEST(CampaignCommand, MpiTwoRanksGiveTheSingleProcessResult) {
#ifndef GRIPSIM_MPIEXEC
  GTEST_SKIP() << "built without OpenMPI";
#else
  const std::string exe = GRIPSIM_EXE;
  if (exe.empty()) GTEST_SKIP() << "gripsim executable not built";
  const auto dir = tempPath("e2e_mpi");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string yaml = (dir / "tiny.yaml").string(), single = (dir / "single.db").string(),
                    mpi = (dir / "mpi.db").string(), err = (dir / "err.txt").string();
  std::ofstream(yaml) << "shapes: [square, star]\nconfigurations: {top: 2}\nseed: 9\n"
                         "conditions: {mu: [0.5, 1.0]}\nphysics: {hold_s: 0.2}\n";
  ASSERT_EQ(run(exe + " campaign " + yaml + " -q --jobs 1 --db " + single + " 2>" + err), 0) << slurp(err);
  // OpenMPI's own allocations outlive MPI_Finalize: no leak report for them under ASan.
  const std::string mpirun = "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 " +
                             std::string(GRIPSIM_MPIEXEC) +
                             " --allow-run-as-root --oversubscribe -np 2 -x ASAN_OPTIONS --mca btl self,vader "
                             "--mca btl_vader_single_copy_mechanism none ";
  ASSERT_EQ(run(mpirun + exe + " campaign " + yaml + " --mpi -q --jobs 1 --db " + mpi + " >" + err + " 2>&1"), 0)
      << slurp(err);
  for (const std::string& db : {single, mpi}) EXPECT_EQ(integrityCheck(db), "ok");
  const auto csvOf = [&](const std::string& db) {
    std::ostringstream out;
    exportCsv(db, out);
    return out.str();
  };
  const std::string a = csvOf(single);
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 9);
  EXPECT_EQ(a, csvOf(mpi));
  EXPECT_NE(readStoreMeta(mpi).shard.find("merged from 2"), std::string::npos);
#endif
}

// Ctrl-C on the real command: the trials in flight finish, exit 130, and a second run
// completes the campaign to the uninterrupted result.
TEST(CampaignCommand, SigintStopsCleanlyAndResumes) {
  const std::string exe = GRIPSIM_EXE;
  if (exe.empty()) GTEST_SKIP() << "gripsim executable not built";
  const auto dir = tempPath("e2e_sigint");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string yaml = (dir / "c.yaml").string(), db = (dir / "c.db").string(), ref = (dir / "ref.db").string();
  std::ofstream(yaml) << "shapes: [disk, star]\nconfigurations: {top: 6}\nseed: 3\n"
                         "conditions: {mu: [0.4, 0.7, 1.0], pos_error_mm: 1}\nphysics: {hold_s: 0.2}\n";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, STDERR_FILENO);
    execl(exe.c_str(), exe.c_str(), "campaign", yaml.c_str(), "--jobs", "2", "--db", db.c_str(), nullptr);
    _exit(127);
  }
  long seen = 0;
  for (int i = 0; i < 3000 && seen < 4; ++i) {
    usleep(10000);
    try {
      if (std::filesystem::exists(db)) seen = CampaignStore(db, readStoreMeta(db)).trialCount();
    } catch (const InputError&) {  // schema not written yet
    }
  }
  ASSERT_EQ(kill(child, SIGINT), 0);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const long kept = CampaignStore(db, readStoreMeta(db)).trialCount();
  EXPECT_GE(kept, 4);
  EXPECT_LT(kept, 36);
  EXPECT_EQ(integrityCheck(db), "ok");
  ASSERT_EQ(run(exe + " campaign " + yaml + " -q --jobs 2 --db " + db + " 2>/dev/null"), 0);
  ASSERT_EQ(run(exe + " campaign " + yaml + " -q --jobs 2 --db " + ref + " 2>/dev/null"), 0);
  std::ostringstream a, b;
  exportCsv(db, a);
  exportCsv(ref, b);
  const std::string resumed = a.str(), uninterrupted = b.str();
  EXPECT_EQ(std::count(resumed.begin(), resumed.end(), '\n'), 37);  // header + 2 shapes x 6 configs x 3 mu
  EXPECT_EQ(resumed, uninterrupted);
}
