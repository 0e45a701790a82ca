#include "core/store/sqlite_store.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/capability.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

#include "core/store/testing/store_contract.h"

namespace fleetslam {
namespace {

namespace fs = std::filesystem;
using testing::DurableStoreContractTest;
using testing::Message;
using testing::ReadAll;

std::unique_ptr<DurableStore> OpenSqliteIn(const std::string& dir) {
  std::vector<StoreCorruption> damage;
  StatusOr<std::unique_ptr<SqliteStore>> store = SqliteStore::Open({dir + "/store.db"}, &damage);
  if (!store.ok()) {
    ADD_FAILURE() << store.status().ToString();
    return nullptr;
  }
  for (const StoreCorruption& d : damage) ADD_FAILURE() << "damage at open: " << d.reason;
  return std::move(store).value();
}

INSTANTIATE_TEST_SUITE_P(Sqlite, DurableStoreContractTest,
                         ::testing::Values(testing::StoreBackend{"sqlite", &OpenSqliteIn}), testing::StoreBackendName);

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The database files (not their -wal and -shm) in `dir` whose name starts with `prefix`.
std::vector<std::string> DatabasesStartingWith(const std::string& dir, const std::string& prefix) {
  std::vector<std::string> found;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    const bool journal = name.size() > 4 && (name.substr(name.size() - 4) == "-wal" || name.substr(name.size() - 4) == "-shm");
    if (name.rfind(prefix, 0) == 0 && !journal) found.push_back(e.path().string());
  }
  return found;
}

// Runs `sql` on the database file with a connection of the test's own, as another program would.
void RawExec(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* error = nullptr;
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error), SQLITE_OK) << (error ? error : "");
  sqlite3_free(error);
  sqlite3_close(db);
}

// Flips one bit in the middle of one row's payload, leaving its CRC as it was.
void FlipPayloadBit(const std::string& path, const std::string& table, const std::string& where) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* read = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, ("SELECT payload FROM " + table + " WHERE " + where).c_str(), -1, &read, nullptr),
            SQLITE_OK);
  ASSERT_EQ(sqlite3_step(read), SQLITE_ROW);
  std::string payload(static_cast<const char*>(sqlite3_column_blob(read, 0)),
                      static_cast<std::size_t>(sqlite3_column_bytes(read, 0)));
  sqlite3_finalize(read);
  ASSERT_FALSE(payload.empty());
  payload[payload.size() / 2] = static_cast<char>(payload[payload.size() / 2] ^ 0x01);
  sqlite3_stmt* write = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, ("UPDATE " + table + " SET payload = ?1 WHERE " + where).c_str(), -1, &write,
                               nullptr),
            SQLITE_OK);
  sqlite3_bind_blob(write, 1, payload.data(), static_cast<int>(payload.size()), SQLITE_STATIC);
  EXPECT_EQ(sqlite3_step(write), SQLITE_DONE);
  sqlite3_finalize(write);
  sqlite3_close(db);
}

// Root ignores file permissions (CAP_DAC_OVERRIDE and friends), and the tests often run as root. For its scope
// this takes those capabilities out of the calling thread's effective set (capset acts on one thread; SQLite
// does its file I/O on the caller's), so that chmod means what it says; the permitted set is left, so they
// are restored at the end. No-op for other users.
class ScopedNoPermissionOverride {
 public:
  ScopedNoPermissionOverride() {
    header_.version = _LINUX_CAPABILITY_VERSION_3;
    header_.pid = 0;
    if (syscall(SYS_capget, &header_, saved_) != 0) return;
    __user_cap_data_struct lowered[2] = {saved_[0], saved_[1]};
    for (int cap : {CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH, CAP_FOWNER}) lowered[0].effective &= ~(1u << cap);
    active_ = syscall(SYS_capset, &header_, lowered) == 0;
  }
  ~ScopedNoPermissionOverride() {
    if (active_) syscall(SYS_capset, &header_, saved_);
  }
  ScopedNoPermissionOverride(const ScopedNoPermissionOverride&) = delete;
  ScopedNoPermissionOverride& operator=(const ScopedNoPermissionOverride&) = delete;

 private:
  __user_cap_header_struct header_{};
  __user_cap_data_struct saved_[2]{};
  bool active_ = false;
};

