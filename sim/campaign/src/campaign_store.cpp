// The campaign store on SQLite's C API: schema, resume, batched inserts, CSV export, merge.
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <functional>
#include <memory>
#include <ostream>
#include <sstream>

#include "campaign_util.hpp"
#include "store_sqlite.hpp"
#include "gripsim/error.hpp"
#include "gripsim/campaign/campaign_store.hpp"

namespace gripsim::campaign {
namespace {

const char* statusText(const TrialRecord& r) {
  if (!r.error.empty()) return "error";
  switch (r.result.status) {
    case physics::TrialStatus::Success: return "success";
    case physics::TrialStatus::Failure: return "failure";
    case physics::TrialStatus::Unstable: return "unstable";
  }
  return "failure";
}

// One column of the trials table: its name, SQL type and how a record fills it.
struct Column {
  std::string name;
  const char* type;
  std::function<void(sqlite3_stmt*, int, const TrialRecord&)> bind;
  bool exported = true;
};

void bindReal(sqlite3_stmt* s, int i, double x) {
  if (std::isfinite(x)) sqlite3_bind_double(s, i, x);
  else sqlite3_bind_null(s, i);
}
void bindText(sqlite3_stmt* s, int i, const std::string& t) {
  sqlite3_bind_text(s, i, t.c_str(), static_cast<int>(t.size()), SQLITE_TRANSIENT);
}

const std::vector<Column>& columns() {
  static const std::vector<Column> cols = [] {
    std::vector<Column> c;
    auto integer = [&c](std::string n, std::function<long long(const TrialRecord&)> f) {
      c.push_back({std::move(n), "INTEGER NOT NULL",
                   [f](sqlite3_stmt* s, int i, const TrialRecord& r) { sqlite3_bind_int64(s, i, f(r)); }});
    };
    auto real = [&c](std::string n, std::function<double(const TrialRecord&)> f) {
      c.push_back({std::move(n), "REAL", [f](sqlite3_stmt* s, int i, const TrialRecord& r) { bindReal(s, i, f(r)); }});
    };
    auto text = [&c](std::string n, std::function<std::string(const TrialRecord&)> f) {
      c.push_back({std::move(n), "TEXT NOT NULL",
                   [f](sqlite3_stmt* s, int i, const TrialRecord& r) { bindText(s, i, f(r)); }});
    };
    // The trial key.
    text("shape", [](const TrialRecord& r) { return r.trial.key.shape; });
    integer("config_id", [](const TrialRecord& r) { return r.trial.key.config_id; });
    integer("condition_index", [](const TrialRecord& r) { return r.trial.key.condition; });
    integer("repeat_index", [](const TrialRecord& r) { return r.trial.key.repeat; });
    // Inputs: the configuration and its criteria.
    integer("rank", [](const TrialRecord& r) { return r.trial.rank; });
    integer("grasp_id", [](const TrialRecord& r) { return r.trial.grasp_id; });
    integer("two_finger", [](const TrialRecord& r) { return r.trial.two_finger ? 1 : 0; });
    real("quality", [](const TrialRecord& r) { return r.trial.quality; });
    real("grasp_quality", [](const TrialRecord& r) { return r.trial.grasp_quality; });
    for (int k = 0; k < kNumCriteria; ++k)
      real(criterionName(k), [k](const TrialRecord& r) { return r.trial.criteria[static_cast<std::size_t>(k)]; });
    real("epsilon", [](const TrialRecord& r) { return r.trial.epsilon ? *r.trial.epsilon : NAN; });
    // Inputs: the conditions.
    real("mu", [](const TrialRecord& r) { return r.trial.conditions.mu; });
    real("weight", [](const TrialRecord& r) { return r.trial.conditions.weight; });
    real("pos_error_mm", [](const TrialRecord& r) { return r.trial.conditions.pos_error_mm; });
    real("yaw_error_deg", [](const TrialRecord& r) { return r.trial.conditions.yaw_error_deg; });
    integer("seed", [](const TrialRecord& r) { return static_cast<long long>(r.trial.conditions.seed); });
    // Outcome and measures (thesis 7.3.1).
    text("status", [](const TrialRecord& r) { return std::string(statusText(r)); });
    integer("success", [](const TrialRecord& r) { return r.error.empty() && r.result.success ? 1 : 0; });
    text("failure_reason", [](const TrialRecord& r) { return r.error.empty() ? r.result.failure_reason : r.error; });
    real("slip_time_s", [](const TrialRecord& r) { return r.result.slip_time_s; });
    real("drop_time_s", [](const TrialRecord& r) { return r.result.drop_time_s; });
    real("com_displacement_grasp_mm", [](const TrialRecord& r) { return r.result.com_displacement_grasp_mm; });
    real("com_displacement_transport_mm", [](const TrialRecord& r) { return r.result.com_displacement_transport_mm; });
    real("rotation_out_of_plane_deg", [](const TrialRecord& r) { return r.result.rotation_out_of_plane_deg; });
    for (std::size_t f = 0; f < 3; ++f) {
      const std::string fn = "f" + std::to_string(f + 1);
      real("finger_slide_" + fn + "_mm", [f](const TrialRecord& r) { return r.result.finger_slide_mm[f]; });
      real("contact_force_" + fn + "_n", [f](const TrialRecord& r) { return r.result.contact_force_n[f]; });
      real("contact_error_" + fn + "_mm", [f](const TrialRecord& r) { return r.result.contact_error_mm[f]; });
    }
    real("applied_palm_offset_mm", [](const TrialRecord& r) { return r.result.applied_palm_offset_mm; });
    real("applied_yaw_offset_deg", [](const TrialRecord& r) { return r.result.applied_yaw_offset_deg; });
    integer("steps", [](const TrialRecord& r) { return r.result.steps; });
    real("simulated_s", [](const TrialRecord& r) { return r.result.simulated_s; });
    text("unstable_reason", [](const TrialRecord& r) { return r.result.unstable_reason; });
    // Wall-clock time: for benchmarks only, never exported (exports must be reproducible).
    real("wall_s", [](const TrialRecord& r) { return r.wall_s; });
    c.back().exported = false;
    return c;
  }();
  return cols;
}

std::string columnList(bool exported_only) {
  std::string s;
  for (const auto& c : columns())
    if (c.exported || !exported_only) s += (s.empty() ? "" : ", ") + c.name;
  return s;
}

bool fileExists(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0;
}

// A prepared statement, finalised on scope exit.
struct Stmt {
  Stmt(sqlite3* db, const std::string& path, const std::string& sql) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) != SQLITE_OK)
      throw InputError(path, errorText(db) + " (is it a gripsim campaign database?)");
  }
  ~Stmt() { sqlite3_finalize(s); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  sqlite3_stmt* s = nullptr;
};

