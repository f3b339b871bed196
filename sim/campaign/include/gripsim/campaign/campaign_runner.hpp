// Runs a campaign's trials (docs/design.md §Campaigns): worker threads take trials from the plan,
// one fresh world each (the trial function's business), a single writer thread stores finished
// trials in batched transactions, a progress line goes to stderr, and a stop request (SIGINT)
// ends the run after the trials in flight, keeping everything finished.
#pragma once

#include <atomic>
#include <functional>
#include <iosfwd>

#include "gripsim/campaign/campaign.hpp"
#include "gripsim/campaign/campaign_store.hpp"

namespace gripsim::campaign {

// The signature of runTrial without the observer: the runner takes it as a parameter so
// that scheduling, storing, resuming and sharding can be tested with a cheap fake.
using TrialFunction = std::function<physics::TrialResult(const Contour&, const Configuration&, const physics::TrialConditions&,
                                                const physics::PhysicsSettings&)>;

struct RunOptions {
  int jobs = 0;                          // worker threads; 0: every core
  int shard_k = 1, shard_n = 1;          // run shard K of N
  const std::atomic<bool>* stop = nullptr;  // set (by a signal handler) to stop cleanly
  std::ostream* progress = nullptr;      // progress and summary; nullptr: silent
  bool progress_in_place = false;        // a terminal: one line redrawn with '\r'
  double progress_interval_s = 5.0;      // plain lines this often when not in place
  int batch_trials = 256;                // store at most this many trials per transaction
  double batch_interval_s = 0.5;         // and at least this often
};

struct RunSummary {
  long planned = 0;          // trials of the whole campaign
  long in_shard = 0;         // of them in this shard
  long already_done = 0;     // found finished in the store (resumed)
  long run = 0;              // run and stored now
  long success = 0, failure = 0, unstable = 0, errors = 0;  // of those run now
  int jobs = 0;              // worker threads used
  bool interrupted = false;  // stopped before the shard was complete
  double wall_s = 0;
  double store_s = 0;        // the writer's time inside SQLite
};

// Runs every trial of the shard that the store does not hold yet. An InputError thrown by
// the trial function (a bad hand model, say) stops the run and is rethrown after the
// finished trials are stored; any other exception is stored as that trial's "error".
RunSummary runCampaign(const Campaign& campaign, const Plan& plan, CampaignStore& store,
                       const TrialFunction& trial, const RunOptions& options);

// The summary as a few readable lines.
void printSummary(std::ostream& out, const RunSummary& s, const std::string& db_path);

}  // namespace gripsim::campaign