// Whether this thread can open `path` for writing (access() will not say: for root it consults the permitted
// capabilities, not the effective ones).
bool CanWrite(const std::string& path) {
  const int fd = open(path.c_str(), O_WRONLY);
  if (fd >= 0) close(fd);
  return fd >= 0;
}

bool CanCreateIn(const std::string& dir) {
  const std::string probe = dir + "/probe";
  const int fd = open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) return false;
  close(fd);
  unlink(probe.c_str());
  return true;
}

class SqliteStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::FreshTestDir();
    path_ = dir_ + "/store.db";
  }
  void TearDown() override {
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add);
    fs::remove_all(dir_);
  }

  std::unique_ptr<SqliteStore> OpenOk(uint64_t max_size_bytes = 0, std::vector<StoreCorruption>* damage = nullptr) {
    std::vector<StoreCorruption> ignored;
    StatusOr<std::unique_ptr<SqliteStore>> store =
        SqliteStore::Open({path_, max_size_bytes}, damage != nullptr ? damage : &ignored);
    EXPECT_TRUE(store.ok()) << store.status().ToString();
    return store.ok() ? std::move(store).value() : nullptr;
  }

  // A store at path_ holding `n` messages of map "m" (payload: the seq, padded to `payload_bytes`), closed.
  void WriteClosedStore(int n, std::size_t payload_bytes) {
    std::unique_ptr<SqliteStore> store = OpenOk();
    ASSERT_NE(store, nullptr);
    std::vector<LogRecord> records;
    for (int seq = 1; seq <= n; ++seq) {
      std::string payload = std::to_string(seq);
      payload.resize(std::max(payload.size(), payload_bytes), '.');
      records.push_back(Message("m", "v", static_cast<uint64_t>(seq), payload));
    }
    ASSERT_TRUE(store->Append(&records).ok());
  }

  std::string dir_;
  std::string path_;
};

TEST_F(SqliteStoreTest, CreatesMissingDirectoriesAndDescribesItself) {
  path_ = dir_ + "/a/b/store.db";
  std::unique_ptr<SqliteStore> store = OpenOk();
  ASSERT_NE(store, nullptr);
  EXPECT_TRUE(fs::exists(path_));
  EXPECT_EQ(store->Describe(), "sqlite:" + path_);
}

TEST_F(SqliteStoreTest, NewerSchemaIsFailedPreconditionNamingTheFile) {
  WriteClosedStore(1, 0);
  RawExec(path_, "PRAGMA user_version = 99");
  std::vector<StoreCorruption> damage;
  const StatusOr<std::unique_ptr<SqliteStore>> store = SqliteStore::Open({path_}, &damage);
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(store.status().message().find(path_), std::string::npos) << store.status().message();
  EXPECT_NE(store.status().message().find("99"), std::string::npos) << store.status().message();
}

TEST_F(SqliteStoreTest, AnotherApplicationsDatabaseIsRefused) {
  RawExec(path_, "CREATE TABLE customers(name TEXT)");
  const StatusOr<std::unique_ptr<SqliteStore>> store = SqliteStore::Open({path_}, nullptr);
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(store.status().message().find("customers"), std::string::npos) << store.status().message();
}

TEST_F(SqliteStoreTest, CheckpointPastTheLastLsnIsInvalid) {
  std::unique_ptr<SqliteStore> store = OpenOk();
  StoreCheckpoint checkpoint;
  checkpoint.map_id = "m";
  checkpoint.lsn = 1;
  EXPECT_EQ(store->WriteCheckpoint(checkpoint).code(), StatusCode::kInvalidArgument);
}

TEST_F(SqliteStoreTest, AppendsWhileAnotherThreadReads) {
  std::unique_ptr<SqliteStore> store = OpenOk();
  std::thread writer([&] {
    for (uint64_t seq = 1; seq <= 200; ++seq) {
      std::vector<LogRecord> one = {Message("m", "v", seq, "p")};
      EXPECT_TRUE(store->Append(&one).ok());
    }
  });
  for (int i = 0; i < 20; ++i) {
    uint64_t previous = 0;
    for (const LogRecord& r : ReadAll(*store)) {
      EXPECT_GT(r.lsn, previous);
      previous = r.lsn;
    }
  }
  writer.join();
  EXPECT_EQ(ReadAll(*store).size(), 200u);
}

