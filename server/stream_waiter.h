// Waits on behalf of the server's streams, which are gRPC callback reactors and must not block a gRPC thread
// (docs/performance.md, "Streams must not cost a thread"). A stream that has to wait for something (space in its
// vehicle's full queue, the commit of its latest message before an ack, its vehicle's processing before the
// final ack) hands the waiter a non-blocking check and a continuation; one thread polls every check at its
// period and runs the continuation once the check passes or the deadline does, so a thousand waiting streams
// cost one thread, not a thousand.
#pragma once

#include <chrono>
#include <functional>
#include <list>
#include <thread>

#include "core/common/mutex.h"

namespace fleetslam {

class StreamWaiter {
 public:
  using Clock = std::chrono::steady_clock;
  // True once the wait is over. Called on the waiter's thread; must not block (a try, a counter read).
  using Check = std::function<bool()>;
  // `ready`: the check passed (true) or the deadline came, or the waiter is stopping (false). Runs on the
  // waiter's thread, outside its lock: it may Add again, and must not block either.
  using Then = std::function<void(bool ready)>;

  StreamWaiter();
  // Runs every pending continuation with ready = false, then joins.
  ~StreamWaiter();
  StreamWaiter(const StreamWaiter&) = delete;
  StreamWaiter& operator=(const StreamWaiter&) = delete;

  // Checks `check` every `period` (the first time within one period) until it passes or `deadline` passes.
  void Add(Check check, std::chrono::milliseconds period, Clock::time_point deadline, Then then)
      FLEETSLAM_EXCLUDES(mu_);
  // Waits in progress (tests read it).
  std::size_t pending() const FLEETSLAM_EXCLUDES(mu_);

 private:
  struct Wait {
    Check check;
    std::chrono::milliseconds period;
    Clock::time_point deadline;
    Then then;
    Clock::time_point next_check;
  };
  void Run() FLEETSLAM_EXCLUDES(mu_);

  mutable Mutex mu_;
  CondVar added_;  // a wait was added, or the waiter is stopping
  std::list<Wait> waits_ FLEETSLAM_GUARDED_BY(mu_);
  bool stopping_ FLEETSLAM_GUARDED_BY(mu_) = false;
  std::thread thread_;
};

}  // namespace fleetslam