StoreMeta readMeta(sqlite3* db, const std::string& path) {
  StoreMeta m;
  std::string format;
  {
    Stmt st(db, path, "SELECT key, value FROM meta");
    int rc;
    while ((rc = sqlite3_step(st.s)) == SQLITE_ROW) {
      const std::string k = columnText(st.s, 0), v = columnText(st.s, 1);
      if (k == "format") format = v;
      if (k == "definition") m.definition = v;
      if (k == "version") m.version = v;
      if (k == "selection") m.selection = v;
      if (k == "campaign") m.campaign = v;
      if (k == "shard") m.shard = v;
      if (k == "plan") m.plan = v;
    }
    if (rc != SQLITE_DONE) throw InputError(path, errorText(db));
  }
  if (format != kStoreFormat)
    throw InputError(path, "not a gripsim campaign database (no '" + std::string(kStoreFormat) + "' meta)");
  return m;
}

// The tables and the meta rows; the caller holds the write transaction.
void createSchema(sqlite3* db, const std::string& path, const StoreMeta& m) {
  std::string sql = "CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);\nCREATE TABLE trials(";
  for (const auto& c : columns()) sql += c.name + " " + c.type + ", ";
  sql += "UNIQUE(shape, config_id, condition_index, repeat_index));";
  Db::execOn(db, path, sql);
  Stmt st(db, path, "INSERT INTO meta(key, value) VALUES(?, ?)");
  const std::pair<const char*, std::string> rows[] = {
      {"format", kStoreFormat}, {"definition", m.definition}, {"version", m.version}, {"selection", m.selection},
      {"campaign", m.campaign}, {"shard", m.shard},           {"plan", m.plan}};
  for (const auto& [k, v] : rows) {
    sqlite3_reset(st.s);
    bindText(st.s, 1, k);
    bindText(st.s, 2, v);
    if (sqlite3_step(st.s) != SQLITE_DONE) throw InputError(path, errorText(db));
  }
}

bool hasTable(sqlite3* db, const std::string& path, const char* name) {
  Stmt st(db, path, "SELECT count(*) FROM sqlite_master WHERE type='table' AND name=?");
  bindText(st.s, 1, name);
  return sqlite3_step(st.s) == SQLITE_ROW && sqlite3_column_int(st.s, 0) > 0;
}

