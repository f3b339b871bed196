// Campaign store faults: SIGKILL at many random points of a real campaign (and,
// with a fake trial and one commit per trial, at random points of the commits themselves),
// resumed each time until done; a full disk (RLIMIT_FSIZE in the child, at many sizes) and an
// unwritable place give a one-line error and leave the database intact and resumable.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>

#include "campaign_fakes.hpp"
#include "gripsim/error.hpp"
#include "gripsim/campaign/campaign_store.hpp"
#include "process_util.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;
using namespace gripsim;
using gripsim::testing::isOneLineError;
using gripsim::testing::ProcessOptions;
using gripsim::testing::runProcess;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = gripsim::testing::processTempDir() / ("faults_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string exportOf(const std::string& db) {
  std::ostringstream out;
  campaign::exportCsv(db, out);
  return out.str();
}

long lines(const std::string& s) { return static_cast<long>(std::count(s.begin(), s.end(), '\n')); }

std::uint64_t splitmix(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// A small real campaign: 3 shapes x 3 configurations x 2 frictions = 18 physics trials.
const char* kCampaign =
    "name: faults\nseed: 11\nshapes: [disk, square, triangle]\nconfigurations: {top: 2, sample: 1}\n"
    "conditions: {mu: [0.3, 0.9], pos_error_mm: 1}\nphysics: {hold_s: 0.2}\n";

struct Fixture {
  std::string exe = GRIPSIM_EXE;
  fs::path dir;
  std::string yaml;
  explicit Fixture(const std::string& name) : dir(scratch(name)), yaml((dir / "faults.yaml").string()) {
    std::ofstream(yaml) << kCampaign;
  }
  std::vector<std::string> campaign(const std::string& db, int jobs = 2) const {
    return {exe, "campaign", yaml, "--jobs", std::to_string(jobs), "--db", db, "-q"};
  }
};

}  // namespace

// The real executable, killed at random times (seeded) from start-up to the end of the run;
// every kill leaves an intact database; the final export equals an uninterrupted run's.
TEST(StoreFaults, SigkillAtRandomPointsOfARealCampaignThenResume) {
  Fixture f("kill");
  if (f.exe.empty()) GTEST_SKIP() << "gripsim executable not built";
  const std::string ref = (f.dir / "ref.db").string(), db = (f.dir / "killed.db").string();
  ProcessOptions po;
  po.timeout_s = 600;
  const auto r0 = runProcess(f.campaign(ref), po);
  ASSERT_TRUE(r0.exited && r0.code == 0) << r0.err;
  const std::string want = exportOf(ref);
  const long trials = lines(want) - 1;
  ASSERT_GE(trials, 12);

  std::uint64_t seed = 20261212;
  int kills = 0, runs = 0, cycles = 0;
  long max_kept = 0;
  // Kill points spread over the whole uninterrupted duration (ranking, trials and commits);
  // a run that finishes closes a cycle (checked against the reference), the next starts anew.
  while (kills < 20 && runs < 80) {
    ++runs;
    ProcessOptions k = po;
    k.timeout_s = 0.05 + (splitmix(seed) % 1000) / 1000.0 * r0.wall_s;
    const auto r = runProcess(f.campaign(db), k);
    if (r.signal == SIGKILL) {
      ++kills;
      if (fs::exists(db)) {
        EXPECT_EQ(campaign::integrityCheck(db), "ok") << "after kill " << kills;
        if (!campaign::isFreshStore(db)) {  // else killed before the schema was committed
          const long kept = lines(exportOf(db)) - 1;
          EXPECT_GE(kept, max_kept) << "a kill lost trials that were already stored";
          max_kept = std::max(max_kept, kept);
        }
      }
      continue;
    }
    // Finished on its own (perhaps just as the deadline passed, before the kill).
    ASSERT_TRUE(r.exited && r.code == 0) << r.err;
    ++cycles;
    EXPECT_EQ(campaign::integrityCheck(db), "ok");
    ASSERT_EQ(exportOf(db), want) << "resumed after " << kills << " kills: not the uninterrupted result";
    for (const char* s : {"", "-wal", "-shm"}) fs::remove(db + s);
    max_kept = 0;
  }
  EXPECT_GE(kills, 20) << "too few kills landed before the runs finished";
  // Finish the last cycle.
  const auto r = runProcess(f.campaign(db), po);
  ASSERT_TRUE(r.exited && r.code == 0) << r.err;
  ++cycles;
  EXPECT_EQ(campaign::integrityCheck(db), "ok");
  EXPECT_EQ(exportOf(db), want) << "resumed after kills: not the uninterrupted result";
  std::cout << "store faults: " << kills << " SIGKILLs of the real campaign survived over " << runs + 1
            << " runs in " << cycles << " complete cycles of " << trials << " trials, 0 lost, 0 duplicated\n";
}

