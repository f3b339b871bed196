// Campaign throughput: trials per second with 1 and 2 jobs on real physics trials
// (the parallel speed-up is the ratio of the two), the store's share of wall time, a store
// stress run with a 2 ms busy fake trial, and the store's own cost per trial.
// Run by tools/bench.sh (results/bench/bench_campaign.csv); one iteration is a whole campaign.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "gripsim/campaign/campaign.hpp"
#include "gripsim/campaign/campaign_runner.hpp"
#include "gripsim/campaign/campaign_store.hpp"
#include "gripsim/physics/trial.hpp"

using namespace gripsim;
using namespace gripsim::physics;
using namespace gripsim::campaign;

namespace {

// 4 shapes x 4 configurations x 2 mu x 2 weights = 64 real trials.
const char* kCampaign = R"(name: bench
seed: 7
shapes: [disk, star, duck, nut]
configurations: {top: 3, sample: 1}
conditions: {mu: [0.4, 0.9], weight: [0.5, 1.5], pos_error_mm: 1}
)";

const Campaign& benchCampaign() {
  static const Campaign c = parseCampaign(kCampaign, "bench.yaml", ".");
  return c;
}
const Plan& realPlan() {
  static const Plan p = buildPlan(benchCampaign(), rankCampaignShapes(benchCampaign(), 2));
  return p;
}
// The real plan repeated under distinct keys: 512 trials for the busy fake.
const Plan& bigPlan() {
  static const Plan p = [] {
    Plan big = realPlan();
    for (int rep = 1; rep < 8; ++rep)
      for (const auto& t : realPlan().trials) {
        PlannedTrial u = t;
        u.key.repeat += 100 * rep;
        big.trials.push_back(u);
      }
    return big;
  }();
  return p;
}

double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::string freshDb() {
  const auto db = std::filesystem::temp_directory_path() / ("bench_campaign_" + std::to_string(::getpid()) + ".db");
  for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(db.string() + s);
  return db.string();
}

TrialResult realTrial(const Contour& k, const Configuration& cfg, const TrialConditions& t, const PhysicsSettings& p) {
  return runTrial(k, cfg, t, p);
}

// Busy (not sleeping) 2 ms per trial: hundreds of trials per second reach the store.
TrialResult busyTrial(const Contour&, const Configuration&, const TrialConditions& t, const PhysicsSettings&) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(2);
  volatile double x = static_cast<double>(t.seed % 97);
  while (std::chrono::steady_clock::now() < end) x = x * 1.0000001 + 1e-9;
  TrialResult r;
  r.status = TrialStatus::Success;
  r.success = true;
  return r;
}

// Every benchmark reports the same counters (the CSV reporter needs one set of columns).
void setCounters(benchmark::State& state, double trials, double wall_s, double store_s, double cpu_s) {
  state.counters["trials"] = trials;
  state.counters["trials_per_s"] = trials / wall_s;
  state.counters["store_share_pct"] = 100 * store_s / wall_s;
  state.counters["store_us_per_trial"] = 1e6 * store_s / trials;
  state.counters["cpu_per_wall"] = cpu_s / wall_s;  // about `jobs` when the machine is otherwise idle
  // The same for 1 and 2 jobs when threads do not contend: the speed-up an idle machine gives.
  state.counters["trials_per_cpu_s"] = trials / cpu_s;
}

void runCampaignBench(benchmark::State& state, const Plan& plan, const TrialFunction& fn) {
  const int jobs = static_cast<int>(state.range(0));
  double trials = 0, wall = 0, store = 0, cpu = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const std::string db = freshDb();
    state.ResumeTiming();
    CampaignStore s(db, makeStoreMeta(benchCampaign(), "bench", 1, 1));
    RunOptions o;
    o.jobs = jobs;
    const double cpu0 = cpuSeconds();
    const RunSummary r = runCampaign(benchCampaign(), plan, s, fn, o);
    cpu += cpuSeconds() - cpu0;
    trials += static_cast<double>(r.run);
    wall += r.wall_s;
    store += r.store_s;
  }
  setCounters(state, trials / static_cast<double>(state.iterations()), wall, store, cpu);
}

void BM_CampaignPhysics(benchmark::State& state) { runCampaignBench(state, realPlan(), realTrial); }
void BM_CampaignBusy2ms(benchmark::State& state) { runCampaignBench(state, bigPlan(), busyTrial); }

// The store alone: batches of 256 finished trials, one transaction each.
void BM_StoreInsert(benchmark::State& state) {
  const std::string db = freshDb();
  CampaignStore s(db, makeStoreMeta(benchCampaign(), "bench", 1, 1));
  std::vector<TrialRecord> batch(256);
  long next = 0;
  double insert_s = 0;
  const double cpu0 = cpuSeconds();
  for (auto _ : state) {
    for (auto& r : batch) {
      r.trial = realPlan().trials[0];
      r.trial.key.repeat = static_cast<int>(next++);
    }
    const auto t0 = std::chrono::steady_clock::now();
    s.insert(batch);
    insert_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  setCounters(state, static_cast<double>(next), insert_s, insert_s, cpuSeconds() - cpu0);
}

}  // namespace

BENCHMARK(BM_CampaignPhysics)->ArgName("jobs")->Arg(1)->Arg(2)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_CampaignBusy2ms)->ArgName("jobs")->Arg(1)->Arg(2)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_StoreInsert)->UseRealTime()->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
