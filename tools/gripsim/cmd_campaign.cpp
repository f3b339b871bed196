// gripsim campaign / export / merge (docs/design.md §Campaigns): batch physics trials from a
// campaign file into a resumable SQLite store, its CSV export, and the merge of shard databases.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "gripsim/error.hpp"
#include "gripsim/campaign/campaign.hpp"
#include "gripsim/campaign/campaign_runner.hpp"
#include "gripsim/campaign/campaign_store.hpp"
#include "gripsim/io/files.hpp"
#include "gripsim/physics/trial.hpp"

#ifdef GRIPSIM_WITH_MPI
#include <mpi.h>
#endif

namespace gripsim::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void onInterrupt(int) { g_stop = true; }

// First Ctrl-C: finish the trials in flight and stop; a second one kills (SA_RESETHAND).
void installInterruptHandler() {
  struct sigaction sa {};
  sa.sa_handler = onInterrupt;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

struct CampaignCliOptions {
  std::string file;
  int jobs = 0;
  std::string db;
  std::string shard;
  bool mpi = false;
  bool quiet = false;
};

std::string defaultDb(const campaign::Campaign& c, int k, int n) {
  std::string stem = "results/campaigns/" + c.name;
  if (n > 1) stem += ".shard-" + std::to_string(k) + "-of-" + std::to_string(n);
  return stem + ".db";
}

void ensureParent(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  if (ec) throw InputError(path, "cannot create its folder: " + ec.message());
}

physics::TrialResult realTrial(const Contour& contour, const Configuration& config, const physics::TrialConditions& cond,
                           const physics::PhysicsSettings& physics) {
  return physics::runTrial(contour, config, cond, physics);
}

// Runs shard k of n into db; returns true when the shard is complete.
bool runShard(const campaign::Campaign& c, const campaign::Plan& plan, const std::string& db, int k, int n,
              const CampaignCliOptions& o, bool progress) {
  ensureParent(db);
  campaign::StoreMeta meta = campaign::makeStoreMeta(c, "gripsim " GRIPSIM_VERSION, k, n);
  meta.plan = campaign::planFingerprint(plan);  // refuses trials ranked by a different build
  campaign::CampaignStore store(db, meta);
  campaign::RunOptions ro;
  ro.jobs = o.jobs;
  ro.shard_k = k;
  ro.shard_n = n;
  ro.stop = &g_stop;
  ro.progress = progress ? &std::cerr : nullptr;
  ro.progress_in_place = progress && ::isatty(STDERR_FILENO);
  const campaign::RunSummary s = campaign::runCampaign(c, plan, store, realTrial, ro);
  if (!o.quiet) campaign::printSummary(std::cerr, s, db);
  return !s.interrupted;
}

campaign::Plan planCampaign(const campaign::Campaign& c, int jobs, bool verbose) {
  if (verbose) std::cerr << "campaign: " << c.name << ": ranking " << c.shapes.size() << " shapes\n";
  campaign::Plan plan = campaign::buildPlan(c, campaign::rankCampaignShapes(c, jobs > 0 ? jobs : 0));
  if (verbose) {
    std::cerr << "campaign: " << plan.trials.size() << " trials (" << c.conditions.size() << " condition sets x "
              << c.repeats << " repeats per configuration";
    if (c.engines.size() > 1) {
      std::cerr << " x " << c.engines.size() << " engines:";
      for (const auto e : c.engines) std::cerr << " " << physics::engineName(e);
    }
    std::cerr << ")\n";
  }
  return plan;
}

#ifdef GRIPSIM_WITH_MPI
// Every rank runs shard rank+1 of size into its own database; rank 0 merges them into db.
int runMpi(const campaign::Campaign& c, const CampaignCliOptions& o) {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::string db = o.db.empty() ? defaultDb(c, 1, 1) : o.db;
  const std::string mine = db + ".rank-" + std::to_string(rank + 1) + "-of-" + std::to_string(size);
  int ok = 1;
  std::string error;
  try {
    const campaign::Plan plan = planCampaign(c, o.jobs, rank == 0 && !o.quiet);
    ok = runShard(c, plan, mine, rank + 1, size, o, rank == 0 && !o.quiet) ? 1 : 0;
  } catch (const std::exception& e) {
    ok = 0;
    error = e.what();
  }
  if (!error.empty()) std::cerr << "gripsim: error: rank " << rank << ": " << error << "\n";
  int all_ok = 0;
  MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  int rc = all_ok ? 0 : 2;
  if (rank == 0 && all_ok) {
    std::vector<std::string> shards;
    for (int r = 1; r <= size; ++r) shards.push_back(db + ".rank-" + std::to_string(r) + "-of-" + std::to_string(size));
    try {
      const long n = campaign::mergeStores(db, shards, true);
      if (!o.quiet) std::cerr << "campaign: merged " << n << " trials from " << size << " ranks into " << db << "\n";
    } catch (const std::exception& e) {
      std::cerr << "gripsim: error: " << e.what() << "\n";
      rc = 2;
    }
  }
  MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
  MPI_Finalize();
  return rc;
}
#endif

}  // namespace

