#include "core/store/sqlite_store.h"

#include <sqlite3.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <system_error>
#include <utility>

namespace fleetslam {
namespace {

namespace fs = std::filesystem;

// PRAGMA user_version of the schema below. A file with a higher one was written by a newer fleetslam.
constexpr int kSchemaVersion = 1;
constexpr int kBusyTimeoutMs = 5000;
// ReadLog hands records to `visit` in chunks read under the lock; bounded in rows and bytes.
constexpr int kReadChunkRows = 256;
// A checkpoint deletes the records it absorbed this many per transaction, so commits are never held up for
// long (one transaction deleting 20,000 records held the store for about 100 ms).
constexpr int kTruncateChunkRows = 256;
constexpr std::size_t kReadChunkBytes = std::size_t{16} << 20;

constexpr const char* kSchema =
    "CREATE TABLE log(lsn INTEGER PRIMARY KEY, kind INTEGER NOT NULL, map_id TEXT NOT NULL,"
    "                 vehicle_id TEXT NOT NULL, seq INTEGER NOT NULL, payload BLOB NOT NULL, crc INTEGER NOT NULL);"
    "CREATE INDEX log_by_map ON log(map_id, lsn);"
    "CREATE TABLE checkpoints(map_id TEXT PRIMARY KEY, lsn INTEGER NOT NULL, created_unix_ms INTEGER NOT NULL,"
    "                         payload BLOB NOT NULL, crc INTEGER NOT NULL);"
    // last_lsn lives here rather than in AUTOINCREMENT's sqlite_sequence: Append knows the lsn before it
    // inserts, and a salvage can carry it over explicitly.
    "CREATE TABLE meta(key TEXT PRIMARY KEY, value INTEGER NOT NULL);"
    "INSERT INTO meta(key, value) VALUES('last_lsn', 0);";

constexpr const char* kLogColumns = "lsn, kind, map_id, vehicle_id, seq, payload, crc";
constexpr const char* kCheckpointColumns = "map_id, lsn, created_unix_ms, payload, crc";

int64_t UnixMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// CRC-32 (zlib) of a record's fields. Strings are length-prefixed so that moving bytes from one field to the
// next changes the CRC.
uint32_t CrcBytes(uint32_t crc, const char* data, std::size_t size) {
  while (size > 0) {
    const uInt n = static_cast<uInt>(std::min<std::size_t>(size, std::size_t{1} << 30));
    crc = static_cast<uint32_t>(crc32(crc, reinterpret_cast<const Bytef*>(data), n));
    data += n;
    size -= n;
  }
  return crc;
}

uint32_t CrcU64(uint32_t crc, uint64_t value) {
  char bytes[8];
  for (int i = 0; i < 8; ++i) bytes[i] = static_cast<char>((value >> (8 * i)) & 0xff);
  return CrcBytes(crc, bytes, sizeof bytes);
}

uint32_t CrcString(uint32_t crc, const std::string& s) { return CrcBytes(CrcU64(crc, s.size()), s.data(), s.size()); }

uint32_t RecordCrc(const LogRecord& r) {
  uint32_t crc = CrcU64(0, static_cast<uint64_t>(r.kind));
  crc = CrcString(crc, r.map_id);
  crc = CrcString(crc, r.vehicle_id);
  crc = CrcU64(crc, r.seq);
  return CrcString(crc, r.payload);
}

uint32_t CheckpointCrc(const StoreCheckpoint& c) {
  uint32_t crc = CrcString(0, c.map_id);
  crc = CrcU64(crc, c.lsn);
  crc = CrcU64(crc, static_cast<uint64_t>(c.created_unix_ms));
  return CrcString(crc, c.payload);
}

std::string Hex(uint32_t value) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08x", value);
  return text;
}

// The status for SQLite result `rc` of `what` on the store at `path`; `db` (may be null) for the message.
Status SqliteError(int rc, sqlite3* db, const std::string& path, uint64_t max_size_bytes, const std::string& what) {
  std::string detail = db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  const int system_errno = db != nullptr ? sqlite3_system_errno(db) : 0;
  if (system_errno != 0) detail += std::string(" (") + std::strerror(system_errno) + ")";
  const std::string store = "store sqlite:" + path;
  switch (rc & 0xff) {
    case SQLITE_FULL: {
      const std::string limit = max_size_bytes > 0 && system_errno != ENOSPC
                                    ? "limit " + std::to_string(max_size_bytes) + " bytes"
                                    : "disk full";
      return ResourceExhausted(store + " is full (" + limit + "): " + what + ": " + detail);
    }
    case SQLITE_READONLY:
      return Unavailable(store + " is read-only: " + what + ": " + detail);
    case SQLITE_CANTOPEN:
    case SQLITE_IOERR:
    case SQLITE_PERM:
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      return Unavailable(store + ": " + what + ": " + detail);
    case SQLITE_TOOBIG:
      return InvalidArgument(store + ": " + what + ": " + detail);
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB:
      return DataLoss(store + " is damaged: " + what + ": " + detail);
    default:
      return Internal(store + ": " + what + ": " + detail);
  }
}

struct CloseDb {
  void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
};
using DbHandle = std::unique_ptr<sqlite3, CloseDb>;
struct FinalizeStatement {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using StatementHandle = std::unique_ptr<sqlite3_stmt, FinalizeStatement>;

// One connection and what is needed to name it in errors, for Open's and the salvage's own statements.
class Connection {
 public:
  Connection(DbHandle db, std::string path, uint64_t max_size_bytes)
      : db_(std::move(db)), path_(std::move(path)), max_size_bytes_(max_size_bytes) {}

