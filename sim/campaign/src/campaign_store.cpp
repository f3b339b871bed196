// The campaign store on SQLite's C API: schema, resume, batched inserts, CSV export, merge.
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <functional>
#include <memory>
#include <ostream>
#include <set>
#include <sstream>

#include "campaign_util.hpp"
#include "store_sqlite.hpp"
#include "gripsim/error.hpp"
#include "gripsim/format.hpp"
#include "gripsim/io/files.hpp"
#include "gripsim/campaign/campaign_store.hpp"
#include "gripsim/physics/trial_fields.hpp"

namespace gripsim::campaign {
namespace {

using physics::Field;
using physics::FieldType;

constexpr const char* kErrorStatus = "error";
constexpr const char* kNotACampaignDb = "not a gripsim campaign database";
// A trial's identity: the UNIQUE key of the table and the order of the export.
constexpr const char* kKeyColumns = "shape, config_id, condition_index, repeat_index, engine";

// A field of a part of the record (its conditions, its result ...) as a field of the record.
template <class Part, class Access>
Field<TrialRecord> partField(const Field<Part>& f, Access part) {
  Field<TrialRecord> g;
  static_cast<physics::FieldInfo&>(g) = f;
  g.get = [get = f.get, part](const TrialRecord& r) { return get(part(r)); };
  g.set = [set = f.set, part](TrialRecord& r, const CellValue& v) { set(part(r), v); };
  return g;
}

Field<TrialRecord> recordField(std::string name, FieldType type, std::function<CellValue(const TrialRecord&)> get,
                               std::function<void(TrialRecord&, const CellValue&)> set) {
  Field<TrialRecord> f;
  f.name = std::move(name);
  f.type = type;
  f.get = std::move(get);
  f.set = std::move(set);
  return f;
}

Field<TrialRecord> integer(std::string name, int PlannedTrial::*m) {
  return recordField(
      std::move(name), FieldType::Integer, [m](const TrialRecord& r) { return CellValue(static_cast<long long>(r.trial.*m)); },
      [m](TrialRecord& r, const CellValue& v) { r.trial.*m = static_cast<int>(std::get<long long>(v)); });
}
Field<TrialRecord> keyInteger(std::string name, int TrialKey::*m) {
  return recordField(
      std::move(name), FieldType::Integer, [m](const TrialRecord& r) { return CellValue(static_cast<long long>(r.trial.key.*m)); },
      [m](TrialRecord& r, const CellValue& v) { r.trial.key.*m = static_cast<int>(std::get<long long>(v)); });
}
Field<TrialRecord> real(std::string name, double PlannedTrial::*m) {
  return recordField(
      std::move(name), FieldType::Real, [m](const TrialRecord& r) { return CellValue(r.trial.*m); },
      [m](TrialRecord& r, const CellValue& v) { r.trial.*m = std::get<double>(v); });
}

// One column of the trials table: a field of the record, whether the export shows it, and for
// a column added after the first layout, the SQL value that a store written before it means
// (such a store is read with that value and gains the column when resumed; a column without
// one is required, and an older store without it is refused with "no such column").
struct Column {
  Field<TrialRecord> field;
  bool exported = true;
  const char* older_stores = nullptr;
};

// The planned trial's columns: the key, then the configuration and its criteria.
void addPlannedTrialColumns(std::vector<Column>& c) {
  c.push_back({recordField(
      "shape", FieldType::Text, [](const TrialRecord& r) { return CellValue(r.trial.key.shape); },
      [](TrialRecord& r, const CellValue& v) { r.trial.key.shape = std::get<std::string>(v); })});
  c.push_back({keyInteger("config_id", &TrialKey::config_id)});
  c.push_back({keyInteger("condition_index", &TrialKey::condition)});
  c.push_back({keyInteger("repeat_index", &TrialKey::repeat)});
  c.push_back({integer("rank", &PlannedTrial::rank)});
  c.push_back({integer("grasp_id", &PlannedTrial::grasp_id)});
  c.push_back({recordField(
      "two_finger", FieldType::Boolean, [](const TrialRecord& r) { return CellValue(r.trial.two_finger ? 1LL : 0LL); },
      [](TrialRecord& r, const CellValue& v) { r.trial.two_finger = std::get<long long>(v) != 0; })});
  c.push_back({real("quality", &PlannedTrial::quality)});
  c.push_back({real("grasp_quality", &PlannedTrial::grasp_quality)});
  for (int k = 0; k < kNumCriteria; ++k) {
    const auto i = static_cast<std::size_t>(k);
    c.push_back({recordField(
        criterionName(k), FieldType::Real, [i](const TrialRecord& r) { return CellValue(r.trial.criteria[i]); },
        [i](TrialRecord& r, const CellValue& v) { r.trial.criteria[i] = std::get<double>(v); })});
  }
  c.push_back({recordField(
      "epsilon", FieldType::Real, [](const TrialRecord& r) { return CellValue(r.trial.epsilon.value_or(NAN)); },
      [](TrialRecord& r, const CellValue& v) {
        const double e = std::get<double>(v);
        r.trial.epsilon = std::isnan(e) ? std::nullopt : std::optional<double>(e);
      })});
}

// The prism a trial simulated: measures added after the engine, last in the table and the
// export; a store written before them reads them as NULL (not known) and gains them on resume.
bool isObjectColumn(const std::string& name) { return name == "object_height_mm" || name == "object_mass_kg"; }

// The outcome and measures. A trial that threw has none: it is stored with status "error",
// success 0 and its message as the failure reason, and read back the same way (status is
// read before failure_reason).
void addResultColumns(std::vector<Column>& c) {
  for (const auto& f : physics::resultFields()) {
    if (isObjectColumn(f.name)) continue;  // after the engine (columns())
    Field<TrialRecord> g = partField(f, [](auto& r) -> auto& { return r.result; });
    if (f.name == "status") {
      g.get = [get = g.get](const TrialRecord& r) { return r.error.empty() ? get(r) : CellValue(std::string(kErrorStatus)); };
      g.set = [set = g.set](TrialRecord& r, const CellValue& v) {
        if (std::get<std::string>(v) == kErrorStatus) r.error = kErrorStatus;
        else set(r, v);
      };
    } else if (f.name == "success") {
      g.get = [get = g.get](const TrialRecord& r) { return r.error.empty() ? get(r) : CellValue(0LL); };
    } else if (f.name == "failure_reason") {
      g.get = [get = g.get](const TrialRecord& r) { return r.error.empty() ? get(r) : CellValue(r.error); };
      g.set = [set = g.set](TrialRecord& r, const CellValue& v) {
        if (r.error.empty()) set(r, v);
        else r.error = std::get<std::string>(v);
      };
    }
    c.push_back({std::move(g)});
  }
}

physics::EngineKind engineOf(const std::string& name) {
  const auto e = physics::parseEngine(name);
  if (!e)
    throw InputError("column engine", "unknown engine '" + name + "' (expected " + physics::engineChoices() + ")");
  return *e;
}

// Every column of the trials table, in table order.
const std::vector<Column>& columns() {
  static const std::vector<Column> cols = [] {
    std::vector<Column> c;
    addPlannedTrialColumns(c);
    for (const auto& f : physics::conditionColumns())
      c.push_back({partField(f, [](auto& r) -> auto& { return r.trial.conditions; })});
    addResultColumns(c);
    // Wall-clock time: for benchmarks only, never exported (exports must be reproducible).
    c.push_back({recordField(
                     "wall_s", FieldType::Real, [](const TrialRecord& r) { return CellValue(r.wall_s); },
                     [](TrialRecord& r, const CellValue& v) { r.wall_s = std::get<double>(v); }),
                 false});
    // The engine, part of the key, last in the table and the export: columns readers index by
    // position keep their places. Every trial before engines was a Bullet trial.
    const auto engine_of = [](const TrialRecord& r) {
      return CellValue(std::string(physics::engineName(r.trial.key.engine)));
    };
    const auto set_engine = [](TrialRecord& r, const CellValue& v) {
      r.trial.key.engine = engineOf(std::get<std::string>(v));
    };
    c.push_back({recordField("engine", FieldType::Text, engine_of, set_engine), true, "'bullet'"});
    for (const auto& f : physics::resultFields())
      if (isObjectColumn(f.name)) c.push_back({partField(f, [](auto& r) -> auto& { return r.result; }), true, "NULL"});
    return c;
  }();
  return cols;
}

const char* sqlType(FieldType t) {
  switch (t) {
    case FieldType::Real: return "REAL";
    case FieldType::Text: return "TEXT NOT NULL";
    case FieldType::Integer:
    case FieldType::Unsigned:
    case FieldType::Boolean: return "INTEGER NOT NULL";
  }
  return "REAL";
}

void bindValue(sqlite3_stmt* s, int i, const CellValue& v) {
  if (const auto* n = std::get_if<long long>(&v)) {
    sqlite3_bind_int64(s, i, *n);
  } else if (const auto* x = std::get_if<double>(&v)) {
    if (std::isfinite(*x)) sqlite3_bind_double(s, i, *x);
    else sqlite3_bind_null(s, i);
  } else {
    const auto& t = std::get<std::string>(v);
    sqlite3_bind_text(s, i, t.c_str(), static_cast<int>(t.size()), SQLITE_TRANSIENT);
  }
}

// Column i of the current row as the field's value (NULL reals read as NaN).
CellValue columnValue(sqlite3_stmt* s, int i, FieldType type) {
  switch (type) {
    case FieldType::Real:
      return sqlite3_column_type(s, i) == SQLITE_NULL ? CellValue(NAN) : CellValue(sqlite3_column_double(s, i));
    case FieldType::Text: return columnText(s, i);
    case FieldType::Integer:
    case FieldType::Unsigned:
    case FieldType::Boolean: return static_cast<long long>(sqlite3_column_int64(s, i));
  }
  return NAN;
}

void bindText(sqlite3_stmt* s, int i, const std::string& t) { bindValue(s, i, t); }

std::string columnList(bool exported_only) {
  std::string s;
  for (const auto& c : columns())
    if (c.exported || !exported_only) s += (s.empty() ? "" : ", ") + c.field.name;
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

// The column names of `schema`.trials ("main", or an attached shard).
std::set<std::string> storedColumns(sqlite3* db, const std::string& path, const std::string& schema) {
  std::set<std::string> names;
  Stmt st(db, path, "PRAGMA " + schema + ".table_info(trials)");
  while (sqlite3_step(st.s) == SQLITE_ROW) names.insert(columnText(st.s, 1));
  return names;
}

// The key of a row whose first columns are kKeyColumns.
TrialKey keyOfRow(sqlite3_stmt* s, const std::string& path) {
  try {
    return {columnText(s, 0), sqlite3_column_int(s, 1), sqlite3_column_int(s, 2), sqlite3_column_int(s, 3),
            engineOf(columnText(s, 4))};
  } catch (const InputError& e) {
    throw InputError(path, e.source() + ": " + e.problem());
  }
}

// What to SELECT from `schema`.trials for columnList(exported_only): a column the store
// predates reads as the value older stores mean.
std::string selectList(sqlite3* db, const std::string& path, const std::string& schema, bool exported_only) {
  const std::set<std::string> have = storedColumns(db, path, schema);
  std::string s;
  for (const auto& c : columns()) {
    if (!c.exported && exported_only) continue;
    s += s.empty() ? "" : ", ";
    const bool predated = !have.count(c.field.name) && c.older_stores;
    s += predated ? std::string(c.older_stores) + " AS " + c.field.name : c.field.name;
  }
  return s;
}

StoreMeta readMeta(sqlite3* db, const std::string& path) {
  StoreMeta m;
  std::string format;
  {
    // Not SQLite, or SQLite without a meta table: one message for every foreign file.
    sqlite3_stmt* probe = nullptr;
    const int prc = sqlite3_prepare_v2(db, "SELECT key, value FROM meta", -1, &probe, nullptr);
    sqlite3_finalize(probe);
    if (prc == SQLITE_NOTADB || prc == SQLITE_ERROR) throw InputError(path, kNotACampaignDb);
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
      if (k == "ranking") m.ranking = v;
    }
    if (rc != SQLITE_DONE) throw InputError(path, errorText(db));
  }
  if (format != kStoreFormat)
    throw InputError(path, kNotACampaignDb);
  return m;
}

// The tables and the meta rows; the caller holds the write transaction.
void createSchema(sqlite3* db, const std::string& path, const StoreMeta& m) {
  std::string sql = "CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);\nCREATE TABLE trials(";
  for (const auto& c : columns()) sql += c.field.name + " " + sqlType(c.field.type) + ", ";
  sql += std::string("UNIQUE(") + kKeyColumns + "));";
  Db::execOn(db, path, sql);
  Stmt st(db, path, "INSERT INTO meta(key, value) VALUES(?, ?)");
  const std::pair<const char*, std::string> rows[] = {
      {"format", kStoreFormat}, {"definition", m.definition}, {"version", m.version}, {"selection", m.selection},
      {"campaign", m.campaign}, {"shard", m.shard},           {"plan", m.plan},
      {"ranking", m.ranking.empty() ? "quality" : m.ranking}};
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
  // Before the definition (which holds the ranking too): the specific reason.
  checkSameRanking(have, want.ranking, path, other);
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

void checkSameRanking(const StoreMeta& have, const std::string& want, const std::string& path,
                      const std::string& other) {
  const auto name = [](const std::string& r) { return r.empty() ? std::string("quality") : r; };
  if (name(have.ranking) != name(want))
    throw InputError(path, "holds trials of campaign '" + have.campaign + "' ranked by " + name(have.ranking) +
                               ", not by " + name(want) + " as " + other +
                               ": a campaign ranked by learned weights is never mixed with one ranked otherwise; "
                               "use another database");
}

StoreMeta makeStoreMeta(const Campaign& c, const std::string& version, int shard_k, int shard_n) {
  StoreMeta m;
  m.definition = c.canonical();
  m.version = version;
  const auto& p = c.selection;
  m.selection = "mu=" + formatShortest(p.criteria.mu) + " pos_error_mm=" + formatShortest(p.criteria.pos_error_mm) +
                " weight=" + formatShortest(p.criteria.weight) + " eta_mm=" + formatShortest(p.criteria.eta_mm) +
                " generation_mu=" + formatShortest(p.grasps.generation_mu) +
                " min_region_mm=" + formatShortest(p.regions.min_region_mm);
  m.campaign = c.name;
  m.ranking = c.ranking();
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
  // A store of an older layout (of the same campaign: its trials are what the value means)
  // gains the columns it predates, so that this run's trials can be stored beside them.
  const auto predated = [&] {
    const std::set<std::string> have = storedColumns(db.get(), path, "main");
    std::vector<const Column*> out;
    for (const auto& c : columns())
      if (!have.count(c.field.name) && c.older_stores) out.push_back(&c);
    return out;
  };
  if (!predated().empty()) {
    db.exec("BEGIN IMMEDIATE");
    for (const Column* c : predated())  // again under the lock: another run may have added them
      db.exec("ALTER TABLE trials ADD COLUMN " + c->field.name + " " + sqlType(c->field.type) + " DEFAULT " +
              c->older_stores);
    db.exec("COMMIT");
  }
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
  Stmt st(db_, path_, std::string("SELECT ") + kKeyColumns + " FROM trials");
  while (sqlite3_step(st.s) == SQLITE_ROW) keys.insert(keyOfRow(st.s, path_));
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
    for (std::size_t i = 0; i < cols.size(); ++i) bindValue(insert_, static_cast<int>(i + 1), cols[i].field.get(r));
    if (sqlite3_step(insert_) != SQLITE_DONE) {
      const std::string msg = errorText(db_);
      sqlite3_reset(insert_);
      // An I/O error may have rolled the transaction back already.
      if (!sqlite3_get_autocommit(db_)) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
      throw std::runtime_error(path_ + ": storing trial " + r.trial.key.label() + ": " + msg);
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
          "SELECT " + selectList(db.get(), db_path, "main", true) + " FROM trials ORDER BY " + kKeyColumns);
  const int n = sqlite3_column_count(st.s);
  std::vector<std::string> cells(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) cells[static_cast<std::size_t>(i)] = sqlite3_column_name(st.s, i);
  io::writeCsvRow(out, cells);
  int rc;
  while ((rc = sqlite3_step(st.s)) == SQLITE_ROW) {
    for (int i = 0; i < n; ++i) {
      std::string& cell = cells[static_cast<std::size_t>(i)];
      switch (sqlite3_column_type(st.s, i)) {
        case SQLITE_NULL: cell.clear(); break;
        case SQLITE_INTEGER: cell = std::to_string(sqlite3_column_int64(st.s, i)); break;
        case SQLITE_FLOAT: cell = formatShortest(sqlite3_column_double(st.s, i)); break;
        default: cell = columnText(st.s, i);
      }
    }
    io::writeCsvRow(out, cells);
  }
  if (rc != SQLITE_DONE) throw InputError(db_path, errorText(db.get()));
}

std::vector<Field<TrialRecord>> exportedFields() {
  std::vector<Field<TrialRecord>> out;
  for (const auto& c : columns())
    if (c.exported) out.push_back(c.field);
  return out;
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
      const std::string shard_rows = "(SELECT " + selectList(db.get(), p, "shard", false) + " FROM shard.trials)";
      {
        Stmt dup(db.get(), p,
                 std::string("SELECT ") + kKeyColumns + " FROM " + shard_rows + " JOIN main.trials USING(" +
                     kKeyColumns + ") LIMIT 1");
        if (sqlite3_step(dup.s) == SQLITE_ROW)
          throw InputError(p, "trial " + keyOfRow(dup.s, p).label() +
                                  " is also in an earlier shard; refusing to merge duplicates");
      }
      db.exec("INSERT INTO main.trials(" + cols + ") SELECT " + cols + " FROM " + shard_rows);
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

StoredTrials readTrials(const std::string& db_path) {
  if (!fileExists(db_path)) throw InputError(db_path, "no such database");
  Db db(db_path, Db::Mode::Read);
  StoredTrials out;
  out.meta = readMeta(db.get(), db_path);
  Stmt st(db.get(), db_path,
          "SELECT " + selectList(db.get(), db_path, "main", false) + " FROM trials ORDER BY " + kKeyColumns);
  const auto& cols = columns();
  int rc;
  while ((rc = sqlite3_step(st.s)) == SQLITE_ROW) {
    TrialRecord r;
    try {
      for (std::size_t i = 0; i < cols.size(); ++i)
        cols[i].field.set(r, columnValue(st.s, static_cast<int>(i), cols[i].field.type));
    } catch (const InputError& e) {
      throw InputError(db_path, e.source() + ": " + e.problem());
    }
    out.trials.push_back(std::move(r));
  }
  if (rc != SQLITE_DONE) throw InputError(db_path, errorText(db.get()));
  return out;
}

std::string storedStatus(const TrialRecord& r) {
  return r.error.empty() ? physics::statusName(r.result.status) : kErrorStatus;
}

std::string integrityCheck(const std::string& db_path) {
  if (!fileExists(db_path)) throw InputError(db_path, "no such database");
  Db db(db_path, Db::Mode::Read);
  Stmt st(db.get(), db_path, "PRAGMA integrity_check");
  return sqlite3_step(st.s) == SQLITE_ROW ? columnText(st.s, 0) : errorText(db.get());
}

}  // namespace gripsim::campaign
