// The SQLite backend of DurableStore: one database file (WAL journal, synchronous=FULL) holding the log, the
// checkpoints and the highest lsn ever assigned. One connection, guarded by a mutex: the committer's Append and
// a reader's ReadLog take turns (ReadLog reads in chunks and calls `visit` without the lock, so a long replay
// does not stall commits).
//
// Damage found at Open (the file truncated, overwritten, not a database, or failing PRAGMA quick_check) does not
// stop the server: every row that can still be read is copied into a fresh database at the same path, the
// damaged file is kept aside as PATH.damaged-<unix_ms> (with its -wal and -shm), and each problem is reported.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/common/mutex.h"
#include "core/common/status.h"
#include "core/store/durable_store.h"

struct sqlite3;
struct sqlite3_stmt;

namespace fleetslam {

struct SqliteStoreOptions {
  std::string path;             // the database file; its directory is created when missing
  uint64_t max_size_bytes = 0;  // 0 = unlimited; else PRAGMA max_page_count, so the store answers
                                // RESOURCE_EXHAUSTED before the disk fills
};

class SqliteStore final : public DurableStore {
 public:
  // Opens (creating when absent) the store at options.path. UNAVAILABLE when the file or its directory cannot be
  // opened for writing, FAILED_PRECONDITION when it was written by a newer schema or is another application's
  // database. Damage is salvaged and reported in `damage` (when given), never a reason to fail.
  static StatusOr<std::unique_ptr<SqliteStore>> Open(const SqliteStoreOptions& options,
                                                     std::vector<StoreCorruption>* damage);
  ~SqliteStore() override;
  SqliteStore(const SqliteStore&) = delete;
  SqliteStore& operator=(const SqliteStore&) = delete;

  Status Append(std::vector<LogRecord>* records) override FLEETSLAM_EXCLUDES(mu_);
  Status ReadLog(uint64_t after_lsn, const std::function<Status(const LogRecord&)>& visit,
                 std::vector<StoreCorruption>* corruption = nullptr) const override FLEETSLAM_EXCLUDES(mu_);
  Status WriteCheckpoint(const StoreCheckpoint& checkpoint) override FLEETSLAM_EXCLUDES(mu_);
  Status ReadCheckpoints(const std::function<Status(const StoreCheckpoint&)>& visit,
                         std::vector<StoreCorruption>* corruption = nullptr) const override FLEETSLAM_EXCLUDES(mu_);
  StatusOr<StoreStats> Stats() const override FLEETSLAM_EXCLUDES(mu_);
  std::string Describe() const override { return "sqlite:" + options_.path; }

 private:
  // The connection's prepared statements, made once at Open.
  struct Statements {
    sqlite3_stmt* insert_log = nullptr;
    sqlite3_stmt* set_last_lsn = nullptr;
    sqlite3_stmt* read_log = nullptr;
    sqlite3_stmt* put_checkpoint = nullptr;
    sqlite3_stmt* truncate_log = nullptr;
    sqlite3_stmt* truncate_chunk = nullptr;
    sqlite3_stmt* read_checkpoint = nullptr;
    sqlite3_stmt* log_stats = nullptr;
    sqlite3_stmt* checkpoint_stats = nullptr;
    sqlite3_stmt* begin = nullptr;
    sqlite3_stmt* commit = nullptr;
    sqlite3_stmt* rollback = nullptr;
  };

  SqliteStore(SqliteStoreOptions options, sqlite3* db, uint64_t last_lsn);

  Status Prepare() FLEETSLAM_EXCLUDES(mu_);
  // Deletes the records a checkpoint absorbed whose deletion a crash cut short (WriteCheckpoint deletes
  // them in small steps after the checkpoint is stored), when there are any and the store can be written.
  void FinishInterruptedTruncations() FLEETSLAM_EXCLUDES(mu_);
  // The status for SQLite result `rc` of `what`, naming the file.
  Status Error(int rc, const std::string& what) const FLEETSLAM_REQUIRES(mu_);
  // Runs one of the transaction statements.
  Status Exec(sqlite3_stmt* statement, const char* what) FLEETSLAM_REQUIRES(mu_);
  // Rolls back the open transaction, if SQLite has not already.
  void RollbackIfOpen() FLEETSLAM_REQUIRES(mu_);
  // One transaction writing the checkpoint (after deleting every record it absorbs when `truncate_first`):
  // SQLITE_DONE, or the failing step's result code (rolled back).
  int PutCheckpoint(const StoreCheckpoint& checkpoint, bool truncate_first) FLEETSLAM_REQUIRES(mu_);

  const SqliteStoreOptions options_;
  mutable Mutex mu_;
  sqlite3* const db_ FLEETSLAM_PT_GUARDED_BY(mu_);
  Statements statements_ FLEETSLAM_GUARDED_BY(mu_);
  uint64_t last_lsn_ FLEETSLAM_GUARDED_BY(mu_);
  // The log's records and payload bytes, counted by the first Stats and kept up by Append, so that polling
  // Stats does not scan the log; a checkpoint's deletions drop it (the next Stats counts once).
  mutable std::optional<std::pair<uint64_t, uint64_t>> log_counts_ FLEETSLAM_GUARDED_BY(mu_);
};

}  // namespace fleetslam