  static StatusOr<Connection> Open(const std::string& path, int flags, uint64_t max_size_bytes) {
    sqlite3* raw = nullptr;
    const int rc = sqlite3_open_v2(path.c_str(), &raw, flags | SQLITE_OPEN_NOMUTEX, nullptr);
    DbHandle db(raw);
    if (rc != SQLITE_OK) return SqliteError(rc, raw, path, max_size_bytes, "open");
    sqlite3_extended_result_codes(raw, 1);
    sqlite3_busy_timeout(raw, kBusyTimeoutMs);
    return Connection(std::move(db), path, max_size_bytes);
  }

  sqlite3* get() const { return db_.get(); }
  DbHandle Release() { return std::move(db_); }
  Status Error(int rc, const std::string& what) const {
    return SqliteError(rc, db_.get(), path_, max_size_bytes_, what);
  }

  Status Exec(const std::string& sql) const {
    const int rc = sqlite3_exec(db_.get(), sql.c_str(), nullptr, nullptr, nullptr);
    return rc == SQLITE_OK ? Status::Ok() : Error(rc, sql);
  }
  StatusOr<StatementHandle> Prepare(const std::string& sql) const {
    sqlite3_stmt* raw = nullptr;
    const int rc = sqlite3_prepare_v2(db_.get(), sql.c_str(), -1, &raw, nullptr);
    if (rc != SQLITE_OK) return Error(rc, "prepare " + sql);
    return StatementHandle(raw);
  }
  // The first column of the first row of `sql` (0 when there is no row).
  StatusOr<int64_t> QueryInt(const std::string& sql) const {
    FLEETSLAM_ASSIGN_OR_RETURN(StatementHandle s, Prepare(sql));
    const int rc = sqlite3_step(s.get());
    if (rc == SQLITE_ROW) return static_cast<int64_t>(sqlite3_column_int64(s.get(), 0));
    if (rc == SQLITE_DONE) return int64_t{0};
    return Error(rc, sql);
  }
  // Every row's first column as text.
  StatusOr<std::vector<std::string>> QueryTexts(const std::string& sql) const {
    FLEETSLAM_ASSIGN_OR_RETURN(StatementHandle s, Prepare(sql));
    std::vector<std::string> rows;
    for (;;) {
      const int rc = sqlite3_step(s.get());
      if (rc == SQLITE_DONE) return rows;
      if (rc != SQLITE_ROW) return Error(rc, sql);
      const unsigned char* text = sqlite3_column_text(s.get(), 0);
      rows.emplace_back(text != nullptr ? reinterpret_cast<const char*>(text) : "");
    }
  }

