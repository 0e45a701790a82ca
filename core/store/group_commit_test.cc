#include "core/store/group_commit.h"

#include <gtest/gtest.h>

#include <memory>
#include <thread>

#include "core/store/testing/store_contract.h"

namespace fleetslam {
namespace {

using testing::Message;

// A store in memory that the test steers: Appends can be held (they block inside Append until released) and
// made to fail; the test waits on its condition variable for the committer to reach a point, never sleeps.
class FakeStore final : public DurableStore {
 public:
  // While held, Append blocks after counting its call.
  void Hold() FLEETSLAM_EXCLUDES(mu_) {
    MutexLock lock(&mu_);
    held_ = true;
  }
  void Release() FLEETSLAM_EXCLUDES(mu_) {
    MutexLock lock(&mu_);
    held_ = false;
    changed_.NotifyAll();
  }
  // Appends answer `failure` (not OK) until Recover().
  void FailWith(Status failure) FLEETSLAM_EXCLUDES(mu_) {
    MutexLock lock(&mu_);
    failure_ = std::move(failure);
  }
  void Recover() FLEETSLAM_EXCLUDES(mu_) { FailWith(Status::Ok()); }
  // Waits until Append has been called `n` times in all.
  void WaitForAppends(int n) FLEETSLAM_EXCLUDES(mu_) {
    MutexLock lock(&mu_);
    while (appends_ < n) changed_.Wait(&mu_);
  }
  int appends() const FLEETSLAM_EXCLUDES(mu_) {
    MutexLock lock(&mu_);
    return appends_;
  }
  std::vector<LogRecord> committed() const FLEETSLAM_EXCLUDES(mu_) {
    MutexLock lock(&mu_);
    return committed_;
  }
  std::vector<std::size_t> batches() const FLEETSLAM_EXCLUDES(mu_) {
    MutexLock lock(&mu_);
    return batches_;
  }

  Status Append(std::vector<LogRecord>* records) override FLEETSLAM_EXCLUDES(mu_) {
    MutexLock lock(&mu_);
    ++appends_;
    changed_.NotifyAll();
    while (held_) changed_.Wait(&mu_);
    if (!failure_.ok()) return failure_;
    for (LogRecord& r : *records) {
      r.lsn = committed_.size() + 1;
      committed_.push_back(r);
    }
    batches_.push_back(records->size());
    return Status::Ok();
  }
  Status ReadLog(uint64_t, const std::function<Status(const LogRecord&)>&,
                 std::vector<StoreCorruption>*) const override {
    return Unimplemented("fake");
  }
  Status WriteCheckpoint(const StoreCheckpoint&) override { return Unimplemented("fake"); }
  Status ReadCheckpoints(const std::function<Status(const StoreCheckpoint&)>&,
                         std::vector<StoreCorruption>*) const override {
    return Unimplemented("fake");
  }
  StatusOr<StoreStats> Stats() const override { return Unimplemented("fake"); }
  std::string Describe() const override { return "fake:test"; }

