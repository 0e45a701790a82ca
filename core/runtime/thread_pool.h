// A fixed-size pool of worker threads running queued tasks in FIFO order.
#pragma once

#include <deque>
#include <functional>
#include <thread>
#include <vector>

#include "core/common/mutex.h"

namespace fleetslam {

class ThreadPool {
 public:
  explicit ThreadPool(int num_threads);
  ~ThreadPool();  // runs every task already scheduled, then joins
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  void Schedule(std::function<void()> task) FLEETSLAM_EXCLUDES(mu_);
  int num_threads() const { return static_cast<int>(workers_.size()); }

 private:
  void Run() FLEETSLAM_EXCLUDES(mu_);

  Mutex mu_;
  CondVar changed_;  // a task was scheduled, or the pool is stopping
  std::deque<std::function<void()>> tasks_ FLEETSLAM_GUARDED_BY(mu_);
  bool stopping_ FLEETSLAM_GUARDED_BY(mu_) = false;
  std::vector<std::thread> workers_;
};

}  // namespace fleetslam