 private:
  DbHandle db_;
  std::string path_;
  uint64_t max_size_bytes_;
};

std::string ColumnString(sqlite3_stmt* s, int column) {
  const void* data = sqlite3_column_blob(s, column);
  const int size = sqlite3_column_bytes(s, column);
  if (data == nullptr || size <= 0) return {};
  return std::string(static_cast<const char*>(data), static_cast<std::size_t>(size));
}

uint64_t ColumnU64(sqlite3_stmt* s, int column) { return static_cast<uint64_t>(sqlite3_column_int64(s, column)); }

// A log row as stored: the record and the CRC written with it.
struct StoredRecord {
  LogRecord record;
  uint32_t crc = 0;
  int64_t kind = 0;  // as stored, possibly not a LogRecordKind
};

// Reads a row of kLogColumns.
StoredRecord ReadRecord(sqlite3_stmt* s) {
  StoredRecord row;
  row.record.lsn = ColumnU64(s, 0);
  row.kind = sqlite3_column_int64(s, 1);
  row.record.kind = static_cast<LogRecordKind>(static_cast<uint8_t>(row.kind));
  row.record.map_id = ColumnString(s, 2);
  row.record.vehicle_id = ColumnString(s, 3);
  row.record.seq = ColumnU64(s, 4);
  row.record.payload = ColumnString(s, 5);
  row.crc = static_cast<uint32_t>(sqlite3_column_int64(s, 6));
  return row;
}

struct StoredCheckpoint {
  StoreCheckpoint checkpoint;
  uint32_t crc = 0;
};

// Reads a row of kCheckpointColumns.
StoredCheckpoint ReadCheckpointRow(sqlite3_stmt* s) {
  StoredCheckpoint row;
  row.checkpoint.map_id = ColumnString(s, 0);
  row.checkpoint.lsn = ColumnU64(s, 1);
  row.checkpoint.created_unix_ms = sqlite3_column_int64(s, 2);
  row.checkpoint.payload = ColumnString(s, 3);
  row.crc = static_cast<uint32_t>(sqlite3_column_int64(s, 4));
  return row;
}

// Empty when the row is sound, else why not.
std::string RecordProblem(const StoredRecord& row) {
  const uint32_t computed = RecordCrc(row.record);
  if (computed != row.crc) return "CRC mismatch (stored " + Hex(row.crc) + ", computed " + Hex(computed) + ")";
  if (row.kind < static_cast<int>(LogRecordKind::kRegistration) || row.kind > static_cast<int>(LogRecordKind::kMapEvent)) {
    return "unknown record kind " + std::to_string(row.kind);
  }
  return {};
}

// Binds `s` as text or blob parameter `index` (SQLITE_STATIC: the statement is reset before `s` goes away).
void BindText(sqlite3_stmt* statement, int index, const std::string& s) {
  sqlite3_bind_text(statement, index, s.data(), static_cast<int>(s.size()), SQLITE_STATIC);
}
void BindBlob(sqlite3_stmt* statement, int index, const std::string& s) {
  sqlite3_bind_blob(statement, index, s.data(), static_cast<int>(s.size()), SQLITE_STATIC);
}
void BindU64(sqlite3_stmt* statement, int index, uint64_t value) {
  sqlite3_bind_int64(statement, index, static_cast<sqlite3_int64>(value));
}

// Steps a statement that returns no rows and resets it.
int StepOnce(sqlite3_stmt* statement) {
  const int rc = sqlite3_step(statement);
  sqlite3_reset(statement);
  return rc;
}

// PRAGMA max_page_count is the connection's, not the file's: applied at every open.
Status ApplySizeLimit(const Connection& c, uint64_t max_size_bytes) {
  if (max_size_bytes == 0) return Status::Ok();
  FLEETSLAM_ASSIGN_OR_RETURN(const int64_t page_size, c.QueryInt("PRAGMA page_size"));
  const uint64_t pages = std::max<uint64_t>(1, max_size_bytes / static_cast<uint64_t>(page_size));
  return c.Exec("PRAGMA max_page_count = " + std::to_string(pages));
}

// Sets up a connection to a store file: checks the schema version, switches to WAL and synchronous=FULL,
// runs PRAGMA quick_check, creates the schema in a new file, applies the size limit and reads last_lsn.
// DATA_LOSS when the file is damaged (the caller salvages it).
StatusOr<uint64_t> Configure(const Connection& c, const SqliteStoreOptions& options) {
  FLEETSLAM_ASSIGN_OR_RETURN(const int64_t version, c.QueryInt("PRAGMA user_version"));
  if (version > kSchemaVersion) {
    return FailedPrecondition("store sqlite:" + options.path + " has schema version " + std::to_string(version) +
                              ", newer than this build's " + std::to_string(kSchemaVersion) +
                              " (written by a newer fleetslam?)");
  }
  FLEETSLAM_ASSIGN_OR_RETURN(const std::vector<std::string> mode, c.QueryTexts("PRAGMA journal_mode=WAL"));
  if (mode.empty() || mode[0] != "wal") {
    return Unavailable("store sqlite:" + options.path + ": cannot use a WAL journal (journal_mode is " +
                       (mode.empty() ? std::string("unknown") : mode[0]) + ")");
  }
  FLEETSLAM_RETURN_IF_ERROR(c.Exec("PRAGMA synchronous=FULL"));
  FLEETSLAM_ASSIGN_OR_RETURN(const std::vector<std::string> check, c.QueryTexts("PRAGMA quick_check(20)"));
  if (check.empty() || check[0] != "ok") {
    std::string problems;
    for (const std::string& line : check) problems += (problems.empty() ? "" : "; ") + line;
    return DataLoss("store sqlite:" + options.path + " is damaged: PRAGMA quick_check: " + problems);
  }
  const std::string own_tables = "('log', 'checkpoints', 'meta')";
  if (version == 0) {
    FLEETSLAM_ASSIGN_OR_RETURN(
        const std::vector<std::string> foreign,
        c.QueryTexts("SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT IN " + own_tables));
    if (!foreign.empty()) {
      return FailedPrecondition("store sqlite:" + options.path + " is not a fleetslam store (it has table " +
                                foreign[0] + ")");
    }
    FLEETSLAM_RETURN_IF_ERROR(c.Exec(std::string("BEGIN IMMEDIATE;") + kSchema + "PRAGMA user_version = " +
                                     std::to_string(kSchemaVersion) + "; COMMIT;"));
  } else {
    FLEETSLAM_ASSIGN_OR_RETURN(
        const int64_t tables,
        c.QueryInt("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name IN " + own_tables));
    if (tables != 3) {
      return DataLoss("store sqlite:" + options.path + " is damaged: schema version " + std::to_string(version) +
                      " but " + std::to_string(tables) + " of its 3 tables");
    }
  }
  FLEETSLAM_RETURN_IF_ERROR(ApplySizeLimit(c, options.max_size_bytes));
  FLEETSLAM_ASSIGN_OR_RETURN(const int64_t last_lsn, c.QueryInt("SELECT value FROM meta WHERE key = 'last_lsn'"));
  return static_cast<uint64_t>(last_lsn);
}

// What a salvage could read from a damaged file.
struct Salvaged {
  std::vector<StoredRecord> log;
  std::vector<StoredCheckpoint> checkpoints;
  uint64_t last_lsn = 0;  // the highest lsn seen anywhere (meta, log, checkpoints)
};

std::string KeyText(uint64_t key) { return std::to_string(key); }
std::string KeyText(const std::string& key) { return "'" + key + "'"; }

// Reads `table`'s rows in key order, row by row. At the first unreadable row it reads again from the far end
// backwards, so that rows behind one damaged page survive; what lies between is reported as lost. Keys must
// increase (and exceed the empty key): a damaged page can yield rows of zeros before SQLite notices.
template <typename Row, typename ReadRow, typename KeyOf>
void SalvageTable(const Connection& c, const std::string& path, const std::string& table, const std::string& columns,
                  const std::string& key, ReadRow read, KeyOf key_of, std::vector<Row>* rows,
                  std::vector<StoreCorruption>* damage) {
  using Key = decltype(key_of(std::declval<const Row&>()));
  StatusOr<StatementHandle> forward = c.Prepare("SELECT " + columns + " FROM " + table + " ORDER BY " + key);
  if (!forward.ok()) {
    damage->push_back({0, "", "table " + table + " of " + path + " unreadable: " + forward.status().message()});
    return;
  }
  int rc;
  std::string failure;
  while ((rc = sqlite3_step(forward->get())) == SQLITE_ROW) {
    Row row = read(forward->get());
    if (!((rows->empty() ? Key{} : key_of(rows->back())) < key_of(row))) {
      failure = "a row out of key order (" + key + " " + KeyText(key_of(row)) + ")";
      break;
    }
    rows->push_back(std::move(row));
  }
  if (rc == SQLITE_DONE) return;
  if (failure.empty()) failure = c.Error(rc, "read " + table).message();
  std::vector<Row> tail;  // backwards, from the last row
  StatusOr<StatementHandle> backward =
      c.Prepare("SELECT " + columns + " FROM " + table + " ORDER BY " + key + " DESC");
  if (backward.ok()) {
    while (sqlite3_step(backward->get()) == SQLITE_ROW) {
      Row row = read(backward->get());
      const bool after_head = (rows->empty() ? Key{} : key_of(rows->back())) < key_of(row);
      const bool before_tail = tail.empty() || key_of(row) < key_of(tail.back());
      if (!after_head || !before_tail) break;
      tail.push_back(std::move(row));
    }
  }
  const std::string after = rows->empty() ? " from its start" : " after " + key + " " + KeyText(key_of(rows->back()));
  const std::string until = tail.empty() ? " to its end" : " until " + key + " " + KeyText(key_of(tail.back()));
  damage->push_back({0, "", "table " + table + " of " + path + " unreadable" + after + until +
                                " (rows there are lost): " + failure});
  rows->insert(rows->end(), std::make_move_iterator(tail.rbegin()), std::make_move_iterator(tail.rend()));
}

Salvaged ReadDamaged(const std::string& path, std::vector<StoreCorruption>* damage) {
  Salvaged out;
  StatusOr<Connection> c = Connection::Open(path, SQLITE_OPEN_READONLY, 0);
  if (!c.ok()) {
    damage->push_back({0, "", "cannot open " + path + " to salvage it: " + c.status().message()});
    return out;
  }
  // A truncated file is smaller than its header says; writable_schema makes SQLite read what is there instead
  // of refusing the whole file (the connection is read-only, so nothing is written).
  (void)c->Exec("PRAGMA writable_schema = ON");
  SalvageTable(*c, path, "log", kLogColumns, "lsn", &ReadRecord,
               [](const StoredRecord& r) { return r.record.lsn; }, &out.log, damage);
  SalvageTable(*c, path, "checkpoints", kCheckpointColumns, "map_id", &ReadCheckpointRow,
               [](const StoredCheckpoint& r) { return r.checkpoint.map_id; }, &out.checkpoints, damage);
  StatusOr<int64_t> meta = c->QueryInt("SELECT value FROM meta WHERE key = 'last_lsn'");
  if (meta.ok()) out.last_lsn = static_cast<uint64_t>(*meta);
  for (const StoredRecord& r : out.log) out.last_lsn = std::max(out.last_lsn, r.record.lsn);
  for (const StoredCheckpoint& r : out.checkpoints) out.last_lsn = std::max(out.last_lsn, r.checkpoint.lsn);
  return out;
}

// Moves the file and its -wal / -shm to `aside`.
Status MoveAside(const std::string& path, const std::string& aside) {
  for (const char* suffix : {"", "-wal", "-shm"}) {
    std::error_code ec;
    if (!fs::exists(path + suffix, ec)) continue;
    fs::rename(path + suffix, aside + suffix, ec);
    if (ec) {
      return Unavailable("store sqlite:" + path + " is damaged and cannot be moved aside to " + aside + suffix +
                         ": " + ec.message());
    }
  }
  return Status::Ok();
}

Status WriteSalvaged(const Connection& c, const Salvaged& salvaged) {
  FLEETSLAM_RETURN_IF_ERROR(c.Exec("BEGIN IMMEDIATE"));
  FLEETSLAM_ASSIGN_OR_RETURN(StatementHandle log, c.Prepare(std::string("INSERT INTO log(") + kLogColumns +
                                                                ") VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7)"));
  for (const StoredRecord& row : salvaged.log) {
    const LogRecord& r = row.record;
    BindU64(log.get(), 1, r.lsn);
    sqlite3_bind_int64(log.get(), 2, row.kind);  // as found: a bad kind stays reported by ReadLog
    BindText(log.get(), 3, r.map_id);
    BindText(log.get(), 4, r.vehicle_id);
    BindU64(log.get(), 5, r.seq);
    BindBlob(log.get(), 6, r.payload);
    sqlite3_bind_int64(log.get(), 7, row.crc);
    const int rc = StepOnce(log.get());
    if (rc != SQLITE_DONE) return c.Error(rc, "write salvaged log record " + std::to_string(r.lsn));
  }
  FLEETSLAM_ASSIGN_OR_RETURN(StatementHandle checkpoint, c.Prepare(std::string("INSERT INTO checkpoints(") +
                                                                       kCheckpointColumns +
                                                                       ") VALUES(?1, ?2, ?3, ?4, ?5)"));
  for (const StoredCheckpoint& row : salvaged.checkpoints) {
    const StoreCheckpoint& cp = row.checkpoint;
    BindText(checkpoint.get(), 1, cp.map_id);
    BindU64(checkpoint.get(), 2, cp.lsn);
    sqlite3_bind_int64(checkpoint.get(), 3, cp.created_unix_ms);
    BindBlob(checkpoint.get(), 4, cp.payload);
    sqlite3_bind_int64(checkpoint.get(), 5, row.crc);
    const int rc = StepOnce(checkpoint.get());
    if (rc != SQLITE_DONE) return c.Error(rc, "write salvaged checkpoint of map " + cp.map_id);
  }
  FLEETSLAM_RETURN_IF_ERROR(
      c.Exec("UPDATE meta SET value = " + std::to_string(salvaged.last_lsn) + " WHERE key = 'last_lsn'"));
  return c.Exec("COMMIT");
}

constexpr int kOpenFlags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;

// The damaged store at options.path (its connection closed) moved aside and its readable rows copied into a
// fresh database at the same path; `why` is what Open found. Returns the fresh connection and last_lsn.
StatusOr<std::pair<Connection, uint64_t>> Salvage(const SqliteStoreOptions& options, const Status& why,
                                                  std::vector<StoreCorruption>* damage) {
  std::string aside = options.path + ".damaged-" + std::to_string(UnixMs());
  for (int n = 2; fs::exists(aside) || fs::exists(aside + "-wal"); ++n) {
    aside = options.path + ".damaged-" + std::to_string(UnixMs()) + "-" + std::to_string(n);
  }
  FLEETSLAM_RETURN_IF_ERROR(MoveAside(options.path, aside));
  std::vector<StoreCorruption> problems;
  const Salvaged salvaged = ReadDamaged(aside, &problems);
  // Without the size limit: the rows fitted before, and failing here would leave a fresh store that the next
  // Open would take for the real one.
  SqliteStoreOptions unlimited = options;
  unlimited.max_size_bytes = 0;
  StatusOr<Connection> c = Connection::Open(options.path, kOpenFlags, options.max_size_bytes);
  Status written = c.ok() ? Configure(*c, unlimited).status() : c.status();
  if (written.ok()) written = WriteSalvaged(*c, salvaged);
  if (written.ok()) written = ApplySizeLimit(*c, options.max_size_bytes);
  if (!written.ok()) {
    // Back as it was, so that the next Open salvages again rather than start from a partial copy.
    if (c.ok()) c->Release();
    for (const char* suffix : {"", "-wal", "-shm"}) {
      std::error_code ec;
      fs::remove(options.path + suffix, ec);
    }
    (void)MoveAside(aside, options.path);
    return written.WithContext("salvaging " + options.path + " (kept as found)");
  }
  if (damage != nullptr) {
    damage->push_back({0, "", why.message() + "; moved aside to " + aside + " and salvaged " +
                                  std::to_string(salvaged.log.size()) + " log records and " +
                                  std::to_string(salvaged.checkpoints.size()) +
                                  " checkpoints into a fresh database (last lsn " +
                                  std::to_string(salvaged.last_lsn) + ")"});
    damage->insert(damage->end(), problems.begin(), problems.end());
  }
  return std::make_pair(std::move(*c), salvaged.last_lsn);
}

uint64_t FileSize(const std::string& path) {
  std::error_code ec;
  const uintmax_t size = fs::file_size(path, ec);
  return ec ? 0 : static_cast<uint64_t>(size);
}

}  // namespace

StatusOr<std::unique_ptr<SqliteStore>> SqliteStore::Open(const SqliteStoreOptions& options,
                                                         std::vector<StoreCorruption>* damage) {
  if (options.path.empty()) return InvalidArgument("sqlite store: path is empty");
  const fs::path dir = fs::path(options.path).parent_path();
  if (!dir.empty()) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) {
      return Unavailable("store sqlite:" + options.path + ": cannot create directory " + dir.string() + ": " +
                         ec.message());
    }
  }
  FLEETSLAM_ASSIGN_OR_RETURN(Connection c, Connection::Open(options.path, kOpenFlags, options.max_size_bytes));
  StatusOr<uint64_t> last_lsn = Configure(c, options);
  if (!last_lsn.ok() && last_lsn.status().code() == StatusCode::kDataLoss) {
    // Closing must not checkpoint the WAL into the damaged file: it goes aside as it was found.
    sqlite3_db_config(c.get(), SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 1, nullptr);
    c.Release();
    FLEETSLAM_ASSIGN_OR_RETURN(auto salvaged, Salvage(options, last_lsn.status(), damage));
    c = std::move(salvaged.first);
    last_lsn = salvaged.second;
  }
  if (!last_lsn.ok()) return last_lsn.status();
  std::unique_ptr<SqliteStore> store(new SqliteStore(options, c.Release().release(), *last_lsn));
  FLEETSLAM_RETURN_IF_ERROR(store->Prepare());
  store->FinishInterruptedTruncations();
  return store;
}

