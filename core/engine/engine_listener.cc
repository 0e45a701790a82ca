#include "core/engine/engine_listener.h"

#include <algorithm>

namespace fleetslam {

WarningLevel WarningAssessment::level() const {
  WarningLevel highest = WarningLevel::kNone;
  for (const CollisionWarning& w : warnings) highest = std::max(highest, w.level);
  return highest;
}

void ListenerSet::Add(EngineListener* listener) {
  MutexLock lock(&mu_);
  listeners_.push_back(listener);
  if (listener->WantsWarnings()) warning_listeners_.fetch_add(1);
}

void ListenerSet::Remove(EngineListener* listener) {
  MutexLock lock(&mu_);
  const auto removed = std::remove(listeners_.begin(), listeners_.end(), listener);
  if (removed != listeners_.end() && listener->WantsWarnings()) warning_listeners_.fetch_sub(1);
  listeners_.erase(removed, listeners_.end());
  const uint64_t removed_at = ++generation_;
  // Dispatches that copied the list before this removal may still be calling the listener (except the one on
  // this thread, when a listener removes itself from its own callback: waiting for it would never end).
  while (MayStillCall(removed_at)) dispatch_done_.Wait(&mu_);
}

bool ListenerSet::MayStillCall(uint64_t removed_at) const {
  for (const InFlight& d : in_flight_) {
    if (d.generation < removed_at && d.thread != std::this_thread::get_id()) return true;
  }
  return false;
}

void ListenerSet::Dispatch(const EngineEvents& events) {
  if (events.empty()) return;
  std::vector<EngineListener*> listeners;
  std::list<InFlight>::iterator mine;
  {
    MutexLock lock(&mu_);
    if (listeners_.empty()) return;
    listeners = listeners_;
    mine = in_flight_.insert(in_flight_.end(), InFlight{generation_, std::this_thread::get_id()});
  }
  for (EngineListener* l : listeners) {
    if (events.pose) l->OnPose(*events.pose);
    for (const MapEvent& m : events.maps) l->OnMap(m);
    if (events.boundaries) l->OnBoundaries(*events.boundaries);
    if (events.warnings && l->WantsWarnings()) l->OnWarnings(*events.warnings);
  }
  MutexLock lock(&mu_);
  in_flight_.erase(mine);
  dispatch_done_.NotifyAll();
}

}  // namespace fleetslam