 private:
  mutable Mutex mu_;
  CondVar changed_;
  bool held_ FLEETSLAM_GUARDED_BY(mu_) = false;
  Status failure_ FLEETSLAM_GUARDED_BY(mu_);
  int appends_ FLEETSLAM_GUARDED_BY(mu_) = 0;
  std::vector<LogRecord> committed_ FLEETSLAM_GUARDED_BY(mu_);
  std::vector<std::size_t> batches_ FLEETSLAM_GUARDED_BY(mu_);
};

// Long enough never to pass on a loaded machine when the commit should happen; a wait that is meant to time out
// uses kExpire instead.
constexpr std::chrono::milliseconds kForever{60000};
constexpr std::chrono::milliseconds kExpire{1};

GroupCommitOptions FastRetry() {
  GroupCommitOptions options;
  options.retry_initial = std::chrono::milliseconds(1);
  options.retry_max = std::chrono::milliseconds(4);
  return options;
}

TEST(GroupCommitterTest, CommitsEveryProducersRecordsInTicketOrder) {
  FakeStore store;
  GroupCommitter committer(&store, FastRetry());
  constexpr int kProducers = 4;
  constexpr uint64_t kPerProducer = 100;
  std::vector<std::vector<std::pair<uint64_t, uint64_t>>> tickets(kProducers);  // (ticket, seq) per producer
  std::vector<std::thread> producers;
  for (int p = 0; p < kProducers; ++p) {
    producers.emplace_back([&, p] {
      for (uint64_t seq = 1; seq <= kPerProducer; ++seq) {
        tickets[p].emplace_back(committer.Submit(Message("m", "v" + std::to_string(p), seq, "x")), seq);
      }
    });
  }
  for (std::thread& t : producers) t.join();
  ASSERT_EQ(committer.last_ticket(), kProducers * kPerProducer);
  ASSERT_TRUE(committer.WaitDurable(committer.last_ticket(), kForever).ok());

  const std::vector<LogRecord> committed = store.committed();
  ASSERT_EQ(committed.size(), kProducers * kPerProducer);
  for (int p = 0; p < kProducers; ++p) {
    for (const auto& [ticket, seq] : tickets[p]) {
      EXPECT_EQ(committed[ticket - 1].vehicle_id, "v" + std::to_string(p)) << ticket;
      EXPECT_EQ(committed[ticket - 1].seq, seq) << ticket;
    }
  }
  const GroupCommitStats stats = committer.stats();
  EXPECT_EQ(stats.records, kProducers * kPerProducer);
  EXPECT_EQ(stats.pending, 0u);
  EXPECT_EQ(stats.failed_commits, 0u);
  EXPECT_TRUE(committer.health().ok());
}

TEST(GroupCommitterTest, WhatIsQueuedDuringACommitGoesIntoTheNextAppend) {
  FakeStore store;
  GroupCommitter committer(&store, FastRetry());
  store.Hold();
  committer.Submit(Message("m", "v", 1, "first"));
  store.WaitForAppends(1);  // the committer is inside Append with the one record
  for (uint64_t seq = 2; seq <= 11; ++seq) committer.Submit(Message("m", "v", seq, "queued"));
  EXPECT_EQ(committer.stats().pending, 11u);
  store.Release();
  ASSERT_TRUE(committer.WaitDurable(11, kForever).ok());
  EXPECT_EQ(store.batches(), (std::vector<std::size_t>{1, 10}));
  EXPECT_EQ(committer.stats().max_batch, 10u);
  EXPECT_EQ(committer.stats().commits, 2u);
}

TEST(GroupCommitterTest, BatchesAreAtMostMaxBatchRecords) {
  FakeStore store;
  GroupCommitOptions options = FastRetry();
  options.max_batch_records = 4;
  GroupCommitter committer(&store, options);
  store.Hold();
  committer.Submit(Message("m", "v", 1, "first"));
  store.WaitForAppends(1);
  for (uint64_t seq = 2; seq <= 11; ++seq) committer.Submit(Message("m", "v", seq, "queued"));
  store.Release();
  ASSERT_TRUE(committer.WaitDurable(11, kForever).ok());
  EXPECT_EQ(store.batches(), (std::vector<std::size_t>{1, 4, 4, 2}));
}

TEST(GroupCommitterTest, FailingStoreKeepsEveryRecordAndReportsWhy) {
  FakeStore store;
  GroupCommitter committer(&store, FastRetry());
  store.FailWith(ResourceExhausted("store fake:test is full (disk full)"));
  for (uint64_t seq = 1; seq <= 3; ++seq) committer.Submit(Message("m", "v", seq, "p"));
  store.WaitForAppends(2);  // a retry: the first failure has been recorded

  const Status health = committer.health();
  EXPECT_EQ(health.code(), StatusCode::kResourceExhausted);
  const Status waited = committer.WaitDurable(3, kExpire);
  EXPECT_EQ(waited.code(), StatusCode::kResourceExhausted) << waited.ToString();
  EXPECT_EQ(waited.message(), "store fake:test is full (disk full)");
  for (uint64_t seq = 4; seq <= 5; ++seq) committer.Submit(Message("m", "v", seq, "p"));
  GroupCommitStats stats = committer.stats();
  EXPECT_EQ(stats.pending, 5u);
  EXPECT_GE(stats.failed_commits, 1u);
  EXPECT_EQ(stats.commits, 0u);
  EXPECT_EQ(committer.durable_seq("v"), 0u);

  store.Recover();
  ASSERT_TRUE(committer.WaitDurable(5, kForever).ok());
  const std::vector<LogRecord> committed = store.committed();
  ASSERT_EQ(committed.size(), 5u);
  for (uint64_t i = 0; i < 5; ++i) EXPECT_EQ(committed[i].seq, i + 1);
  EXPECT_TRUE(committer.health().ok());
  stats = committer.stats();
  EXPECT_EQ(stats.pending, 0u);
  EXPECT_EQ(stats.records, 5u);
}

TEST(GroupCommitterTest, SlowStoreIsDeadlineExceededNamingTheTicket) {
  FakeStore store;
  GroupCommitter committer(&store, FastRetry());
  store.Hold();
  const uint64_t ticket = committer.Submit(Message("m", "v", 1, "p"));
  store.WaitForAppends(1);
  const Status waited = committer.WaitDurable(ticket, kExpire);
  EXPECT_EQ(waited.code(), StatusCode::kDeadlineExceeded) << waited.ToString();
  EXPECT_EQ(waited.message(), "store fake:test: commit of ticket 1 not durable after 1 ms");
  store.Release();
  EXPECT_TRUE(committer.WaitDurable(ticket, kForever).ok());
}

TEST(GroupCommitterTest, WaitingForNoTicketIsOkAndForAnUnissuedOneInvalid) {
  FakeStore store;
  GroupCommitter committer(&store, FastRetry());
  EXPECT_TRUE(committer.WaitDurable(0, kExpire).ok());
  EXPECT_EQ(committer.WaitDurable(1, kExpire).code(), StatusCode::kInvalidArgument);
}

TEST(GroupCommitterTest, DurableSeqFollowsEachVehiclesDurableMessages) {
  FakeStore store;
  GroupCommitter committer(&store, FastRetry());
  store.Hold();
  committer.Submit(Message("m", "a", 1, "p"));
  store.WaitForAppends(1);
  EXPECT_EQ(committer.durable_seq("a"), 0u);  // in the store's hands, not yet durable
  committer.Submit(Message("m", "a", 2, "p"));
  committer.Submit(Message("m", "b", 7, "p"));
  committer.Submit(testing::Record(LogRecordKind::kRegistration, "m", "c", 0, "reg"));
  const uint64_t last = committer.Submit(testing::Record(LogRecordKind::kFinish, "m", "a", 99, ""));
  store.Release();
  ASSERT_TRUE(committer.WaitDurable(last, kForever).ok());
  EXPECT_EQ(committer.durable_seq("a"), 2u);
  EXPECT_EQ(committer.durable_seq("b"), 7u);
  EXPECT_EQ(committer.durable_seq("c"), 0u);
  EXPECT_EQ(committer.durable_seq("unknown"), 0u);
}

TEST(GroupCommitterTest, DestructorCommitsWhatIsQueued) {
  FakeStore store;
  {
    GroupCommitter committer(&store, FastRetry());
    for (uint64_t seq = 1; seq <= 50; ++seq) committer.Submit(Message("m", "v", seq, "p"));
  }
  const std::vector<LogRecord> committed = store.committed();
  ASSERT_EQ(committed.size(), 50u);
  for (uint64_t i = 0; i < 50; ++i) EXPECT_EQ(committed[i].seq, i + 1);
}

TEST(GroupCommitterTest, DestructorGivesUpOnAStoreThatKeepsFailing) {
  FakeStore store;
  store.FailWith(Unavailable("store fake:test is read-only"));
  {
    GroupCommitter committer(&store, FastRetry());
    committer.Submit(Message("m", "v", 1, "p"));
    store.WaitForAppends(1);
  }  // returns: the test finishing is the assertion
  EXPECT_TRUE(store.committed().empty());
  EXPECT_GE(store.appends(), 1);
}

}  // namespace
}  // namespace fleetslam