SqliteStore::SqliteStore(SqliteStoreOptions options, sqlite3* db, uint64_t last_lsn)
    : options_(std::move(options)), db_(db), last_lsn_(last_lsn) {}

SqliteStore::~SqliteStore() {
  MutexLock lock(&mu_);
  for (sqlite3_stmt* s : {statements_.insert_log, statements_.set_last_lsn, statements_.read_log,
                          statements_.put_checkpoint, statements_.truncate_log, statements_.truncate_chunk,
                          statements_.read_checkpoint,
                          statements_.log_stats, statements_.checkpoint_stats, statements_.begin,
                          statements_.commit, statements_.rollback}) {
    sqlite3_finalize(s);
  }
  sqlite3_close_v2(db_);
}

void SqliteStore::FinishInterruptedTruncations() {
  static constexpr char kAbsorbed[] =
      " FROM log WHERE EXISTS (SELECT 1 FROM checkpoints c WHERE c.map_id = log.map_id AND c.lsn >= log.lsn)";
  MutexLock lock(&mu_);
  bool any = false;
  sqlite3_exec(
      db_, (std::string("SELECT 1") + kAbsorbed + " LIMIT 1").c_str(),
      [](void* found, int, char**, char**) {
        *static_cast<bool*>(found) = true;
        return 0;
      },
      &any, nullptr);
  // Nothing appends yet, so one transaction holds up no one. On a store that cannot be written (read-only)
  // they stay: ReadLog skips them either way.
  if (any) sqlite3_exec(db_, (std::string("DELETE") + kAbsorbed).c_str(), nullptr, nullptr, nullptr);
}

