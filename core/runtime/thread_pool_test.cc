#include "core/runtime/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>

namespace fleetslam {
namespace {

TEST(ThreadPoolTest, RunsEveryTaskBeforeDestruction) {
  std::atomic<int> count{0};
  {
    ThreadPool pool(3);
    for (int i = 0; i < 1000; ++i) pool.Schedule([&] { ++count; });
  }
  EXPECT_EQ(count.load(), 1000);
}

TEST(ThreadPoolTest, TasksMayScheduleMoreTasksWhileDraining) {
  std::atomic<int> count{0};
  {
    std::function<void(int)> chain;  // declared first: it must outlive the pool's draining destructor
    ThreadPool pool(2);
    chain = [&](int left) {
      ++count;
      if (left > 0) pool.Schedule([&, left] { chain(left - 1); });
    };
    pool.Schedule([&] { chain(50); });
  }
  EXPECT_EQ(count.load(), 51);
}

}  // namespace
}  // namespace fleetslam
