// The campaign runner: a pool of trial workers, one writer thread owning the store, and a
// progress line on the calling thread.
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <mutex>
#include <ostream>
#include <set>
#include <thread>
#include <vector>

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

// What is left of this shard: resume skips every trial already stored.
std::vector<const PlannedTrial*> pendingTrials(const Plan& plan, const std::set<TrialKey>& done, const RunOptions& opt,
                                               RunSummary* sum) {
  std::vector<const PlannedTrial*> todo;
  for (std::size_t i = 0; i < plan.trials.size(); ++i) {
    if (!inShard(i, opt.shard_k, opt.shard_n)) continue;
    ++sum->in_shard;
    if (done.count(plan.trials[i].key)) ++sum->already_done;
    else todo.push_back(&plan.trials[i]);
  }
  return todo;
}

int workerCount(const RunOptions& opt, std::size_t todo) {
  const int jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, std::min<int>(jobs, static_cast<int>(todo)));
}

// One run's shared state: worker threads take trials, the writer thread stores them, the
// calling thread prints progress.
class Run {
public:
  Run(const Campaign& campaign, const Plan& plan, CampaignStore& store, const TrialFunction& trial,
      const RunOptions& opt, const RunSummary& setup, std::vector<const PlannedTrial*> todo, Clock::time_point t0)
      : campaign_(campaign), plan_(plan), store_(store), trial_(trial), opt_(opt), setup_(setup),
        todo_(std::move(todo)), t0_(t0) {}

  // Runs every pending trial on `jobs` workers; returns when all are stored (or it stopped).
  void execute(int jobs) {
    workers_left_ = jobs;
    std::thread writer_thread([this] { writer(); });
    std::vector<std::thread> pool;
    for (int j = 0; j < jobs; ++j) pool.emplace_back([this] { worker(); });
    watchProgress();
    for (auto& t : pool) t.join();
    {
      std::lock_guard<std::mutex> lock(m_);
      workers_done_ = true;
    }
    cv_.notify_all();
    writer_thread.join();
    if (opt_.progress && (opt_.progress_in_place || !todo_.empty())) progressLine(true);
  }

  void summarise(RunSummary* sum) const {
    sum->run = stored_;
    sum->success = n_success_;
    sum->failure = n_failure_;
    sum->unstable = n_unstable_;
    sum->errors = n_error_;
    sum->interrupted = sum->already_done + stored_ < sum->in_shard;
    sum->store_s = store_s_;
  }
  const std::exception_ptr& fatal() const { return fatal_; }

private:
  bool stopRequested() const { return abort_.load() || (opt_.stop && opt_.stop->load()); }

  void worker() {
    while (!stopRequested()) {
      const std::size_t i = next_++;
      if (i >= todo_.size()) break;
      const PlannedTrial& t = *todo_[i];
      const Ranking& r = plan_.rankings[static_cast<std::size_t>(t.shape_index)];
      TrialRecord rec;
      rec.trial = t;
      // The campaign's settings on the trial's own engine.
      physics::PhysicsSettings physics = campaign_.physics;
      physics.engine = t.key.engine;
      const auto start = Clock::now();
      try {
        // The shape's own prism: a mesh's height, the shape's height_mm, mass_kg or density_kg_m3.
        physics::applyObjectSize(r.contour, campaign_.shapes.at(static_cast<std::size_t>(t.shape_index)).object,
                                 physics);
        rec.result = trial_(r.contour, r.configs.at(static_cast<std::size_t>(t.key.config_id)).config, t.conditions,
                            physics);
      } catch (const InputError&) {
        std::lock_guard<std::mutex> lock(m_);
        if (!fatal_) fatal_ = std::current_exception();
        abort_ = true;
        break;
      } catch (const std::exception& e) {
        rec.error = e.what()[0] ? e.what() : "exception";
      }
      rec.wall_s = secondsSince(start);
      if (!rec.error.empty()) ++n_error_;
      else if (rec.result.status == physics::TrialStatus::Success) ++n_success_;
      else if (rec.result.status == physics::TrialStatus::Unstable) ++n_unstable_;
      else ++n_failure_;
      {
        std::lock_guard<std::mutex> lock(m_);
        queue_.push_back(std::move(rec));
      }
      ++finished_;
      cv_.notify_all();
    }
    if (--workers_left_ == 0) cv_.notify_all();
  }