Status SqliteStore::Prepare() {
  MutexLock lock(&mu_);
  const std::pair<sqlite3_stmt**, std::string> statements[] = {
      {&statements_.insert_log, std::string("INSERT INTO log(") + kLogColumns + ") VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7)"},
      {&statements_.set_last_lsn, "UPDATE meta SET value = ?1 WHERE key = 'last_lsn'"},
      // Records a checkpoint absorbed but whose deletion a crash interrupted are not log any more.
      {&statements_.read_log,
       std::string("SELECT ") + kLogColumns +
           " FROM log WHERE lsn > ?1 AND NOT EXISTS (SELECT 1 FROM checkpoints c WHERE c.map_id = log.map_id AND "
           "c.lsn >= log.lsn) ORDER BY lsn LIMIT " + std::to_string(kReadChunkRows)},
      {&statements_.put_checkpoint,
       std::string("INSERT OR REPLACE INTO checkpoints(") + kCheckpointColumns + ") VALUES(?1, ?2, ?3, ?4, ?5)"},
      {&statements_.truncate_log, "DELETE FROM log WHERE map_id = ?1 AND lsn <= ?2"},
      {&statements_.truncate_chunk,
       "DELETE FROM log WHERE lsn IN (SELECT lsn FROM log WHERE map_id = ?1 AND lsn <= ?2 ORDER BY lsn LIMIT " +
           std::to_string(kTruncateChunkRows) + ")"},
      // One checkpoint per call (they are large): the first with ?1 NULL, then the one after the map ?1.
      {&statements_.read_checkpoint,
       std::string("SELECT ") + kCheckpointColumns +
           " FROM checkpoints WHERE ?1 IS NULL OR map_id > ?1 ORDER BY map_id LIMIT 1"},
      {&statements_.log_stats, "SELECT count(*), coalesce(sum(length(payload)), 0) FROM log"},
      {&statements_.checkpoint_stats, "SELECT count(*), coalesce(sum(length(payload)), 0) FROM checkpoints"},
      {&statements_.begin, "BEGIN IMMEDIATE"},
      {&statements_.commit, "COMMIT"},
      {&statements_.rollback, "ROLLBACK"},
  };
  for (const auto& [slot, sql] : statements) {
    const int rc = sqlite3_prepare_v3(db_, sql.c_str(), -1, SQLITE_PREPARE_PERSISTENT, slot, nullptr);
    if (rc != SQLITE_OK) return Error(rc, "prepare " + sql);
  }
  return Status::Ok();
}