// (a) The size limit: RESOURCE_EXHAUSTED naming the file, nothing lost, reads and truncation still work.
TEST_F(SqliteStoreTest, FullStoreAnswersResourceExhaustedAndKeepsWhatItHas) {
  constexpr uint64_t kLimit = 64 * 1024;
  std::unique_ptr<SqliteStore> store = OpenOk(kLimit);
  ASSERT_NE(store, nullptr);
  std::vector<LogRecord> accepted;
  Status failure;
  for (uint64_t seq = 1; seq <= 1000 && failure.ok(); ++seq) {
    std::vector<LogRecord> one = {Message("m", "v", seq, std::string(1000, static_cast<char>('a' + seq % 26)))};
    failure = store->Append(&one);
    if (failure.ok()) accepted.push_back(one[0]);
  }
  ASSERT_EQ(failure.code(), StatusCode::kResourceExhausted) << failure.ToString();
  EXPECT_NE(failure.message().find("sqlite:" + path_), std::string::npos) << failure.message();
  EXPECT_NE(failure.message().find("limit 65536 bytes"), std::string::npos) << failure.message();
  ASSERT_FALSE(accepted.empty());

  const std::vector<LogRecord> read = ReadAll(*store);
  ASSERT_EQ(read.size(), accepted.size());
  for (std::size_t i = 0; i < read.size(); ++i) EXPECT_EQ(read[i].payload, accepted[i].payload) << i;
  const StatusOr<StoreStats> stats = store->Stats();
  ASSERT_TRUE(stats.ok()) << stats.status().ToString();
  EXPECT_EQ(stats->log_records, accepted.size());
  EXPECT_EQ(stats->last_lsn, accepted.back().lsn);

  // A checkpoint too large for the limit changes nothing (it and its truncation are one transaction) ...
  StoreCheckpoint checkpoint;
  checkpoint.map_id = "m";
  checkpoint.lsn = accepted.back().lsn;
  checkpoint.payload = std::string(2 * kLimit, 'c');
  EXPECT_EQ(store->WriteCheckpoint(checkpoint).code(), StatusCode::kResourceExhausted);
  EXPECT_EQ(ReadAll(*store).size(), accepted.size());
  int checkpoints = 0;
  ASSERT_TRUE(store->ReadCheckpoints([&](const StoreCheckpoint&) { return ++checkpoints, Status::Ok(); }).ok());
  EXPECT_EQ(checkpoints, 0);
  // ... a small one truncates the log and so makes room for more.
  checkpoint.payload = "small";
  ASSERT_TRUE(store->WriteCheckpoint(checkpoint).ok());
  std::vector<LogRecord> more = {Message("m", "v", 2000, std::string(1000, 'z'))};
  EXPECT_TRUE(store->Append(&more).ok());
  EXPECT_GT(more[0].lsn, accepted.back().lsn);
}

// (b) Read-only: chmod, with root's permission override dropped for the test's thread (see
// ScopedNoPermissionOverride), so this runs the same as root or not.
TEST_F(SqliteStoreTest, ReadOnlyFileIsReadableButAppendIsUnavailable) {
  WriteClosedStore(3, 0);
  ASSERT_EQ(chmod(path_.c_str(), 0444), 0);
  ScopedNoPermissionOverride no_override;
  if (CanWrite(path_)) GTEST_SKIP() << "cannot make " << path_ << " read-only for this process";

  std::unique_ptr<SqliteStore> store = OpenOk();
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(ReadAll(*store).size(), 3u);
  std::vector<LogRecord> one = {Message("m", "v", 4, "p")};
  const Status status = store->Append(&one);
  EXPECT_EQ(status.code(), StatusCode::kUnavailable) << status.ToString();
  EXPECT_NE(status.message().find("sqlite:" + path_ + " is read-only"), std::string::npos) << status.message();
  EXPECT_EQ(ReadAll(*store).size(), 3u);
}

TEST_F(SqliteStoreTest, UnwritableDirectoryIsUnavailableAtOpen) {
  ASSERT_EQ(chmod(dir_.c_str(), 0555), 0);
  ScopedNoPermissionOverride no_override;
  if (CanCreateIn(dir_)) GTEST_SKIP() << "cannot make " << dir_ << " read-only for this process";

  const StatusOr<std::unique_ptr<SqliteStore>> store = SqliteStore::Open({path_}, nullptr);
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), StatusCode::kUnavailable) << store.status().ToString();
  EXPECT_NE(store.status().message().find(path_), std::string::npos) << store.status().message();
}

