// Events the engine publishes while it processes data, and the set of listeners that receive them.
#pragma once

#include <atomic>
#include <cstdint>
#include <list>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/boundaries/road_boundary_tracker.h"
#include "core/common/mutex.h"
#include "core/engine/merged_view_types.h"
#include "core/io/tum_trajectory.h"
#include "core/mapping/grid_raster.h"

namespace fleetslam {

struct PoseEvent {
  std::string vehicle_id;
  StampedPose2d pose;
  uint64_t last_processed_seq = 0;
};
struct BoundaryEvent {
  std::string vehicle_id;
  BoundaryFrameResult frame;
};
struct MapEvent {
  std::string map_id;
  WorldRegion changed_region;
  uint64_t map_version = 0;
};

// The collision warnings of one ego (collision_warning.h), assessed every engine.merged_view.warning_interval_s
// of its data time while a listener wants them (EngineListener::WantsWarnings).
struct WarningAssessment {
  std::vector<CollisionWarning> warnings;  // soonest first; object_index indexes `objects`
  std::vector<MergedObject> objects;       // the assessed objects, in the ego's frame at the event's stamp
  WarningLevel level() const;              // the highest of the warnings' levels (kNone without any)
};
struct WarningEvent {
  std::string ego_vehicle_id;
  std::string map_id;
  int64_t stamp_ns = 0;  // the ego's latest stamp: the views' stamp
  // From the merged view of the ego's map (every vehicle in its frame): what the fleet sees.
  WarningAssessment cooperative;
  // From the ego's own radars alone: what it would know without the fleet (the no-cooperation baseline).
  WarningAssessment own_sensors;
  // Whether the cooperative warnings at CAUTION or above (by source, object and level) differ from this ego's
  // previous event's: a warning arose, changed level, or cleared.
  bool changed = false;
};

// Receives events from worker threads (several at once, for different vehicles; one vehicle's events arrive in
// processing order). Implementations must return quickly; they are called with no engine lock held, so they
// may query the engine.
class EngineListener {
 public:
  virtual ~EngineListener() = default;
  virtual void OnPose(const PoseEvent& event) = 0;
  virtual void OnMap(const MapEvent& event) = 0;
  // A road-boundary frame of a vehicle (engine.road_boundaries.frame_interval_s apart).
  virtual void OnBoundaries(const BoundaryEvent& /*event*/) {}
  // Warnings are assessed only while some listener wants them (the assessment costs a merged view per ego and
  // interval); asked once, when the listener is added.
  virtual bool WantsWarnings() const { return false; }
  virtual void OnWarnings(const WarningEvent& /*event*/) {}
};

// What one processing step has to tell the listeners.
struct EngineEvents {
  std::optional<PoseEvent> pose;
  std::vector<MapEvent> maps;
  std::optional<BoundaryEvent> boundaries;
  std::optional<WarningEvent> warnings;
  bool empty() const { return !pose && maps.empty() && !boundaries && !warnings; }
};

// The registered listeners. Dispatch calls them without holding the set's lock (workers of different vehicles
// dispatch concurrently, and a listener may call back into the engine); Remove returns only once no dispatch
// that could still reach the removed listener is running on another thread, so the caller may destroy it
// right after. A listener may remove itself from within its own callback; the dispatch on that thread may
// still hand it the rest of that step's events.
class ListenerSet {
 public:
  void Add(EngineListener* listener) FLEETSLAM_EXCLUDES(mu_);
  void Remove(EngineListener* listener) FLEETSLAM_EXCLUDES(mu_);
  void Dispatch(const EngineEvents& events) FLEETSLAM_EXCLUDES(mu_);
  // Whether a listener that wants warnings is registered.
  bool WantsWarnings() const { return warning_listeners_.load(std::memory_order_relaxed) > 0; }

 private:
  // Whether a dispatch on another thread that started before removal `removed_at` is still running.
  bool MayStillCall(uint64_t removed_at) const FLEETSLAM_REQUIRES(mu_);

  mutable Mutex mu_;
  CondVar dispatch_done_;
  std::vector<EngineListener*> listeners_ FLEETSLAM_GUARDED_BY(mu_);
  std::atomic<int> warning_listeners_{0};
  // Removals so far; a dispatch started at generation g may still call listeners removed after g.
  uint64_t generation_ FLEETSLAM_GUARDED_BY(mu_) = 0;
  struct InFlight {
    uint64_t generation;
    std::thread::id thread;
  };
  std::list<InFlight> in_flight_ FLEETSLAM_GUARDED_BY(mu_);
};

}  // namespace fleetslam