Status SqliteStore::Error(int rc, const std::string& what) const {
  return SqliteError(rc, db_, options_.path, options_.max_size_bytes, what);
}

Status SqliteStore::Exec(sqlite3_stmt* statement, const char* what) {
  const int rc = StepOnce(statement);
  return rc == SQLITE_DONE ? Status::Ok() : Error(rc, what);
}

void SqliteStore::RollbackIfOpen() {
  // SQLite rolls some failures (a full disk, an I/O error) back by itself; ROLLBACK then would fail.
  if (sqlite3_get_autocommit(db_) == 0) StepOnce(statements_.rollback);
}

Status SqliteStore::Append(std::vector<LogRecord>* records) {
  if (records->empty()) return Status::Ok();
  for (const LogRecord& r : *records) {
    if (r.payload.size() > INT_MAX || r.map_id.size() > INT_MAX || r.vehicle_id.size() > INT_MAX) {
      return InvalidArgument("store " + Describe() + ": a record of vehicle " + r.vehicle_id +
                             " is larger than 2 GiB");
    }
  }
  MutexLock lock(&mu_);
  FLEETSLAM_RETURN_IF_ERROR(Exec(statements_.begin, "begin append"));
  uint64_t lsn = last_lsn_;
  sqlite3_stmt* insert = statements_.insert_log;
  for (const LogRecord& r : *records) {
    ++lsn;
    BindU64(insert, 1, lsn);
    sqlite3_bind_int(insert, 2, static_cast<int>(r.kind));
    BindText(insert, 3, r.map_id);
    BindText(insert, 4, r.vehicle_id);
    BindU64(insert, 5, r.seq);
    BindBlob(insert, 6, r.payload);
    sqlite3_bind_int64(insert, 7, RecordCrc(r));
    const int rc = StepOnce(insert);
    if (rc != SQLITE_DONE) {
      const Status failure = Error(rc, "append " + std::to_string(records->size()) + " records");
      RollbackIfOpen();
      return failure;
    }
  }
  BindU64(statements_.set_last_lsn, 1, lsn);
  for (sqlite3_stmt* s : {statements_.set_last_lsn, statements_.commit}) {
    const int rc = StepOnce(s);
    if (rc != SQLITE_DONE) {
      const Status failure = Error(rc, "append " + std::to_string(records->size()) + " records");
      RollbackIfOpen();
      return failure;
    }
  }
  for (LogRecord& r : *records) {
    r.lsn = ++last_lsn_;
    if (log_counts_) {
      ++log_counts_->first;
      log_counts_->second += r.payload.size();
    }
  }
  return Status::Ok();
}

