#include "core/store/testing/store_contract.h"

#include <algorithm>
#include <filesystem>
#include <utility>

namespace fleetslam {
namespace testing {

std::string StoreBackendName(const ::testing::TestParamInfo<StoreBackend>& info) { return info.param.name; }

std::string FreshTestDir() {
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string("fleetslam_store_") + test->test_suite_name() + "_" + test->name();
  std::replace(name.begin(), name.end(), '/', '_');
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::vector<LogRecord> ReadAll(const DurableStore& store, uint64_t after_lsn, std::vector<StoreCorruption>* corruption) {
  std::vector<LogRecord> records;
  const Status status = store.ReadLog(
      after_lsn,
      [&](const LogRecord& r) {
        records.push_back(r);
        return Status::Ok();
      },
      corruption);
  EXPECT_TRUE(status.ok()) << status.ToString();
  return records;
}

LogRecord Record(LogRecordKind kind, std::string map_id, std::string vehicle_id, uint64_t seq, std::string payload) {
  LogRecord r;
  r.kind = kind;
  r.map_id = std::move(map_id);
  r.vehicle_id = std::move(vehicle_id);
  r.seq = seq;
  r.payload = std::move(payload);
  return r;
}

LogRecord Message(std::string map_id, std::string vehicle_id, uint64_t seq, std::string payload) {
  return Record(LogRecordKind::kMessage, std::move(map_id), std::move(vehicle_id), seq, std::move(payload));
}

void DurableStoreContractTest::SetUp() {
  dir_ = FreshTestDir();
  store_ = GetParam().open(dir_);
  ASSERT_NE(store_, nullptr);
}

void DurableStoreContractTest::TearDown() {
  store_.reset();
  std::filesystem::remove_all(dir_);
}

void DurableStoreContractTest::Reopen() {
  store_.reset();
  store_ = GetParam().open(dir_);
  ASSERT_NE(store_, nullptr);
}

std::vector<LogRecord> DurableStoreContractTest::AppendOk(std::vector<LogRecord> records) {
  const Status status = store_->Append(&records);
  EXPECT_TRUE(status.ok()) << status.ToString();
  return records;
}

namespace {

// Field by field, naming the first difference (payloads are compared, not printed: some are 1 MB).
::testing::AssertionResult SameRecords(const std::vector<LogRecord>& actual, const std::vector<LogRecord>& expected) {
  if (actual.size() != expected.size()) {
    return ::testing::AssertionFailure() << actual.size() << " records, expected " << expected.size();
  }
  for (std::size_t i = 0; i < actual.size(); ++i) {
    const LogRecord& a = actual[i];
    const LogRecord& e = expected[i];
    if (a.lsn != e.lsn || a.kind != e.kind || a.map_id != e.map_id || a.vehicle_id != e.vehicle_id ||
        a.seq != e.seq || a.payload != e.payload) {
      return ::testing::AssertionFailure()
             << "record " << i << ": lsn " << a.lsn << " kind " << static_cast<int>(a.kind) << " map '" << a.map_id
             << "' vehicle '" << a.vehicle_id << "' seq " << a.seq << " payload " << a.payload.size()
             << " bytes; expected lsn " << e.lsn << " kind " << static_cast<int>(e.kind) << " map '" << e.map_id
             << "' vehicle '" << e.vehicle_id << "' seq " << e.seq << " payload " << e.payload.size() << " bytes"
             << (a.payload.size() == e.payload.size() && a.payload != e.payload ? " (payload bytes differ)" : "");
    }
  }
  return ::testing::AssertionSuccess();
}

std::vector<StoreCheckpoint> ReadAllCheckpoints(const DurableStore& store) {
  std::vector<StoreCheckpoint> checkpoints;
  std::vector<StoreCorruption> corruption;
  const Status status = store.ReadCheckpoints(
      [&](const StoreCheckpoint& c) {
        checkpoints.push_back(c);
        return Status::Ok();
      },
      &corruption);
  EXPECT_TRUE(status.ok()) << status.ToString();
  EXPECT_TRUE(corruption.empty()) << corruption.front().reason;
  return checkpoints;
}

StoreCheckpoint Checkpoint(std::string map_id, uint64_t lsn, std::string payload) {
  StoreCheckpoint c;
  c.map_id = std::move(map_id);
  c.lsn = lsn;
  c.created_unix_ms = 1700000000123;
  c.payload = std::move(payload);
  return c;
}

// A payload holding every byte value, NULs included.
std::string AllBytes() {
  std::string bytes;
  for (int i = 0; i < 256; ++i) bytes.push_back(static_cast<char>(i));
  return bytes + std::string("\0\0tail\0", 7);
}

// 1 MB of bytes that do not repeat in any short period (a linear congruential sequence).
std::string LargePayload() {
  std::string bytes(std::size_t{1} << 20, '\0');
  uint32_t x = 12345;
  for (char& c : bytes) {
    x = x * 1664525u + 1013904223u;
    c = static_cast<char>(x >> 24);
  }
  return bytes;
}

TEST_P(DurableStoreContractTest, AssignsIncreasingLsnInOrderAndWritesThemBack) {
  const std::vector<LogRecord> first = AppendOk({Message("m", "v1", 1, "a"), Message("m", "v1", 2, "b"),
                                                 Message("m", "v2", 1, "c")});
  const std::vector<LogRecord> second = AppendOk({Message("m", "v1", 3, "d")});
  ASSERT_EQ(first.size(), 3u);
  EXPECT_GT(first[0].lsn, 0u);
  EXPECT_LT(first[0].lsn, first[1].lsn);
  EXPECT_LT(first[1].lsn, first[2].lsn);
  EXPECT_LT(first[2].lsn, second[0].lsn);

  std::vector<LogRecord> expected = first;
  expected.push_back(second[0]);
  EXPECT_TRUE(SameRecords(ReadAll(*store_), expected));
  const StatusOr<StoreStats> stats = store_->Stats();
  ASSERT_TRUE(stats.ok()) << stats.status().ToString();
  EXPECT_EQ(stats->last_lsn, second[0].lsn);
}

TEST_P(DurableStoreContractTest, AppendingNothingIsOk) {
  std::vector<LogRecord> none;
  EXPECT_TRUE(store_->Append(&none).ok());
  EXPECT_TRUE(ReadAll(*store_).empty());
}

TEST_P(DurableStoreContractTest, LsnAreNeverReusedAfterTruncationAndReopen) {
  const std::vector<LogRecord> old = AppendOk({Message("m", "v", 1, "x"), Message("m", "v", 2, "y")});
  ASSERT_TRUE(store_->WriteCheckpoint(Checkpoint("m", old.back().lsn, "state")).ok());
  ASSERT_TRUE(ReadAll(*store_).empty());
  Reopen();
  const StatusOr<StoreStats> stats = store_->Stats();
  ASSERT_TRUE(stats.ok()) << stats.status().ToString();
  EXPECT_EQ(stats->last_lsn, old.back().lsn);
  EXPECT_EQ(stats->log_records, 0u);

  const std::vector<LogRecord> next = AppendOk({Message("m", "v", 3, "z")});
  EXPECT_GT(next[0].lsn, old.back().lsn);
  Reopen();
  const std::vector<LogRecord> after_reopen = AppendOk({Message("m", "v", 4, "w")});
  EXPECT_GT(after_reopen[0].lsn, next[0].lsn);
}

TEST_P(DurableStoreContractTest, ReadLogStartsAfterTheGivenLsn) {
  std::vector<LogRecord> records;
  for (uint64_t seq = 1; seq <= 10; ++seq) records.push_back(Message("m", "v", seq, std::to_string(seq)));
  records = AppendOk(std::move(records));
  const std::vector<LogRecord> tail(records.begin() + 5, records.end());
  EXPECT_TRUE(SameRecords(ReadAll(*store_, records[4].lsn), tail));
  EXPECT_TRUE(ReadAll(*store_, records.back().lsn).empty());
  EXPECT_TRUE(SameRecords(ReadAll(*store_, 0), records));
}

TEST_P(DurableStoreContractTest, ReadLogVisitsManyRecordsInOrder) {
  // More than any backend would read in one round trip, so chunked reading is exercised.
  std::vector<LogRecord> records;
  for (uint64_t seq = 1; seq <= 1000; ++seq) records.push_back(Message("m", "v", seq, std::string(seq % 7, 'p')));
  records = AppendOk(std::move(records));
  EXPECT_TRUE(SameRecords(ReadAll(*store_), records));
}

TEST_P(DurableStoreContractTest, RecordsSurviveReopenByteExactly) {
  const std::vector<LogRecord> written = AppendOk({
      Record(LogRecordKind::kRegistration, "map-α", "vehicle/1", 0, AllBytes()),
      Message("map-α", "vehicle/1", 1, ""),
      Message("map-α", "vehicle/1", (uint64_t{1} << 63) + 5, LargePayload()),
      Record(LogRecordKind::kFinish, "map-α", "vehicle/1", 0, std::string(1, '\0')),
      Record(LogRecordKind::kMapEvent, "map-β", "", 0, "optimise"),
  });
  Reopen();
  EXPECT_TRUE(SameRecords(ReadAll(*store_), written));
}

TEST_P(DurableStoreContractTest, CheckpointTruncatesOnlyItsMapUpToItsLsn) {
  const std::vector<LogRecord> r = AppendOk({Message("a", "va", 1, "a1"), Message("b", "vb", 1, "b1"),
                                             Message("a", "va", 2, "a2"), Message("b", "vb", 2, "b2"),
                                             Message("a", "va", 3, "a3")});
  StoreCheckpoint checkpoint = Checkpoint("a", r[2].lsn, "state of a after a2");
  ASSERT_TRUE(store_->WriteCheckpoint(checkpoint).ok());
  const std::vector<LogRecord> expected = {r[1], r[3], r[4]};
  EXPECT_TRUE(SameRecords(ReadAll(*store_), expected));

  Reopen();
  EXPECT_TRUE(SameRecords(ReadAll(*store_), expected));
  const std::vector<StoreCheckpoint> checkpoints = ReadAllCheckpoints(*store_);
  ASSERT_EQ(checkpoints.size(), 1u);
  EXPECT_EQ(checkpoints[0].map_id, "a");
  EXPECT_EQ(checkpoints[0].lsn, r[2].lsn);
  EXPECT_EQ(checkpoints[0].created_unix_ms, checkpoint.created_unix_ms);
  EXPECT_EQ(checkpoints[0].payload, checkpoint.payload);
}

TEST_P(DurableStoreContractTest, CheckpointReplacesTheMapsPreviousOne) {
  const std::vector<LogRecord> r = AppendOk({Message("a", "va", 1, "a1"), Message("b", "vb", 1, "b1"),
                                             Message("a", "va", 2, "a2")});
  ASSERT_TRUE(store_->WriteCheckpoint(Checkpoint("b", r[1].lsn, "b v1")).ok());
  ASSERT_TRUE(store_->WriteCheckpoint(Checkpoint("a", r[0].lsn, "a v1")).ok());
  ASSERT_TRUE(store_->WriteCheckpoint(Checkpoint("a", r[2].lsn, AllBytes())).ok());
  Reopen();
  const std::vector<StoreCheckpoint> checkpoints = ReadAllCheckpoints(*store_);
  ASSERT_EQ(checkpoints.size(), 2u);
  EXPECT_EQ(checkpoints[0].map_id, "a");
  EXPECT_EQ(checkpoints[0].lsn, r[2].lsn);
  EXPECT_EQ(checkpoints[0].payload, AllBytes());
  EXPECT_EQ(checkpoints[1].map_id, "b");
  EXPECT_EQ(checkpoints[1].payload, "b v1");
  EXPECT_TRUE(ReadAll(*store_).empty());
}

TEST_P(DurableStoreContractTest, LargeCheckpointSurvivesReopen) {
  const std::vector<LogRecord> r = AppendOk({Message("a", "va", 1, "a1")});
  ASSERT_TRUE(store_->WriteCheckpoint(Checkpoint("a", r[0].lsn, LargePayload())).ok());
  Reopen();
  const std::vector<StoreCheckpoint> checkpoints = ReadAllCheckpoints(*store_);
  ASSERT_EQ(checkpoints.size(), 1u);
  EXPECT_TRUE(checkpoints[0].payload == LargePayload());
}

TEST_P(DurableStoreContractTest, AVisitorsErrorStopsReadingAndIsReturned) {
  AppendOk({Message("m", "v", 1, "1"), Message("m", "v", 2, "2"), Message("m", "v", 3, "3")});
  int visited = 0;
  const Status log_status = store_->ReadLog(0, [&](const LogRecord&) {
    return ++visited == 2 ? Status(StatusCode::kCancelled, "enough") : Status::Ok();
  });
  EXPECT_EQ(log_status.code(), StatusCode::kCancelled);
  EXPECT_EQ(log_status.message(), "enough");
  EXPECT_EQ(visited, 2);

  ASSERT_TRUE(store_->WriteCheckpoint(Checkpoint("m", 0, "m")).ok());
  ASSERT_TRUE(store_->WriteCheckpoint(Checkpoint("n", 0, "n")).ok());
  visited = 0;
  const Status checkpoint_status = store_->ReadCheckpoints([&](const StoreCheckpoint&) {
    ++visited;
    return Status(StatusCode::kCancelled, "first only");
  });
  EXPECT_EQ(checkpoint_status.code(), StatusCode::kCancelled);
  EXPECT_EQ(visited, 1);
}

TEST_P(DurableStoreContractTest, StatsCountRecordsCheckpointsAndBytes) {
  StatusOr<StoreStats> stats = store_->Stats();
  ASSERT_TRUE(stats.ok()) << stats.status().ToString();
  EXPECT_EQ(stats->log_records, 0u);
  EXPECT_EQ(stats->log_bytes, 0u);
  EXPECT_EQ(stats->checkpoints, 0u);
  EXPECT_EQ(stats->last_lsn, 0u);

  const std::vector<LogRecord> r = AppendOk({Message("a", "v", 1, "12345"), Message("a", "v", 2, "1234567"),
                                             Message("b", "w", 1, "")});
  ASSERT_TRUE(store_->WriteCheckpoint(Checkpoint("a", r[0].lsn, "0123456789")).ok());
  stats = store_->Stats();
  ASSERT_TRUE(stats.ok()) << stats.status().ToString();
  EXPECT_EQ(stats->log_records, 2u);
  EXPECT_EQ(stats->log_bytes, 7u);
  EXPECT_EQ(stats->checkpoints, 1u);
  EXPECT_EQ(stats->checkpoint_bytes, 10u);
  EXPECT_EQ(stats->last_lsn, r[2].lsn);
  EXPECT_GT(stats->file_bytes, 0u);

  // Appends after a Stats are counted too (a backend may keep the counts rather than scan the log).
  AppendOk({Message("b", "w", 2, "abc")});
  stats = store_->Stats();
  ASSERT_TRUE(stats.ok());
  EXPECT_EQ(stats->log_records, 3u);
  EXPECT_EQ(stats->log_bytes, 10u);
  ASSERT_TRUE(store_->WriteCheckpoint(Checkpoint("b", stats->last_lsn, "xy")).ok());
  stats = store_->Stats();
  ASSERT_TRUE(stats.ok());
  EXPECT_EQ(stats->log_records, 1u);  // a's second record
  EXPECT_EQ(stats->log_bytes, 7u);
  EXPECT_EQ(stats->checkpoints, 2u);
  EXPECT_EQ(stats->checkpoint_bytes, 12u);
}

TEST_P(DurableStoreContractTest, DescribeNamesTheStore) { EXPECT_FALSE(store_->Describe().empty()); }

}  // namespace
}  // namespace testing
}  // namespace fleetslam
