#include "core/engine/warning_monitor.h"

#include <cmath>

namespace fleetslam {

WarningMonitor::WarningMonitor(double interval_s) : interval_ns_(static_cast<int64_t>(std::llround(interval_s * 1e9))) {}

bool WarningMonitor::Due(const std::string& vehicle_id, int64_t stamp_ns) {
  MutexLock lock(&mu_);
  State& s = states_[vehicle_id];
  if (s.assessed && stamp_ns < s.last_due_ns + interval_ns_) return false;
  s.assessed = true;
  s.last_due_ns = stamp_ns;
  return true;
}

void WarningMonitor::MarkChange(WarningEvent* event) {
  std::set<Key> active;
  for (const CollisionWarning& w : event->cooperative.warnings) {
    if (w.level != WarningLevel::kNone) active.emplace(w.source_vehicle_id, w.object_id, static_cast<int>(w.level));
  }
  MutexLock lock(&mu_);
  State& s = states_[event->ego_vehicle_id];
  event->changed = active != s.active;
  s.active = std::move(active);
}

void WarningMonitor::Forget(const std::string& vehicle_id) {
  MutexLock lock(&mu_);
  states_.erase(vehicle_id);
}

}  // namespace fleetslam
