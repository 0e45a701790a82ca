#include "server/stream_waiter.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace fleetslam {
namespace {

using namespace std::chrono_literals;
using Clock = StreamWaiter::Clock;

// Blocks the test until `flag` is set (or 10 s pass, which fails the test).
bool Eventually(const std::atomic<bool>& flag) {
  const auto deadline = Clock::now() + 10s;
  while (!flag && Clock::now() < deadline) std::this_thread::sleep_for(1ms);
  return flag;
}

TEST(StreamWaiterTest, RunsTheContinuationOnceTheCheckPasses) {
  StreamWaiter waiter;
  std::atomic<bool> open{false};
  std::atomic<bool> done{false};
  std::atomic<int> ready{-1};
  waiter.Add([&] { return open.load(); }, 1ms, Clock::now() + 10s, [&](bool r) {
    ready = r ? 1 : 0;
    done = true;
  });
  std::this_thread::sleep_for(20ms);
  EXPECT_FALSE(done) << "the check has not passed yet";
  EXPECT_EQ(waiter.pending(), 1u);
  open = true;
  ASSERT_TRUE(Eventually(done));
  EXPECT_EQ(ready, 1);
  EXPECT_EQ(waiter.pending(), 0u);
}

TEST(StreamWaiterTest, GivesUpAtTheDeadline) {
  StreamWaiter waiter;
  std::atomic<bool> done{false};
  std::atomic<int> ready{-1};
  const auto start = Clock::now();
  waiter.Add([] { return false; }, 1ms, start + 30ms, [&](bool r) {
    ready = r ? 1 : 0;
    done = true;
  });
  ASSERT_TRUE(Eventually(done));
  EXPECT_EQ(ready, 0);
  EXPECT_GE(Clock::now() - start, 30ms);
}

TEST(StreamWaiterTest, ManyWaitsShareOneThreadAndAContinuationMayWaitAgain) {
  StreamWaiter waiter;
  constexpr int kWaits = 1000;
  std::atomic<int> released{0};
  std::atomic<bool> gate{false};
  std::atomic<int> second_round{0};
  for (int i = 0; i < kWaits; ++i) {
    waiter.Add([&] { return gate.load(); }, 2ms, Clock::now() + 10s, [&](bool r) {
      if (!r) return;
      ++released;
      waiter.Add([] { return true; }, 1ms, Clock::now() + 10s, [&](bool again) {
        if (again) ++second_round;
      });
    });
  }
  EXPECT_EQ(waiter.pending(), static_cast<std::size_t>(kWaits));
  gate = true;
  const auto deadline = Clock::now() + 10s;
  while (second_round < kWaits && Clock::now() < deadline) std::this_thread::sleep_for(1ms);
  EXPECT_EQ(released, kWaits);
  EXPECT_EQ(second_round, kWaits);
}

TEST(StreamWaiterTest, StoppingRunsEveryPendingContinuationAsNotReady) {
  std::atomic<int> not_ready{0};
  {
    StreamWaiter waiter;
    for (int i = 0; i < 3; ++i) {
      waiter.Add([] { return false; }, 1ms, Clock::now() + 1h, [&](bool r) {
        if (!r) ++not_ready;
      });
    }
  }
  EXPECT_EQ(not_ready, 3);
}

}  // namespace
}  // namespace fleetslam