TEST_F(SqliteStoreTest, DirectoryThatCannotBeCreatedIsUnavailable) {
  std::ofstream(dir_ + "/file") << "not a directory";
  const StatusOr<std::unique_ptr<SqliteStore>> store = SqliteStore::Open({dir_ + "/file/store.db"}, nullptr);
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), StatusCode::kUnavailable) << store.status().ToString();
  EXPECT_NE(store.status().message().find(dir_ + "/file/store.db"), std::string::npos) << store.status().message();
}

// (c) A file cut mid-page: the readable prefix is salvaged into a fresh file, the damaged one kept aside.
TEST_F(SqliteStoreTest, TruncatedFileIsSalvagedAndKeptAside) {
  constexpr int kRecords = 2000;
  WriteClosedStore(kRecords, 200);
  const uintmax_t size = fs::file_size(path_);
  const uintmax_t cut = size / 2 + 1000;  // well inside the log's pages, not a page multiple
  ASSERT_NE(cut % 4096, 0u);
  fs::resize_file(path_, cut);

  std::vector<StoreCorruption> damage;
  std::unique_ptr<SqliteStore> store = OpenOk(0, &damage);
  ASSERT_NE(store, nullptr);
  ASSERT_FALSE(damage.empty());
  EXPECT_NE(damage[0].reason.find(path_), std::string::npos) << damage[0].reason;
  EXPECT_NE(damage[0].reason.find("damaged"), std::string::npos) << damage[0].reason;
  bool names_the_log = false;
  for (const StoreCorruption& d : damage) names_the_log |= d.reason.find("table log") != std::string::npos;
  EXPECT_TRUE(names_the_log) << damage.back().reason;

  const std::vector<LogRecord> salvaged = ReadAll(*store);
  ASSERT_GT(salvaged.size(), 0u);
  ASSERT_LT(salvaged.size(), static_cast<std::size_t>(kRecords));
  for (std::size_t i = 0; i < salvaged.size(); ++i) {
    EXPECT_EQ(salvaged[i].lsn, i + 1);
    EXPECT_EQ(salvaged[i].payload.rfind(std::to_string(i + 1) + ".", 0), 0u) << i;
  }
  const std::vector<std::string> aside = DatabasesStartingWith(dir_, "store.db.damaged-");
  ASSERT_EQ(aside.size(), 1u);
  EXPECT_EQ(fs::file_size(aside[0]), cut);
  EXPECT_NE(damage[0].reason.find(aside[0]), std::string::npos) << damage[0].reason;

  // The highest lsn ever assigned survives (meta's page was readable), so the lost ones are not reused.
  const StatusOr<StoreStats> stats = store->Stats();
  ASSERT_TRUE(stats.ok());
  EXPECT_EQ(stats->last_lsn, static_cast<uint64_t>(kRecords));
  store.reset();

  damage.clear();
  store = OpenOk(0, &damage);
  EXPECT_TRUE(damage.empty()) << damage.front().reason;
  EXPECT_EQ(ReadAll(*store).size(), salvaged.size());
}

// (d) One row's payload changed behind the store's back: reported by lsn, the others visited.
TEST_F(SqliteStoreTest, FlippedPayloadByteIsReportedAndSkipped) {
  WriteClosedStore(5, 10);
  FlipPayloadBit(path_, "log", "lsn = 3");
  std::unique_ptr<SqliteStore> store = OpenOk();
  ASSERT_NE(store, nullptr);
  std::vector<StoreCorruption> corruption;
  const std::vector<LogRecord> read = ReadAll(*store, 0, &corruption);
  ASSERT_EQ(read.size(), 4u);
  EXPECT_EQ(read[0].lsn, 1u);
  EXPECT_EQ(read[1].lsn, 2u);
  EXPECT_EQ(read[2].lsn, 4u);
  EXPECT_EQ(read[3].lsn, 5u);
  ASSERT_EQ(corruption.size(), 1u);
  EXPECT_EQ(corruption[0].lsn, 3u);
  EXPECT_EQ(corruption[0].vehicle_id, "v");
  EXPECT_NE(corruption[0].reason.find("CRC mismatch"), std::string::npos) << corruption[0].reason;

  StoreCheckpoint checkpoint;
  checkpoint.map_id = "m";
  checkpoint.lsn = 2;
  checkpoint.payload = "checkpoint payload";
  ASSERT_TRUE(store->WriteCheckpoint(checkpoint).ok());
  store.reset();
  FlipPayloadBit(path_, "checkpoints", "map_id = 'm'");
  store = OpenOk();
  corruption.clear();
  int visited = 0;
  ASSERT_TRUE(store->ReadCheckpoints([&](const StoreCheckpoint&) { return ++visited, Status::Ok(); }, &corruption)
                  .ok());
  EXPECT_EQ(visited, 0);
  ASSERT_EQ(corruption.size(), 1u);
  EXPECT_EQ(corruption[0].lsn, 2u);
  EXPECT_NE(corruption[0].reason.find("map m"), std::string::npos) << corruption[0].reason;
}

