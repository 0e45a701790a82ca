// Which frame a vehicle's trajectory and map share are in, and its merge into the map's frame when it has none
// in common with the map (seed 001 section 4.2; docs/fleet.md).
//
// The map's frame: the first vehicle registered to a map is its root. When the root is placed by GNSS, the map
// frame is the local ENU frame at the map's origin, and every vehicle placed by GNSS is in it at once. When the
// root has no GNSS, the map frame is the root's own odometry frame. A vehicle in neither case (no GNSS, or GNSS
// in a map whose root has none) lives in its own frame until merged: its share is held out of the map (no rays,
// no assembly, no boundary frames, no OctoMap, not a target of other vehicles' merges or localisation) while its
// own pose graph runs as usual. Each of its finished submaps is then matched against the finished submaps of
// the map-frame vehicles (MapMergeSearch); once two independent matches agree, the vehicle's frame is placed in
// the map (TrajectoryOptimizer::PlaceInMap) and its share joins the map, history included.
// With engine.merge.enabled false every vehicle is in the map frame once its alignment is decided (the
// behaviour before merging existed: a vehicle without GNSS maps at its odometry frame).
//
// Locking: the search runs on the vehicle's worker only, outside every lock; the status it publishes is read
// under `mu_` (a copy).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/mutex.h"
#include "core/engine/engine_types.h"
#include "core/engine/fleet_map.h"
#include "core/engine/trajectory_optimizer.h"
#include "core/engine/vehicle_pipeline.h"
#include "core/merging/map_merge_search.h"

namespace fleetslam {

class VehicleMerge {
 public:
  // `search` null: merging disabled (every vehicle joins the map frame when its alignment is decided).
  VehicleMerge(std::string vehicle_id, std::unique_ptr<MapMergeSearch> search);
  // A vehicle in the map frame from the start: restored ("saved") or localising in it ("localization").
  VehicleMerge(std::string vehicle_id, const std::string& method);
  VehicleMerge(const VehicleMerge&) = delete;
  VehicleMerge& operator=(const VehicleMerge&) = delete;

  // After a message (the vehicle's worker), before its rays go to the map: decides the vehicle's frame once its
  // world alignment (and the map root's) is decided. True when the vehicle joined the map frame after having
  // been held out with data (the caller reassembles the map: the share's history is now in it).
  bool Resolve(AlignmentState alignment, FleetMap* map) FLEETSLAM_EXCLUDES(mu_);
  // After a pose-graph step (the vehicle's worker): while the vehicle is in its own frame, tries to merge each new
  // finished submap. True when the vehicle joined the map frame in this step (the caller reassembles the map).
  bool AfterStep(const TrajectoryOptimizer::Step& step, TrajectoryOptimizer* optimizer, VehiclePipeline* pipeline,
                 FleetMap* map) FLEETSLAM_EXCLUDES(mu_);

  // Rays, boundary frames and point clouds go into the map only then.
  bool in_map_frame() const { return in_map_frame_.load(std::memory_order_acquire); }
  MergeStatusInfo Status() const FLEETSLAM_EXCLUDES(mu_);

 private:
  void Attempt(const TrajectoryOptimizer::Step& step, FleetMap* map) FLEETSLAM_EXCLUDES(mu_);
  void Join(FleetMap* map, const std::string& method) FLEETSLAM_EXCLUDES(mu_);

  const std::string vehicle_id_;
  const std::unique_ptr<MapMergeSearch> search_;  // worker only
  std::optional<int64_t> first_node_ns_;          // worker only
  int64_t newest_node_ns_ = 0;                    // worker only
  bool held_out_ = false;                         // worker only: the graph had nodes outside the map frame
  std::vector<std::shared_ptr<const Submap2d>> pending_queries_;  // worker only: finished, not yet tried
  std::atomic<bool> in_map_frame_{false};
  mutable Mutex mu_;
  MergeStatusInfo status_ FLEETSLAM_GUARDED_BY(mu_);
};

}  // namespace fleetslam
