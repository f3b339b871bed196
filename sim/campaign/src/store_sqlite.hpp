// Private to the campaign store: the format tag, and SQLite connections whose errors are
// located. Other rooms read trials through campaign::readTrials, never through SQLite.
#pragma once

#include <sqlite3.h>

#include <chrono>
#include <cstring>
#include <string>
#include <thread>

#include "gripsim/error.hpp"

namespace gripsim::campaign {

// Written into the meta table of every campaign database; readers check it.
inline constexpr const char* kStoreFormat = "gripsim-campaign-db 1";
// How long a connection waits for another one's lock before it reports "database is locked".
inline constexpr int kBusyTimeoutMs = 10000;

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
    sqlite3_busy_timeout(db_, kBusyTimeoutMs);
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
  // WAL + synchronous=NORMAL: a committed batch survives the process being killed. Switching
  // to WAL fails at once with SQLITE_BUSY, without waiting, while another connection sets up
  // the same new database (measured: two threads creating one store), so it is retried for
  // as long as the busy timeout would wait.
  void useWriteAheadLog() const {
    for (int waited_ms = 0;; waited_ms += 5) {
      const int rc = sqlite3_exec(db_, "PRAGMA journal_mode=WAL", nullptr, nullptr, nullptr);
      if (rc == SQLITE_OK) break;
      if (rc != SQLITE_BUSY || waited_ms >= kBusyTimeoutMs) throw InputError(path_, errorText(db_));
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    exec("PRAGMA synchronous=NORMAL");
  }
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

}  // namespace gripsim::campaign