void checkSameCampaign(const StoreMeta& have, const StoreMeta& want, const std::string& path,
                       const std::string& other) {
  if (have.definition != want.definition)
    throw InputError(path, "holds campaign '" + have.campaign + "' with a different definition than " + other +
                               "; use another database or delete this one");
  if (!have.plan.empty() && !want.plan.empty() && have.plan != want.plan)
    throw InputError(path, "holds trials of campaign '" + have.campaign + "' whose ranking differs from " + other +
                               " (another build's configurations or criteria); use another database or delete this one");
  if (have.version != want.version)
    throw InputError(path, "was written by " + have.version + ", not " + want.version + " (" + other +
                               "); results would not be comparable");
}

}  // namespace

StoreMeta makeStoreMeta(const Campaign& c, const std::string& version, int shard_k, int shard_n) {
  StoreMeta m;
  m.definition = c.canonical();
  m.version = version;
  const auto& p = c.selection;
  m.selection = "mu=" + formatNumber(p.criteria.mu) + " pos_error_mm=" + formatNumber(p.criteria.pos_error_mm) +
                " weight=" + formatNumber(p.criteria.weight) + " eta_mm=" + formatNumber(p.criteria.eta_mm) +
                " generation_mu=" + formatNumber(p.grasps.generation_mu) +
                " min_region_mm=" + formatNumber(p.regions.min_region_mm);
  m.campaign = c.name;
  m.shard = std::to_string(shard_k) + "/" + std::to_string(shard_n);
  return m;
}

CampaignStore::CampaignStore(const std::string& path, const StoreMeta& meta) : path_(path) {
  Db db(path, Db::Mode::Create);
  db.useWriteAheadLog();
  // Schema and meta in one write transaction: a run that fails part-way (a full disk) leaves
  // a database without tables, which the next run sets up; of two runs starting together,
  // the second waits here and then resumes the first one's database.
  db.exec("BEGIN IMMEDIATE");
  if (!hasTable(db.get(), path, "meta")) {
    if (hasTable(db.get(), path, "trials")) throw InputError(path, "not a gripsim campaign database (no meta table)");
    createSchema(db.get(), path, meta);
  }
  db.exec("COMMIT");
  checkSameCampaign(readMeta(db.get(), path), meta, path, "the campaign being run");
  std::string sql = "INSERT INTO trials(" + columnList(false) + ") VALUES(";
  for (std::size_t i = 0; i < columns().size(); ++i) sql += i ? ", ?" : "?";
  sql += ")";
  if (sqlite3_prepare_v2(db.get(), sql.c_str(), -1, &insert_, nullptr) != SQLITE_OK)
    throw InputError(path, errorText(db.get()) + " (trials table of another layout?)");
  db_ = db.release();
}

CampaignStore::~CampaignStore() {
  sqlite3_finalize(insert_);
  if (db_) sqlite3_close(db_);
}

std::set<TrialKey> CampaignStore::finishedKeys() const {
  std::set<TrialKey> keys;
  Stmt st(db_, path_, "SELECT shape, config_id, condition_index, repeat_index FROM trials");
  while (sqlite3_step(st.s) == SQLITE_ROW)
    keys.insert({columnText(st.s, 0), sqlite3_column_int(st.s, 1), sqlite3_column_int(st.s, 2),
                 sqlite3_column_int(st.s, 3)});
  return keys;
}

long CampaignStore::trialCount() const {
  Stmt st(db_, path_, "SELECT count(*) FROM trials");
  return sqlite3_step(st.s) == SQLITE_ROW ? static_cast<long>(sqlite3_column_int64(st.s, 0)) : 0;
}

void CampaignStore::insert(const std::vector<TrialRecord>& records) {
  if (records.empty()) return;
  Db::execOn(db_, path_, "BEGIN IMMEDIATE");
  const auto& cols = columns();
  for (const auto& r : records) {
    sqlite3_reset(insert_);
    sqlite3_clear_bindings(insert_);
    for (std::size_t i = 0; i < cols.size(); ++i) cols[i].bind(insert_, static_cast<int>(i + 1), r);
    if (sqlite3_step(insert_) != SQLITE_DONE) {
      const std::string msg = errorText(db_);
      sqlite3_reset(insert_);
      // An I/O error may have rolled the transaction back already.
      if (!sqlite3_get_autocommit(db_)) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
      throw std::runtime_error(path_ + ": storing trial " + r.trial.key.text() + ": " + msg);
    }
  }
  Db::execOn(db_, path_, "COMMIT");
}

StoreMeta readStoreMeta(const std::string& path) {
  if (!fileExists(path)) throw InputError(path, "no such database");
  Db db(path, Db::Mode::Read);
  return readMeta(db.get(), path);
}

bool isFreshStore(const std::string& path) {
  if (!fileExists(path)) return true;
  Db db(path, Db::Mode::Read);
  Stmt st(db.get(), path, "SELECT count(*) FROM sqlite_master");
  if (sqlite3_step(st.s) != SQLITE_ROW) throw InputError(path, errorText(db.get()));
  return sqlite3_column_int64(st.s, 0) == 0;
}