  // The single writer: batches of finished trials, one transaction each.
  void writer() {
    std::vector<TrialRecord> batch;
    for (;;) {
      bool last = false;
      {
        std::unique_lock<std::mutex> lock(m_);
        cv_.wait_for(lock, std::chrono::duration<double>(opt_.batch_interval_s), [&] {
          return static_cast<int>(queue_.size()) >= opt_.batch_trials || workers_done_;
        });
        last = workers_done_;
        batch.swap(queue_);
      }
      if (!batch.empty()) {
        const auto start = Clock::now();
        try {
          store_.insert(batch);
        } catch (...) {
          std::lock_guard<std::mutex> lock(m_);
          if (!fatal_) fatal_ = std::current_exception();
          abort_ = true;
          return;
        }
        store_s_ += secondsSince(start);
        stored_ += static_cast<long>(batch.size());
        batch.clear();
      }
      if (last) {
        std::lock_guard<std::mutex> lock(m_);
        if (queue_.empty()) return;
      }
    }
  }

  // On the calling thread until the last worker ends: a progress line every tick.
  void watchProgress() {
    const double tick = opt_.progress_in_place ? 0.2 : opt_.progress_interval_s;
    auto last_print = Clock::now();
    std::unique_lock<std::mutex> lock(m_);
    while (workers_left_.load() > 0) {
      cv_.wait_for(lock, std::chrono::milliseconds(100));
      if (opt_.progress && secondsSince(last_print) >= tick) {
        lock.unlock();
        progressLine(false);
        last_print = Clock::now();
        lock.lock();
      }
    }
  }

  void progressLine(bool final_line) const {
    const long f = finished_.load();
    const double el = secondsSince(t0_);
    const double rate = el > 0 ? f / el : 0;
    const long left = static_cast<long>(todo_.size()) - f;
    char buf[256];
    std::snprintf(buf, sizeof buf, "campaign: %ld/%ld trials  %.1f/s  success %.0f%%  ETA %s",
                  setup_.already_done + f, setup_.in_shard, rate, f ? 100.0 * n_success_.load() / f : 0.0,
                  final_line ? "0:00" : (rate > 0 ? clockText(left / rate) : std::string("--:--")).c_str());
    if (opt_.progress_in_place) *opt_.progress << '\r' << buf << "\033[K" << (final_line ? "\n" : "") << std::flush;
    else *opt_.progress << buf << "\n" << std::flush;
  }

  const Campaign& campaign_;
  const Plan& plan_;
  CampaignStore& store_;
  const TrialFunction& trial_;
  const RunOptions& opt_;
  const RunSummary& setup_;  // planned, in_shard, already_done
  const std::vector<const PlannedTrial*> todo_;
  const Clock::time_point t0_;

  std::atomic<std::size_t> next_{0};
  std::atomic<bool> abort_{false};
  std::atomic<long> finished_{0}, n_success_{0}, n_failure_{0}, n_unstable_{0}, n_error_{0};
  std::atomic<int> workers_left_{0};
  std::mutex m_;                  // guards queue_, fatal_, workers_done_
  std::condition_variable cv_;    // writer: work queued or workers done; main: progress tick
  std::vector<TrialRecord> queue_;
  std::exception_ptr fatal_;
  bool workers_done_ = false;
  long stored_ = 0;               // the writer's
  double store_s_ = 0;
};

}  // namespace

RunSummary runCampaign(const Campaign& campaign, const Plan& plan, CampaignStore& store, const TrialFunction& trial,
                       const RunOptions& opt) {
  const auto t0 = Clock::now();
  RunSummary sum;
  sum.planned = static_cast<long>(plan.trials.size());
  std::vector<const PlannedTrial*> todo = pendingTrials(plan, store.finishedKeys(), opt, &sum);
  sum.jobs = workerCount(opt, todo.size());
  Run run(campaign, plan, store, trial, opt, sum, std::move(todo), t0);
  run.execute(sum.jobs);
  run.summarise(&sum);
  sum.wall_s = secondsSince(t0);
  if (run.fatal()) std::rethrow_exception(run.fatal());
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
