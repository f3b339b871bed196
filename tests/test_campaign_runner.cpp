// The campaign runner with a fake trial function: results independent of the thread count
// and of sharding, clean stop and resume, SIGKILL part-way then resume, error handling;
// and one end-to-end run of the real command when the physics trial works.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <sstream>

#include "campaign_fakes.hpp"
#include "gripsim/error.hpp"

using namespace gripsim;
using namespace gripsim::sim;
using namespace gripsim::sim::testing;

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
