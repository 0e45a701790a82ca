#include "core/engine/ingest_queue.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "core/common/time.h"

namespace fleetslam {
namespace {

using namespace std::chrono_literals;
using Kind = AcceptOutcome::Kind;

SensorMessage Msg(uint64_t seq, double t_s) { return SensorMessage{seq, SecondsToNanos(t_s), WheelSpeed{1.0}}; }
Status AllValid(const SensorMessage&) { return Status::Ok(); }

TEST(IngestQueueTest, DuplicatesAreIgnoredAndBadOrBackwardMessagesRejectedAndCounted) {
  IngestQueue q("car-1", 16, 1000ms);
  EXPECT_EQ(q.Offer(Msg(1, 1.0), AllValid, Backpressure::kBounded).outcome.kind, Kind::kAccepted);
  EXPECT_EQ(q.Offer(Msg(1, 1.0), AllValid, Backpressure::kBounded).outcome.kind, Kind::kDuplicate);
  const auto backwards = q.Offer(Msg(2, 0.5), AllValid, Backpressure::kBounded).outcome;
  EXPECT_EQ(backwards.kind, Kind::kRejected);
  EXPECT_NE(backwards.status.message().find("time went backwards"), std::string::npos) << backwards.status.ToString();
  EXPECT_NE(backwards.status.message().find("seq 2"), std::string::npos);
  const auto invalid = q.Offer(Msg(3, 2.0), [](const SensorMessage&) { return InvalidArgument("speed_mps: NaN"); },
                               Backpressure::kBounded).outcome;
  EXPECT_EQ(invalid.kind, Kind::kRejected);
  q.CountRejected();
  const SessionCounters c = q.counters();
  EXPECT_EQ(c.messages_accepted, 1u);
  EXPECT_EQ(c.messages_rejected, 3u);
  EXPECT_EQ(c.last_accepted_seq, 1u);
  EXPECT_EQ(q.state().depth, 1u);
}

TEST(IngestQueueTest, ASeqTooFarAheadIsRejectedAndTheVehicleGoesOn) {
  IngestQueue q("car-1", 16, 1000ms, /*max_seq_gap=*/100);
  const auto poison = q.Offer(Msg(UINT64_MAX, 1.0), AllValid, Backpressure::kBounded).outcome;
  EXPECT_EQ(poison.kind, Kind::kRejected) << "the vehicle's first message is limited too (from 0)";
  EXPECT_EQ(poison.status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(poison.status.message().find("more than engine.limits.max_seq_gap (100) ahead of the vehicle's last "
                                         "accepted seq 0"),
            std::string::npos)
      << poison.status.ToString();
  EXPECT_EQ(q.Offer(Msg(101, 1.0), AllValid, Backpressure::kBounded).outcome.kind, Kind::kRejected);
  EXPECT_EQ(q.Offer(Msg(100, 1.0), AllValid, Backpressure::kBounded).outcome.kind, Kind::kAccepted);
  EXPECT_EQ(q.Offer(Msg(200, 1.1), AllValid, Backpressure::kBounded).outcome.kind, Kind::kAccepted);  // exactly 100
  EXPECT_EQ(q.Offer(Msg(UINT64_MAX, 1.2), AllValid, Backpressure::kBounded).outcome.kind, Kind::kRejected);
  EXPECT_EQ(q.Offer(Msg(201, 1.3), AllValid, Backpressure::kBounded).outcome.kind, Kind::kAccepted);
  EXPECT_EQ(q.counters().last_accepted_seq, 201u);
  EXPECT_EQ(q.counters().messages_rejected, 3u);

  IngestQueue unlimited("car-2", 16, 1000ms, /*max_seq_gap=*/0);
  EXPECT_EQ(unlimited.Offer(Msg(UINT64_MAX - 1, 1.0), AllValid, Backpressure::kBounded).outcome.kind, Kind::kAccepted);
}

TEST(IngestQueueTest, OnlyTheOfferIntoAnIdleQueueSchedulesAWorker) {
  IngestQueue q("car-1", 16, 1000ms);
  EXPECT_TRUE(q.Offer(Msg(1, 1.0), AllValid, Backpressure::kBounded).schedule);
  EXPECT_FALSE(q.Offer(Msg(2, 1.1), AllValid, Backpressure::kBounded).schedule);
  ASSERT_TRUE(q.Pop().has_value());
  EXPECT_TRUE(q.EndBatch()) << "a message is still waiting: the task keeps the queue";
  EXPECT_FALSE(q.Offer(Msg(3, 1.2), AllValid, Backpressure::kBounded).schedule);
  ASSERT_TRUE(q.Pop().has_value());
  ASSERT_TRUE(q.Pop().has_value());
  EXPECT_FALSE(q.Pop().has_value());
  EXPECT_FALSE(q.EndBatch()) << "empty: the task gives the queue up";
  EXPECT_TRUE(q.Offer(Msg(4, 1.3), AllValid, Backpressure::kBounded).schedule);
}

TEST(IngestQueueTest, AFullQueueRefusesAfterTheTimeoutOrWaitsForTheConsumer) {
  IngestQueue q("car-1", 2, 0ms);
  ASSERT_EQ(q.Offer(Msg(1, 1.0), AllValid, Backpressure::kBounded).outcome.kind, Kind::kAccepted);
  ASSERT_EQ(q.Offer(Msg(2, 1.1), AllValid, Backpressure::kBounded).outcome.kind, Kind::kAccepted);
  const auto full = q.Offer(Msg(3, 1.2), AllValid, Backpressure::kBounded).outcome;
  EXPECT_EQ(full.kind, Kind::kStreamError);
  EXPECT_EQ(full.status.code(), StatusCode::kResourceExhausted);
  EXPECT_NE(full.status.message().find("resume from the last acknowledged seq"), std::string::npos);
  EXPECT_EQ(q.counters().last_accepted_seq, 2u) << "the refused message was not accepted";

  // kWait blocks until the consumer frees space, however long that takes.
  std::atomic<bool> accepted{false};
  std::thread producer([&] {
    accepted = q.Offer(Msg(3, 1.2), AllValid, Backpressure::kWait).outcome.kind == Kind::kAccepted;
  });
  std::this_thread::sleep_for(50ms);
  EXPECT_FALSE(accepted) << "no space yet";
  ASSERT_TRUE(q.Pop().has_value());
  producer.join();
  EXPECT_TRUE(accepted);
  EXPECT_EQ(q.counters().last_accepted_seq, 3u);
}

TEST(IngestQueueTest, WithoutBackpressureAFullQueueAnswersAtOnceAndTakesNothing) {
  IngestQueue q("car-1", 1, 10s);  // kNone never waits, whatever the timeout
  ASSERT_EQ(q.Offer(Msg(1, 1.0), AllValid, Backpressure::kNone).outcome.kind, Kind::kAccepted);
  const auto full = q.Offer(Msg(2, 1.1), AllValid, Backpressure::kNone).outcome;
  EXPECT_EQ(full.kind, Kind::kQueueFull);
  EXPECT_EQ(full.status.code(), StatusCode::kResourceExhausted);
  EXPECT_EQ(q.counters().last_accepted_seq, 1u);
  EXPECT_EQ(q.counters().messages_rejected, 0u) << "a full queue is not the message's fault";
  ASSERT_TRUE(q.Pop().has_value());
  EXPECT_EQ(q.Offer(Msg(2, 1.1), AllValid, Backpressure::kNone).outcome.kind, Kind::kAccepted)
      << "the same message offered again once there is space";
  EXPECT_EQ(q.counters().last_accepted_seq, 2u);
}

TEST(IngestQueueTest, WaitProcessedReturnsOnceEverythingAcceptedIsProcessed) {
  IngestQueue q("car-1", 16, 1000ms);
  ASSERT_EQ(q.Offer(Msg(7, 1.0), AllValid, Backpressure::kBounded).outcome.kind, Kind::kAccepted);
  const auto late = q.WaitProcessed(10ms);
  EXPECT_EQ(late.status().code(), StatusCode::kDeadlineExceeded);
  std::thread consumer([&] {
    const auto m = q.Pop();
    if (m) q.MarkProcessed(m->seq);
  });
  const auto done = q.WaitProcessed(5s);
  consumer.join();
  ASSERT_TRUE(done.ok()) << done.status().ToString();
  EXPECT_EQ(done->messages_processed, 1u);
  EXPECT_EQ(done->last_processed_seq, 7u);
}

TEST(IngestQueueTest, OneStreamAtATimeAndAFinishedQueueTakesNothing) {
  IngestQueue q("car-1", 16, 1000ms);
  ASSERT_TRUE(q.OpenStream().ok());
  EXPECT_EQ(q.OpenStream().status().code(), StatusCode::kAlreadyExists);
  q.CloseStream();
  EXPECT_TRUE(q.OpenStream().ok());
  q.CloseStream();
  q.Finish();
  EXPECT_EQ(q.OpenStream().status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(q.Offer(Msg(1, 1.0), AllValid, Backpressure::kBounded).outcome.kind, Kind::kStreamError);
  EXPECT_TRUE(q.finished());
}

}  // namespace
}  // namespace fleetslam
