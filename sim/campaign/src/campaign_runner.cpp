// The campaign runner: a pool of trial workers, one writer thread owning the store, and a
// progress line on the calling thread.
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <mutex>
#include <ostream>
#include <thread>

#include "gripsim/error.hpp"
#include "gripsim/campaign/campaign_runner.hpp"

namespace gripsim::campaign {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string clockText(double s) {
  if (!(s >= 0) || s > 1e7) return "--:--";
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

}  // namespace

RunSummary runCampaign(const Campaign& campaign, const Plan& plan, CampaignStore& store, const TrialFunction& trial,
                       const RunOptions& opt) {
  const auto t0 = Clock::now();
  RunSummary sum;
  sum.planned = static_cast<long>(plan.trials.size());

  // What is left of this shard: resume skips every trial already stored.
  const std::set<TrialKey> done = store.finishedKeys();
  std::vector<const PlannedTrial*> todo;
  for (std::size_t i = 0; i < plan.trials.size(); ++i) {
    if (!inShard(i, opt.shard_k, opt.shard_n)) continue;
    ++sum.in_shard;
    if (done.count(plan.trials[i].key)) ++sum.already_done;
    else todo.push_back(&plan.trials[i]);
  }
  int jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  jobs = std::max(1, std::min<int>(jobs, static_cast<int>(todo.size())));
  sum.jobs = jobs;

  std::atomic<std::size_t> next{0};
  std::atomic<bool> abort{false};
  std::atomic<long> finished{0}, n_success{0}, n_failure{0}, n_unstable{0}, n_error{0};
  std::atomic<int> workers_left{jobs};
  std::mutex m;                   // guards queue, fatal, workers_done
  std::condition_variable cv;     // writer: work queued or workers done; main: progress tick
  std::vector<TrialRecord> queue;
  std::exception_ptr fatal;
  bool workers_done = false;
  auto stopRequested = [&] { return abort.load() || (opt.stop && opt.stop->load()); };

  auto worker = [&] {
    while (!stopRequested()) {
      const std::size_t i = next++;
      if (i >= todo.size()) break;
      const PlannedTrial& t = *todo[i];
      const Ranking& r = plan.rankings[static_cast<std::size_t>(t.shape_index)];
      TrialRecord rec;
      rec.trial = t;
      const auto start = Clock::now();
      try {
        rec.result = trial(r.contour, r.configs.at(static_cast<std::size_t>(t.key.config_id)).config, t.conditions,
                           campaign.physics);
      } catch (const InputError&) {
        std::lock_guard<std::mutex> lock(m);
        if (!fatal) fatal = std::current_exception();
        abort = true;
        break;
      } catch (const std::exception& e) {
        rec.error = e.what()[0] ? e.what() : "exception";
      }
      rec.wall_s = secondsSince(start);
      if (!rec.error.empty()) ++n_error;
      else if (rec.result.status == physics::TrialStatus::Success) ++n_success;
      else if (rec.result.status == physics::TrialStatus::Unstable) ++n_unstable;
      else ++n_failure;
      {
        std::lock_guard<std::mutex> lock(m);
        queue.push_back(std::move(rec));
      }
      ++finished;
      cv.notify_all();
    }
    if (--workers_left == 0) cv.notify_all();
  };

  // The single writer: batches of finished trials, one transaction each.
  long stored = 0;
  double store_s = 0;
  auto writer = [&] {
    std::vector<TrialRecord> batch;
    for (;;) {
      bool last = false;
      {
        std::unique_lock<std::mutex> lock(m);
        cv.wait_for(lock, std::chrono::duration<double>(opt.batch_interval_s), [&] {
          return static_cast<int>(queue.size()) >= opt.batch_trials || workers_done;
        });
        last = workers_done;
        batch.swap(queue);
      }
      if (!batch.empty()) {
        const auto start = Clock::now();
        try {
          store.insert(batch);
        } catch (...) {
          std::lock_guard<std::mutex> lock(m);
          if (!fatal) fatal = std::current_exception();
          abort = true;
          return;
        }
        store_s += secondsSince(start);
        stored += static_cast<long>(batch.size());
        batch.clear();
      }
      if (last) {
        std::lock_guard<std::mutex> lock(m);
        if (queue.empty()) return;
      }
    }
  };

  auto progressLine = [&](bool final_line) {
    const long f = finished.load();
    const double el = secondsSince(t0);
    const double rate = el > 0 ? f / el : 0;
    const long left = static_cast<long>(todo.size()) - f;
    char buf[256];
    std::snprintf(buf, sizeof buf, "campaign: %ld/%ld trials  %.1f/s  success %.0f%%  ETA %s",
                  sum.already_done + f, sum.in_shard, rate, f ? 100.0 * n_success.load() / f : 0.0,
                  final_line ? "0:00" : (rate > 0 ? clockText(left / rate) : std::string("--:--")).c_str());
    if (opt.progress_in_place) *opt.progress << '\r' << buf << "\033[K" << (final_line ? "\n" : "") << std::flush;
    else *opt.progress << buf << "\n" << std::flush;
  };

  std::thread writer_thread(writer);
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  {
    const double tick = opt.progress_in_place ? 0.2 : opt.progress_interval_s;
    auto last_print = Clock::now();
    std::unique_lock<std::mutex> lock(m);
    while (workers_left.load() > 0) {
      cv.wait_for(lock, std::chrono::milliseconds(100));
      if (opt.progress && secondsSince(last_print) >= tick) {
        lock.unlock();
        progressLine(false);
        last_print = Clock::now();
        lock.lock();
      }
    }
  }
  for (auto& t : pool) t.join();
  {
    std::lock_guard<std::mutex> lock(m);
    workers_done = true;
  }
  cv.notify_all();
  writer_thread.join();
  if (opt.progress && (opt.progress_in_place || !todo.empty())) progressLine(true);

  sum.run = stored;
  sum.success = n_success;
  sum.failure = n_failure;
  sum.unstable = n_unstable;
  sum.errors = n_error;
  sum.interrupted = sum.already_done + stored < sum.in_shard;
  sum.wall_s = secondsSince(t0);
  sum.store_s = store_s;
  if (fatal) std::rethrow_exception(fatal);
  return sum;
}

void printSummary(std::ostream& out, const RunSummary& s, const std::string& db_path) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "campaign: %ld trials in this shard of %ld; %ld were already stored, %ld run now in %.1f s "
                "(%.1f trials/s on %d jobs)\n"
                "campaign: %ld success, %ld failure, %ld unstable, %ld error; store %.1f%% of wall time\n",
                s.in_shard, s.planned, s.already_done, s.run, s.wall_s, s.wall_s > 0 ? s.run / s.wall_s : 0.0, s.jobs,
                s.success, s.failure, s.unstable, s.errors, s.wall_s > 0 ? 100 * s.store_s / s.wall_s : 0.0);
  out << buf;
  if (s.interrupted)
    out << "campaign: stopped early; run the same command again to resume (" << s.in_shard - s.already_done - s.run
        << " trials left)\n";
  out << "campaign: results in " << db_path << "\n";
}

}  // namespace gripsim::campaign