// A checkpoint deletes the records it absorbed in small transactions after it is stored. A crash in between
// leaves some of them in the file: they are not log any more, ReadLog never visits them, and the next Open
// deletes them.
TEST_F(SqliteStoreTest, RecordsAbsorbedByACheckpointAreNeverReadEvenIfTheirDeletionWasInterrupted) {
  {
    std::unique_ptr<SqliteStore> store = OpenOk();
    ASSERT_NE(store, nullptr);
    std::vector<LogRecord> records;
    for (uint64_t seq = 1; seq <= 600; ++seq) records.push_back(Message(seq % 2 ? "m" : "other", "v", seq, "x"));
    ASSERT_TRUE(store->Append(&records).ok());
  }
  RawExec(path_, "CREATE TABLE kept AS SELECT * FROM log WHERE map_id = 'm'");  // the rows, CRCs and all
  {
    std::unique_ptr<SqliteStore> store = OpenOk();
    StoreCheckpoint checkpoint;
    checkpoint.map_id = "m";
    checkpoint.lsn = 500;
    checkpoint.payload = "state of m";
    ASSERT_TRUE(store->WriteCheckpoint(checkpoint).ok());
    EXPECT_EQ(store->Stats()->log_records, 300u + 50u);  // every "other" record, and m's after lsn 500
  }
  // As if the deletion had been cut short: m's absorbed records are back in the file.
  RawExec(path_, "INSERT INTO log SELECT * FROM kept WHERE lsn <= 500; DROP TABLE kept");
  std::unique_ptr<SqliteStore> store = OpenOk();
  EXPECT_EQ(store->Stats()->log_records, 350u);  // the interrupted deletion finished at Open
  std::vector<StoreCorruption> corruption;
  const std::vector<LogRecord> read = ReadAll(*store, 0, &corruption);
  EXPECT_TRUE(corruption.empty());
  ASSERT_EQ(read.size(), 350u);
  for (const LogRecord& r : read) EXPECT_TRUE(r.map_id == "other" || r.lsn > 500) << r.lsn;
  // The next checkpoint of m deletes them for good.
  StoreCheckpoint again;
  again.map_id = "m";
  again.lsn = 600;
  ASSERT_TRUE(store->WriteCheckpoint(again).ok());
  EXPECT_EQ(store->Stats()->log_records, 300u);
}

// (e) Not a database at all: moved aside, reported, and the store starts empty.
TEST_F(SqliteStoreTest, GarbageFileIsMovedAsideAndReported) {
  std::string garbage(10000, '\0');
  for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<char>((i * 7919) % 251);
  std::ofstream(path_, std::ios::binary) << garbage;

  std::vector<StoreCorruption> damage;
  std::unique_ptr<SqliteStore> store = OpenOk(0, &damage);
  ASSERT_NE(store, nullptr);
  ASSERT_FALSE(damage.empty());
  EXPECT_NE(damage[0].reason.find(path_), std::string::npos) << damage[0].reason;
  EXPECT_NE(damage[0].reason.find("not a database"), std::string::npos) << damage[0].reason;
  EXPECT_TRUE(ReadAll(*store).empty());
  const std::vector<std::string> aside = DatabasesStartingWith(dir_, "store.db.damaged-");
  ASSERT_EQ(aside.size(), 1u);
  EXPECT_EQ(ReadFile(aside[0]), garbage);

  std::vector<LogRecord> one = {Message("m", "v", 1, "p")};
  ASSERT_TRUE(store->Append(&one).ok());
  EXPECT_EQ(one[0].lsn, 1u);
}

}  // namespace
}  // namespace fleetslam
