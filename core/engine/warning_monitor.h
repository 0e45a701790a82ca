// When the engine assesses a vehicle's collision warnings for its listeners, and whether an assessment differs
// from that vehicle's previous one (what Subscribe delivers: warnings as they arise, change level or clear).
//
// Time is the vehicle's data time (its poses' stamps), not the wall clock, so a replay assesses at the same
// instants as the drive did. Thread-safe: the workers of different vehicles call it concurrently.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <tuple>

#include "core/common/mutex.h"
#include "core/engine/engine_listener.h"

namespace fleetslam {

class WarningMonitor {
 public:
  // `interval_s` > 0: the data time between two assessments of one vehicle.
  explicit WarningMonitor(double interval_s);

  // Whether `vehicle_id`'s warnings are due at its new pose stamp: its first pose, or interval_s since the
  // stamp of its previous due assessment. A due answer is taken as the assessment made.
  bool Due(const std::string& vehicle_id, int64_t stamp_ns) FLEETSLAM_EXCLUDES(mu_);

  // Sets event->changed against the same ego's previous event given here, and remembers this one.
  void MarkChange(WarningEvent* event) FLEETSLAM_EXCLUDES(mu_);

  // Forgets a vehicle (deleted, or its trajectory finished): its next assessment is due at once and compares
  // with nothing.
  void Forget(const std::string& vehicle_id) FLEETSLAM_EXCLUDES(mu_);

 private:
  // A warning at CAUTION or above, as the change test sees it: who saw which object, at what level.
  using Key = std::tuple<std::string, uint64_t, int>;
  struct State {
    int64_t last_due_ns = 0;
    bool assessed = false;
    std::set<Key> active;
  };

  const int64_t interval_ns_;
  Mutex mu_;
  std::map<std::string, State> states_ FLEETSLAM_GUARDED_BY(mu_);
};

}  // namespace fleetslam
