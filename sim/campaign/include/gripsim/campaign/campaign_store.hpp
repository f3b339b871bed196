// The campaign store (docs/design.md §Campaigns): one SQLite database per campaign, WAL mode,
// with the campaign's definition, the program version and the selection parameters in a meta
// table and one row per trial (every input, every measure, the status) under a unique trial key.
#pragma once

#include <iosfwd>
#include <set>
#include <string>
#include <vector>

#include "gripsim/campaign/campaign.hpp"
#include "gripsim/physics/trial_fields.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace gripsim::campaign {

struct StoreMeta {
  std::string definition;  // Campaign::canonical()
  std::string version;     // "gripsim 0.1.0"
  std::string selection;   // the selection parameters, readable
  std::string campaign;    // the campaign's name
  std::string shard;       // "K/N", or "merged" (informative; not compared)
  std::string plan;        // planFingerprint of the trial list; compared when both are set
  std::string ranking;     // Campaign::ranking(); empty in databases older than it: "quality"
};
StoreMeta makeStoreMeta(const Campaign& c, const std::string& version, int shard_k, int shard_n);
// Throws InputError(path, ...) when `have` was ranked otherwise than `want` (StoreMeta::ranking):
// trials ranked by learned weights and by the sum are never resumed or merged into one store.
void checkSameRanking(const StoreMeta& have, const std::string& want, const std::string& path,
                      const std::string& other);

// One finished trial: its inputs, what it measured, and its wall time (kept in the store for
// benchmarks, never exported).
struct TrialRecord {
  PlannedTrial trial;
  physics::TrialResult result;
  std::string error;       // non-empty: the trial threw; status "error"
  double wall_s = 0;
};

class CampaignStore {
public:
  // Creates the database with `meta`, or opens an existing one and checks that it holds the
  // same campaign definition and program version; throws InputError(path, ...) otherwise.
  CampaignStore(const std::string& path, const StoreMeta& meta);
  ~CampaignStore();
  CampaignStore(const CampaignStore&) = delete;
  CampaignStore& operator=(const CampaignStore&) = delete;

  std::set<TrialKey> finishedKeys() const;
  long trialCount() const;
  // Inserts the records in one transaction (a key already stored is an internal error).
  void insert(const std::vector<TrialRecord>& records);
  const std::string& path() const { return path_; }

private:
  std::string path_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_ = nullptr;
};

// The meta table of an existing database; throws InputError(path, ...) when it is not one.
StoreMeta readStoreMeta(const std::string& path);

// Whether a campaign starts `path` afresh: missing, or an SQLite database without any table
// (left by a run that failed while creating it, a full disk say). Throws InputError(path, ...)
// when it is not an SQLite database.
bool isFreshStore(const std::string& path);

// The trials as CSV, ordered by trial key (shape, config_id, condition_index, repeat_index,
// engine), every column but the wall time; the engine is the last column. Throws
// InputError(db_path, ...) on a bad database.
void exportCsv(const std::string& db_path, std::ostream& out);

// Combines shard databases into a new one; refuses (InputError) shards of different
// campaigns or program versions, a trial present in two shards, and an existing output
// unless `overwrite`. Returns the number of trials merged.
long mergeStores(const std::string& out_path, const std::vector<std::string>& shard_paths,
                 bool overwrite = false);

// Every trial of a campaign database in trial-key order, read back through the columns it
// was written with (PlannedTrial::shape_index is not stored and reads as 0). A store written
// before the engine column reads as Bullet trials (all trials were), and gains the column
// when a campaign resumes it; a store without another column is refused ("no such column").
// Throws InputError(db_path, ...) for a missing file or one that is not a gripsim campaign database.
struct StoredTrials {
  StoreMeta meta;
  std::vector<TrialRecord> trials;
};
StoredTrials readTrials(const std::string& db_path);

// The columns exportCsv writes, in its order, as fields of a record (the Python module's
// read_campaign builds its arrays from them).
std::vector<physics::Field<TrialRecord>> exportedFields();

// The status a record is stored with: "success", "failure", "unstable", or "error" when the
// trial threw.
std::string storedStatus(const TrialRecord& r);

// "ok", or the first problem PRAGMA integrity_check reports.
std::string integrityCheck(const std::string& db_path);

}  // namespace gripsim::campaign