void addCampaignCommand(CLI::App& app) {
  auto o = std::make_shared<CampaignCliOptions>();
  auto* cmd = app.add_subcommand("campaign", "Batch physics trials from a campaign file, resumable");
  cmd->add_option("FILE", o->file, "campaign file (YAML; see scenes/campaigns/README.md)")->required();
  cmd->add_option("--jobs,-j", o->jobs, "worker threads (default: every core)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--db", o->db, "database file (default: results/campaigns/<name>.db)");
  cmd->add_option("--shard", o->shard, "run shard K of N (K/N, 1 <= K <= N) of the trials");
#ifdef GRIPSIM_WITH_MPI
  cmd->add_flag("--mpi", o->mpi, "under mpirun: every rank runs its shard, rank 0 merges into --db");
#endif
  cmd->add_flag("--quiet,-q", o->quiet, "no progress or summary on stderr");
  cmd->callback([o] {
    const campaign::Campaign c = campaign::loadCampaignFile(o->file);
    installInterruptHandler();
#ifdef GRIPSIM_WITH_MPI
    if (o->mpi) {
      if (!o->shard.empty()) throw InputError("--shard", "--mpi picks the shards itself (one per rank)");
      const int rc = runMpi(c, *o);
      if (rc != 0) std::exit(rc);
      return;
    }
#endif
    int k = 1, n = 1;
    if (!o->shard.empty()) std::tie(k, n) = campaign::parseShard(o->shard);
    const std::string db = o->db.empty() ? defaultDb(c, k, n) : o->db;
    // Refuse a database of another campaign before the (possibly long) ranking.
    if (!campaign::isFreshStore(db)) {
      const campaign::StoreMeta have = campaign::readStoreMeta(db);
      campaign::checkSameRanking(have, c.ranking(), db, o->file);
      if (have.definition != c.canonical())
        throw InputError(db, "holds campaign '" + have.campaign + "' with a different definition than " + o->file +
                                 "; use another --db or delete it");
    }
    const campaign::Plan plan = planCampaign(c, o->jobs, !o->quiet);
    const bool complete = runShard(c, plan, db, k, n, *o, !o->quiet);
    if (!complete) std::exit(130);  // interrupted: the shell's convention for SIGINT
  });
}

void addExportCommand(CLI::App& app) {
  auto db = std::make_shared<std::string>();
  auto csv = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("export", "Write a campaign database's trials as CSV, ordered by trial key");
  cmd->add_option("DB", *db, "campaign database")->required();
  cmd->add_option("--csv", *csv, "output CSV file ('-' for standard output)")->required();
  cmd->callback([db, csv] {
    if (*csv == "-") {
      campaign::exportCsv(*db, std::cout);
      return;
    }
    io::writeFileAtomic(*csv, [&](std::ostream& out) { campaign::exportCsv(*db, out); });
  });
}

void addMergeCommand(CLI::App& app) {
  auto out = std::make_shared<std::string>();
  auto shards = std::make_shared<std::vector<std::string>>();
  auto* cmd = app.add_subcommand("merge", "Combine shard databases of one campaign into a new database");
  cmd->add_option("OUT", *out, "the merged database to create")->required();
  cmd->add_option("SHARD", *shards, "shard databases (from --shard K/N)")->required();
  cmd->callback([out, shards] {
    ensureParent(*out);
    const long n = campaign::mergeStores(*out, *shards);
    std::cerr << "merge: " << n << " trials from " << shards->size() << " databases into " << *out << "\n";
  });
}

}  // namespace gripsim::cli
