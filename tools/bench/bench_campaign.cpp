// Campaign throughput (issue 5): trials per second with 1 and 2 jobs on real physics trials,
// the parallel speed-up, and the store's share of wall time; plus a store stress run with a
// 2 ms fake trial, where the store would show first if it were the bottleneck.
// Usage: bench_campaign [OUT.csv]   (results/bench/campaign.csv in the repository)
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "gripsim/sim/campaign.hpp"
#include "gripsim/sim/campaign_runner.hpp"
#include "gripsim/sim/campaign_store.hpp"
#include "gripsim/sim/trial.hpp"

using namespace gripsim;
using namespace gripsim::sim;

namespace {

// 4 shapes x 4 configurations x 2 mu x 2 weights x 2 repeats = up to 128 real trials.
const char* kCampaign = R"(name: bench
seed: 7
shapes: [disk, star, duck, nut]
configurations: {top: 3, sample: 1}
conditions: {mu: [0.4, 0.9], weight: [0.5, 1.5], pos_error_mm: 1, repeats: 2}
)";

double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct Row {
  std::string trial;
  int jobs;
  RunSummary s;
  double cpu_s;
  double load_avg;  // 1-minute load average before the run: other work on the machine
};

double loadAverage() {
  double l = -1;
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &l) != 1) l = -1;
    std::fclose(f);
  }
  return l;
}

Row runOnce(const Campaign& c, const Plan& plan, const TrialFunction& fn, const std::string& label, int jobs) {
  const auto db = std::filesystem::temp_directory_path() / ("bench_campaign_" + std::to_string(::getpid()) + ".db");
  for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(db.string() + s);
  CampaignStore store(db.string(), makeStoreMeta(c, "bench", 1, 1));
  RunOptions o;
  o.jobs = jobs;
  const double load = loadAverage();
  const double cpu0 = cpuSeconds();
  Row r{label, jobs, runCampaign(c, plan, store, fn, o), 0, load};
  r.cpu_s = cpuSeconds() - cpu0;
  for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(db.string() + s);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string out_path = argc > 1 ? argv[1] : "";
  const Campaign c = parseCampaign(kCampaign, "bench.yaml", ".");
  const Plan plan = buildPlan(c, rankCampaignShapes(c, 2));

  const TrialFunction real = [](const Contour& k, const Configuration& cfg, const TrialConditions& t,
                                const PhysicsSettings& p) { return runTrial(k, cfg, t, p); };
  // Busy (not sleeping) 2 ms per trial: hundreds of trials per second reach the store.
  const TrialFunction busy = [](const Contour&, const Configuration&, const TrialConditions& t,
                                const PhysicsSettings&) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(2);
    volatile double x = static_cast<double>(t.seed % 97);
    while (std::chrono::steady_clock::now() < end) x = x * 1.0000001 + 1e-9;
    TrialResult r;
    r.status = TrialStatus::Success;
    r.success = true;
    return r;
  };
  Plan big = plan;  // the stress run: the plan repeated under distinct keys
  for (int rep = 1; rep < 8; ++rep)
    for (const auto& t : plan.trials) {
      PlannedTrial u = t;
      u.key.repeat += 100 * rep;
      big.trials.push_back(u);
    }

  std::vector<Row> rows;
  for (int jobs : {1, 2}) rows.push_back(runOnce(c, plan, real, "physics", jobs));
  for (int jobs : {1, 2}) rows.push_back(runOnce(c, big, busy, "busy_2ms", jobs));

  std::ostringstream csv;
  csv << "trial,jobs,trials,wall_s,trials_per_s,speedup,cpu_s,store_s,store_share_pct,success,load_avg_before\n";
  for (const auto& r : rows) {
    const double rate = r.s.run / r.s.wall_s;
    double base = rate;
    for (const auto& q : rows)
      if (q.trial == r.trial && q.jobs == 1) base = q.s.run / q.s.wall_s;
    char line[256];
    std::snprintf(line, sizeof line, "%s,%d,%ld,%.3f,%.2f,%.3f,%.3f,%.4f,%.3f,%ld,%.2f\n", r.trial.c_str(), r.jobs,
                  r.s.run, r.s.wall_s, rate, rate / base, r.cpu_s, r.s.store_s, 100 * r.s.store_s / r.s.wall_s,
                  r.s.success, r.load_avg);
    csv << line;
  }
  std::cout << csv.str();
  if (!out_path.empty()) {
    std::filesystem::create_directories(std::filesystem::path(out_path).parent_path());
    std::ofstream(out_path) << csv.str();
  }
  return 0;
}