// One commit per trial and a kill at a random microsecond: many kills land inside SQLite's
// commit. The fake trial keeps each run short, so there can be many. Right after each kill
// the database is checked and exported, as a user would (this found that a read-only
// connection cannot recover the WAL a killed writer left: readers now open read-write).
TEST(StoreFaults, SigkillDuringCommitsThenResume) {
  using namespace gripsim::campaign::testing;
  const auto ref = tempPath("commit_ref.db").string(), db = tempPath("commit_kill.db").string();
  runFake(ref, 2);
  const std::string want = exportOf(ref);
  std::uint64_t seed = 77;
  int kills = 0, rounds = 0, cycles = 0;
  long max_kept = 0;
  while (kills < 20 && rounds < 80) {
    ++rounds;
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      const campaign::Campaign c = fakeCampaign();
      const campaign::Plan plan = fakePlan(c);
      campaign::CampaignStore store(db, campaign::makeStoreMeta(c, "gripsim test", 1, 1));
      campaign::RunOptions o;
      o.jobs = 2;
      o.batch_trials = 1;  // a transaction per trial
      o.batch_interval_s = 0;
      FakeTrial slow;
      slow.sleep_us = 2000;
      campaign::runCampaign(c, plan, store, slow, o);
      _exit(0);
    }
    usleep(static_cast<useconds_t>(5000 + splitmix(seed) % 115000));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    if (WIFSIGNALED(status)) {
      ++kills;
      if (!fs::exists(db)) continue;
      ASSERT_EQ(campaign::integrityCheck(db), "ok") << "after kill " << kills;
      if (campaign::isFreshStore(db)) continue;  // killed before the schema was committed
      const long kept = lines(exportOf(db)) - 1;
      EXPECT_GE(kept, max_kept) << "kill " << kills << " lost trials that were already stored";
      max_kept = std::max(max_kept, kept);
    } else {  // finished before the kill: check the cycle, start a new one
      ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "round " << rounds;
      ++cycles;
      ASSERT_EQ(campaign::integrityCheck(db), "ok");
      ASSERT_EQ(exportOf(db), want) << "round " << rounds << ": resumed, but not the uninterrupted result";
      for (const char* s : {"", "-wal", "-shm"}) fs::remove(db + s);
      max_kept = 0;
    }
  }
  runFake(db, 2);  // finish
  EXPECT_EQ(exportOf(db), want);
  EXPECT_GE(kills, 20);
  std::cout << "store faults: " << kills << " SIGKILLs during per-trial commits survived over " << rounds
            << " runs in " << cycles + 1 << " complete cycles of " << lines(want) - 1
            << " trials, 0 lost, 0 duplicated\n";
}

// A full disk: the file-size limit stops the database growing part-way, at sizes from
// before the schema fits to well into the trials; each run ends with one error line that
// names the database (never a crash), the database keeps what it had, and a later run
// without the limit completes it to the uninterrupted result.
TEST(StoreFaults, FullDiskAtAnySizeGivesOneLineAndAnIntactResumableDatabase) {
  Fixture f("full");
  if (f.exe.empty()) GTEST_SKIP() << "gripsim executable not built";
  const std::string ref = (f.dir / "ref.db").string(), db = (f.dir / "full.db").string();
  ProcessOptions po;
  po.timeout_s = 600;
  ASSERT_EQ(runProcess(f.campaign(ref), po).code, 0);
  const std::string want = exportOf(ref);
  const long limits[] = {0, 4096, 8192, 12288, 20480, 40960, 65536};
  int stopped = 0;
  for (const long limit : limits) {
    for (const char* s : {"", "-wal", "-shm"}) fs::remove(db + s);
    ProcessOptions lim = po;
    lim.file_size_limit_bytes = limit;
    const auto r = runProcess(f.campaign(db), lim);
    ASSERT_TRUE(r.exited) << "crashed (signal " << r.signal << ") with a " << limit << "-byte limit:\n" << r.err;
    if (r.code != 0) {
      ++stopped;
      EXPECT_EQ(r.code, 2) << "limit " << limit;
      EXPECT_TRUE(isOneLineError(r.err)) << "limit " << limit << ": " << r.err;
      EXPECT_NE(r.err.find(db), std::string::npos) << "the error should name the database: " << r.err;
      if (fs::exists(db)) EXPECT_EQ(campaign::integrityCheck(db), "ok") << "limit " << limit;
    }
    const auto again = runProcess(f.campaign(db), po);
    ASSERT_TRUE(again.exited && again.code == 0) << "resuming after a " << limit << "-byte limit: " << again.err;
    EXPECT_EQ(campaign::integrityCheck(db), "ok");
    EXPECT_EQ(exportOf(db), want) << "limit " << limit;
  }
  EXPECT_GE(stopped, 5) << "most limits should stop the run";
  std::cout << "store faults: full disk at " << std::size(limits) << " file-size limits (0 to 64 KB): " << stopped
            << " runs stopped with a one-line error, every database intact and resumed to the uninterrupted result\n";
}

// Places a database cannot be written: a folder that is a file, and (when not root) a
// read-only folder and a read-only database. One located line, exit 2, nothing damaged.
TEST(StoreFaults, UnwritablePlacesGiveOneLineAndExitTwo) {
  Fixture f("unwritable");
  if (f.exe.empty()) GTEST_SKIP() << "gripsim executable not built";
  std::ofstream(f.dir / "afile") << "not a folder\n";
  std::vector<std::string> dbs = {(f.dir / "afile" / "x.db").string(), (f.dir / "afile" / "sub" / "x.db").string(),
                                  "/proc/gripsim_cannot_be_here/x.db"};
  if (::geteuid() != 0) {  // root ignores permissions
    fs::create_directories(f.dir / "ro");
    fs::permissions(f.dir / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    dbs.push_back((f.dir / "ro" / "x.db").string());
  }
  for (const auto& db : dbs) {
    const auto r = runProcess(f.campaign(db));
    ASSERT_TRUE(r.exited) << db << ": signal " << r.signal;
    EXPECT_EQ(r.code, 2) << db << ": " << r.err;
    EXPECT_TRUE(isOneLineError(r.err)) << db << ": " << r.err;
  }
  // An export into a folder that is a file.
  const auto r = runProcess({f.exe, "export", (f.dir / "none.db").string(), "--csv", (f.dir / "afile" / "x.csv").string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(isOneLineError(r.err)) << r.err;
  if (::geteuid() != 0) fs::permissions(f.dir / "ro", fs::perms::owner_all);
}