void exportCsv(const std::string& db_path, std::ostream& out) {
  if (!fileExists(db_path)) throw InputError(db_path, "no such database");
  Db db(db_path, Db::Mode::Read);
  readMeta(db.get(), db_path);
  Stmt st(db.get(), db_path,
          "SELECT " + columnList(true) + " FROM trials ORDER BY shape, config_id, condition_index, repeat_index");
  const int n = sqlite3_column_count(st.s);
  for (int i = 0; i < n; ++i) out << (i ? "," : "") << sqlite3_column_name(st.s, i);
  out << "\n";
  int rc;
  while ((rc = sqlite3_step(st.s)) == SQLITE_ROW) {
    for (int i = 0; i < n; ++i) {
      if (i) out << ',';
      switch (sqlite3_column_type(st.s, i)) {
        case SQLITE_NULL: break;
        case SQLITE_INTEGER: out << sqlite3_column_int64(st.s, i); break;
        case SQLITE_FLOAT: out << formatNumber(sqlite3_column_double(st.s, i)); break;
        default: {
          const std::string t = columnText(st.s, i);
          if (t.find_first_of(",\"\n\r") == std::string::npos) {
            out << t;
          } else {  // RFC 4180 quoting
            out << '"';
            for (char ch : t) out << (ch == '"' ? "\"\"" : std::string(1, ch));
            out << '"';
          }
        }
      }
    }
    out << "\n";
  }
  if (rc != SQLITE_DONE) throw InputError(db_path, errorText(db.get()));
}

long mergeStores(const std::string& out_path, const std::vector<std::string>& shard_paths, bool overwrite) {
  if (shard_paths.empty()) throw InputError(out_path, "merge needs at least one shard database");
  std::vector<StoreMeta> metas;
  for (const auto& p : shard_paths) {
    if (p == out_path) throw InputError(p, "is both the output and a shard");
    metas.push_back(readStoreMeta(p));
  }
  for (std::size_t i = 1; i < metas.size(); ++i) checkSameCampaign(metas[i], metas[0], shard_paths[i], shard_paths[0]);
  if (fileExists(out_path)) {
    if (!overwrite) throw InputError(out_path, "exists; merge writes a new database (remove it first)");
    for (const char* suffix : {"", "-wal", "-shm"}) ::unlink((out_path + suffix).c_str());
  }
  StoreMeta m = metas[0];
  m.shard = "merged from " + std::to_string(shard_paths.size()) + " shards";
  long total = 0;
  try {
    Db db(out_path, Db::Mode::Create);
    db.useWriteAheadLog();
    db.exec("BEGIN");
    createSchema(db.get(), out_path, m);
    db.exec("COMMIT");
    const std::string cols = columnList(false);
    for (const auto& p : shard_paths) {
      Stmt attach(db.get(), out_path, "ATTACH DATABASE ? AS shard");
      bindText(attach.s, 1, p);
      if (sqlite3_step(attach.s) != SQLITE_DONE) throw InputError(p, errorText(db.get()));
      db.exec("BEGIN");
      {
        Stmt dup(db.get(), p,
                 "SELECT s.shape, s.config_id, s.condition_index, s.repeat_index FROM shard.trials s JOIN main.trials m "
                 "USING(shape, config_id, condition_index, repeat_index) LIMIT 1");
        if (sqlite3_step(dup.s) == SQLITE_ROW) {
          const TrialKey k{columnText(dup.s, 0), sqlite3_column_int(dup.s, 1), sqlite3_column_int(dup.s, 2),
                           sqlite3_column_int(dup.s, 3)};
          throw InputError(p, "trial " + k.text() + " is also in an earlier shard; refusing to merge duplicates");
        }
      }
      db.exec("INSERT INTO main.trials(" + cols + ") SELECT " + cols + " FROM shard.trials");
      total += sqlite3_changes(db.get());
      db.exec("COMMIT");
      db.exec("DETACH DATABASE shard");
    }
  } catch (...) {
    for (const char* suffix : {"", "-wal", "-shm"}) ::unlink((out_path + suffix).c_str());
    throw;
  }
  return total;
}

std::string integrityCheck(const std::string& db_path) {
  if (!fileExists(db_path)) throw InputError(db_path, "no such database");
  Db db(db_path, Db::Mode::Read);
  Stmt st(db.get(), db_path, "PRAGMA integrity_check");
  return sqlite3_step(st.s) == SQLITE_ROW ? columnText(st.s, 0) : errorText(db.get());
}

}  // namespace gripsim::campaign
