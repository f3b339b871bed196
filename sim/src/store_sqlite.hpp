// Private to sim/src: the SQLite side shared by the campaign store and the report, which
// read the same databases: the format tag, and connections whose errors are located.
#pragma once

#include <sqlite3.h>

#include <cstring>
#include <string>

#include "gripsim/error.hpp"

namespace gripsim::sim {

// Written into the meta table of every campaign database; readers check it.
inline constexpr const char* kStoreFormat = "gripsim-campaign-db 1";

// SQLite's message, with the system's reason when a file operation failed ("disk I/O error"
// alone does not tell a full disk from a missing folder).
inline std::string errorText(sqlite3* db) {
  std::string msg = sqlite3_errmsg(db);
  const int code = sqlite3_errcode(db), err = sqlite3_system_errno(db);
  if ((code == SQLITE_IOERR || code == SQLITE_FULL || code == SQLITE_CANTOPEN) && err != 0)
    msg += std::string(" (") + std::strerror(err) + ")";
  return msg;
}

// An open database with errors turned into InputError(path, ...).
class Db {
public:
  enum class Mode {
    Create,  // read-write, created if missing
    // Existing database, opened read-write when the file allows it (SQLite falls back to
    // read-only otherwise): after a writer was killed, only a connection that can write
    // may recover the WAL it left, and a read-only one fails with "attempt to write a
    // readonly database" (SQLITE_READONLY_RECOVERY, measured in tests/test_store_faults).
    // Reading never changes the trials; SQLite may checkpoint the WAL on close.
    Read,
  };
  Db(const std::string& path, Mode mode) : path_(path) {
    const int flags = mode == Mode::Create ? SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE : SQLITE_OPEN_READWRITE;
    if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
      const std::string msg = db_ ? errorText(db_) : "out of memory";
      sqlite3_close(db_);
      db_ = nullptr;
      throw InputError(path, "cannot open the database: " + msg);
    }
    sqlite3_busy_timeout(db_, 10000);
  }
  ~Db() {
    if (db_) sqlite3_close(db_);
  }
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;
  sqlite3* release() {
    sqlite3* d = db_;
    db_ = nullptr;
    return d;
  }
  sqlite3* get() const { return db_; }
  void exec(const std::string& sql) const { execOn(db_, path_, sql); }
  static void execOn(sqlite3* db, const std::string& path, const std::string& sql) {
    if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) throw InputError(path, errorText(db));
  }

private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

inline std::string columnText(sqlite3_stmt* s, int i) {
  const unsigned char* t = sqlite3_column_text(s, i);
  return t ? reinterpret_cast<const char*>(t) : "";
}

}  // namespace gripsim::sim