Status SqliteStore::ReadLog(uint64_t after_lsn, const std::function<Status(const LogRecord&)>& visit,
                            std::vector<StoreCorruption>* corruption) const {
  for (;;) {
    std::vector<StoredRecord> chunk;
    {
      MutexLock lock(&mu_);
      sqlite3_stmt* read = statements_.read_log;
      BindU64(read, 1, after_lsn);
      std::size_t bytes = 0;
      int rc = SQLITE_DONE;
      while (bytes < kReadChunkBytes && (rc = sqlite3_step(read)) == SQLITE_ROW) {
        chunk.push_back(ReadRecord(read));
        bytes += chunk.back().record.payload.size();
      }
      const bool failed = bytes < kReadChunkBytes && rc != SQLITE_DONE;
      const Status failure = failed ? Error(rc, "read log after lsn " + std::to_string(after_lsn)) : Status::Ok();
      sqlite3_reset(read);
      FLEETSLAM_RETURN_IF_ERROR(failure);
    }
    if (chunk.empty()) return Status::Ok();
    for (const StoredRecord& row : chunk) {
      const std::string problem = RecordProblem(row);
      if (problem.empty()) {
        FLEETSLAM_RETURN_IF_ERROR(visit(row.record));
      } else if (corruption != nullptr) {
        corruption->push_back({row.record.lsn, row.record.vehicle_id,
                               "log record " + std::to_string(row.record.lsn) + " in " + Describe() + ": " + problem});
      }
    }
    after_lsn = chunk.back().record.lsn;
  }
}

