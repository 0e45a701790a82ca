#include "server/stream_waiter.h"

#include <algorithm>
#include <utility>

namespace fleetslam {

StreamWaiter::StreamWaiter() : thread_([this] { Run(); }) {}

StreamWaiter::~StreamWaiter() {
  {
    MutexLock lock(&mu_);
    stopping_ = true;
  }
  added_.NotifyAll();
  thread_.join();
}

void StreamWaiter::Add(Check check, std::chrono::milliseconds period, Clock::time_point deadline, Then then) {
  {
    MutexLock lock(&mu_);
    waits_.push_back(Wait{std::move(check), period, deadline, std::move(then), Clock::now() + period});
  }
  added_.NotifyAll();
}

std::size_t StreamWaiter::pending() const {
  MutexLock lock(&mu_);
  return waits_.size();
}

void StreamWaiter::Run() {
  std::list<Wait> due;
  for (;;) {
    {
      MutexLock lock(&mu_);
      if (!due.empty()) waits_.splice(waits_.end(), due);  // the ones still waiting, checked again later
      for (;;) {
        if (stopping_) break;
        const auto now = Clock::now();
        Clock::time_point earliest = Clock::time_point::max();
        for (auto it = waits_.begin(); it != waits_.end();) {
          const auto next = it++;
          if (next->next_check <= now || next->deadline <= now) {
            due.splice(due.end(), waits_, next);
          } else {
            earliest = std::min({earliest, next->next_check, next->deadline});
          }
        }
        if (!due.empty()) break;
        if (earliest == Clock::time_point::max()) {
          added_.Wait(&mu_);
        } else {
          added_.WaitUntil(&mu_, earliest);
        }
      }
      if (stopping_) {
        due.splice(due.end(), waits_);
        break;
      }
    }
    // Outside the lock: a check or continuation may take other locks, and a continuation may Add.
    const auto now = Clock::now();
    for (auto it = due.begin(); it != due.end();) {
      const auto next = it++;
      if (next->check()) {
        next->then(true);
        due.erase(next);
      } else if (next->deadline <= now) {
        next->then(false);
        due.erase(next);
      } else {
        next->next_check = now + next->period;
      }
    }
  }
  for (Wait& w : due) w.then(false);
}

}  // namespace fleetslam