Status SqliteStore::WriteCheckpoint(const StoreCheckpoint& checkpoint) {
  const std::string what = "write checkpoint of map " + checkpoint.map_id;
  {
    MutexLock lock(&mu_);
    if (checkpoint.lsn > last_lsn_) {
      return InvalidArgument("checkpoint of map " + checkpoint.map_id + " at lsn " + std::to_string(checkpoint.lsn) +
                             " is past the store's last lsn " + std::to_string(last_lsn_));
    }
    const int rc = PutCheckpoint(checkpoint, /*truncate_first=*/false);
    if (rc == SQLITE_FULL) {
      // A full store: truncating in the same transaction first frees the pages the checkpoint needs.
      log_counts_.reset();
      const int again = PutCheckpoint(checkpoint, /*truncate_first=*/true);
      return again == SQLITE_DONE ? Status::Ok() : Error(again, what);
    }
    if (rc != SQLITE_DONE) return Error(rc, what);
  }
  // The checkpoint is durable, and ReadLog no longer visits what it absorbed: the records go in small
  // transactions, the lock released between them so the committer's appends interleave.
  for (;;) {
    MutexLock lock(&mu_);
    FLEETSLAM_RETURN_IF_ERROR(Exec(statements_.begin, what.c_str()));
    sqlite3_stmt* chunk = statements_.truncate_chunk;
    BindText(chunk, 1, checkpoint.map_id);
    BindU64(chunk, 2, checkpoint.lsn);
    int rc = StepOnce(chunk);
    const int deleted = rc == SQLITE_DONE ? sqlite3_changes(db_) : 0;
    if (rc == SQLITE_DONE) rc = StepOnce(statements_.commit);
    if (rc != SQLITE_DONE) {
      const Status failure = Error(rc, what + ": truncating its log");
      RollbackIfOpen();
      return failure;
    }
    if (deleted == 0) return Status::Ok();
    log_counts_.reset();  // counted again by the next Stats
  }
}

int SqliteStore::PutCheckpoint(const StoreCheckpoint& checkpoint, bool truncate_first) {
  if (const int rc = StepOnce(statements_.begin); rc != SQLITE_DONE) return rc;
  sqlite3_stmt* truncate = statements_.truncate_log;
  BindText(truncate, 1, checkpoint.map_id);
  BindU64(truncate, 2, checkpoint.lsn);
  sqlite3_stmt* put = statements_.put_checkpoint;
  BindText(put, 1, checkpoint.map_id);
  BindU64(put, 2, checkpoint.lsn);
  sqlite3_bind_int64(put, 3, checkpoint.created_unix_ms);
  BindBlob(put, 4, checkpoint.payload);
  sqlite3_bind_int64(put, 5, CheckpointCrc(checkpoint));
  std::vector<sqlite3_stmt*> steps;
  if (truncate_first) steps.push_back(truncate);
  steps.push_back(put);
  steps.push_back(statements_.commit);
  for (sqlite3_stmt* s : steps) {
    const int rc = StepOnce(s);
    if (rc != SQLITE_DONE) {
      RollbackIfOpen();
      return rc;
    }
  }
  return SQLITE_DONE;
}

Status SqliteStore::ReadCheckpoints(const std::function<Status(const StoreCheckpoint&)>& visit,
                                    std::vector<StoreCorruption>* corruption) const {
  std::string after;
  for (bool first = true;; first = false) {
    StoredCheckpoint row;
    {
      MutexLock lock(&mu_);
      sqlite3_stmt* read = statements_.read_checkpoint;
      if (first) {
        sqlite3_bind_null(read, 1);
      } else {
        BindText(read, 1, after);
      }
      const int rc = sqlite3_step(read);
      if (rc == SQLITE_ROW) row = ReadCheckpointRow(read);
      const Status failure = rc == SQLITE_ROW || rc == SQLITE_DONE ? Status::Ok() : Error(rc, "read checkpoints");
      sqlite3_reset(read);
      FLEETSLAM_RETURN_IF_ERROR(failure);
      if (rc == SQLITE_DONE) return Status::Ok();
    }
    after = row.checkpoint.map_id;
    const uint32_t computed = CheckpointCrc(row.checkpoint);
    if (computed == row.crc) {
      FLEETSLAM_RETURN_IF_ERROR(visit(row.checkpoint));
    } else if (corruption != nullptr) {
      corruption->push_back({row.checkpoint.lsn, "",
                             "checkpoint of map " + row.checkpoint.map_id + " in " + Describe() +
                                 ": CRC mismatch (stored " + Hex(row.crc) + ", computed " + Hex(computed) + ")"});
    }
  }
}

StatusOr<StoreStats> SqliteStore::Stats() const {
  StoreStats stats;
  MutexLock lock(&mu_);
  std::vector<std::pair<sqlite3_stmt*, std::pair<uint64_t*, uint64_t*>>> queries = {
      {statements_.checkpoint_stats, {&stats.checkpoints, &stats.checkpoint_bytes}}};
  if (!log_counts_) queries.push_back({statements_.log_stats, {&stats.log_records, &stats.log_bytes}});
  for (const auto& [query, out] : queries) {
    const int rc = sqlite3_step(query);
    if (rc == SQLITE_ROW) {
      *out.first = ColumnU64(query, 0);
      *out.second = ColumnU64(query, 1);
    }
    const Status failure = rc == SQLITE_ROW ? Status::Ok() : Error(rc, "stats");
    sqlite3_reset(query);
    FLEETSLAM_RETURN_IF_ERROR(failure);
  }
  if (log_counts_) {
    stats.log_records = log_counts_->first;
    stats.log_bytes = log_counts_->second;
  } else {
    log_counts_ = std::make_pair(stats.log_records, stats.log_bytes);
  }
  stats.last_lsn = last_lsn_;
  stats.file_bytes = FileSize(options_.path) + FileSize(options_.path + "-wal");
  return stats;
}

}  // namespace fleetslam
