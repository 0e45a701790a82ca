// One map of the fleet: its global grid, each vehicle's share of it as submaps at their solved poses
// (map_assembly.h), the road boundaries fused over its vehicles, and its OctoMap. It owns its lock: writers
// are the vehicles' workers (insertion, boundary frames, shares after solves); readers are queries.
//
// Assembly (Rebuild) reads the shares under the lock, builds the new grid without it and swaps it in, so
// queries never wait for an assembly; rays inserted meanwhile are replayed onto the new grid before the swap
// (the same grid as if the assembly had happened at once when it started).
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/boundaries/boundary_map.h"
#include "core/common/mutex.h"
#include "core/common/status.h"
#include "core/engine/engine_listener.h"
#include "core/engine/engine_options.h"
#include "core/engine/engine_state.h"
#include "core/engine/engine_types.h"
#include "core/engine/map_assembly.h"
#include "core/mapping/octo_map_3d.h"
#include "core/mapping/probability_grid.h"
#include "core/merging/map_merge_search.h"

namespace fleetslam {

class FleetMap {
 public:
  FleetMap(std::string map_id, const GeodeticOrigin& origin, const EngineOptions& options);
  // A saved map (engine_state.h), before any vehicle shares it. FAILED_PRECONDITION when it does not fit
  // `options` (names the setting), INVALID_ARGUMENT for inconsistent OctoMap data.
  static StatusOr<std::unique_ptr<FleetMap>> FromSaved(SavedMap saved, const EngineOptions& options);
  FleetMap(const FleetMap&) = delete;
  FleetMap& operator=(const FleetMap&) = delete;

  const std::string& map_id() const { return map_id_; }
  const GeodeticOrigin& origin() const { return origin_; }

  // Casts rays (world frame) into the grid; the changed region, nullopt when nothing changed.
  std::optional<MapEvent> InsertRays(const std::vector<Ray>& rays_world) FLEETSLAM_EXCLUDES(mu_);
  // Casts a point cloud (world frame) into the OctoMap; zero counts when 3D mapping is disabled.
  OctoInsertCounts InsertPointCloud(const Eigen::Vector3d& origin_world_m,
                                    const std::vector<Eigen::Vector3d>& points_world_m) FLEETSLAM_EXCLUDES(mu_);
  bool has_octomap() const { return has_octomap_; }
  void AddBoundaryFrame(const std::string& vehicle_id, const BoundaryFrameResult& frame) FLEETSLAM_EXCLUDES(mu_);

  // The map's frame (vehicle_merge.h): the first vehicle registered is the map's root. A saved map's frame is
  // its own (restored shares are in it), taken to be the ENU frame at its origin.
  void RegisterVehicle(const std::string& vehicle_id) FLEETSLAM_EXCLUDES(mu_);
  enum class FrameDecision { kPending, kMapFrame, kOwnFrame };
  // Once the vehicle's world alignment is decided (`gnss`: placed by GNSS fixes): whether it is in the map
  // frame (the method in *method: "root", "gnss"), in its own frame, or must wait for the root's decision.
  FrameDecision ResolveFrame(const std::string& vehicle_id, bool gnss, std::string* method) FLEETSLAM_EXCLUDES(mu_);
  // The vehicle's share joins the map: assembly, merge targets, localisation's prior map and saved states
  // leave out the shares of vehicles not (yet) in the map frame.
  void AdmitToMapFrame(const std::string& vehicle_id) FLEETSLAM_EXCLUDES(mu_);
  // The finished submaps of every map-frame vehicle but `except_vehicle_id`, at their solved poses.
  std::vector<MergeTargetSubmap> MergeTargets(const std::string& except_vehicle_id) const FLEETSLAM_EXCLUDES(mu_);

  // A vehicle's share after a pose-graph step: its new nodes and finished submaps, placed by `snapshot`.
  void UpdateShare(const std::string& vehicle_id, const std::vector<TrajectoryGraphNodeInput>& nodes,
                   const std::vector<std::shared_ptr<const Submap2d>>& finished,
                   const TrajectoryGraphSnapshot& snapshot) FLEETSLAM_EXCLUDES(mu_);
  // A restored vehicle's share, fixed at its saved poses.
  void AddFrozenShare(const std::string& vehicle_id, VehicleMapPart part) FLEETSLAM_EXCLUDES(mu_);
  // Assembles the grid from every vehicle's share (in vehicle-id order) on the restored base grid, if any.
  MapEvent Rebuild() FLEETSLAM_EXCLUDES(mu_, rebuild_mu_);
  // The same, unless the time since the last assembly is less than its duration / `max_busy_fraction` (wall
  // clock), so that assembling takes at most about that share of a worker; nullopt then. An assembly running
  // meanwhile (another vehicle's) is waited for and counts.
  std::optional<MapEvent> RebuildWithinBudget(double max_busy_fraction) FLEETSLAM_EXCLUDES(mu_, rebuild_mu_);

  // The finished submaps of these vehicles' shares at their solved poses (localisation's prior map).
  std::vector<WorldSubmap> FinishedSubmapsOf(const std::vector<std::string>& vehicle_ids) const
      FLEETSLAM_EXCLUDES(mu_);
  StatusOr<GridRaster> Raster(const std::optional<WorldRegion>& region, double resolution_m) const
      FLEETSLAM_EXCLUDES(mu_);
  std::vector<FusedBoundary> Boundaries(const std::optional<WorldRegion>& region) const FLEETSLAM_EXCLUDES(mu_);
  // The OctoMap as a `.bt` file; FAILED_PRECONDITION when disabled or without 3D data.
  StatusOr<std::string> ExportOctoMap() const FLEETSLAM_EXCLUDES(mu_);
  MapStatusInfo Status() const FLEETSLAM_EXCLUDES(mu_);

  // What a saved state keeps of the map, and each vehicle's share (by vehicle id) as submaps and nodes.
  struct Capture {
    SavedMap map;
    std::map<std::string, std::pair<std::vector<WorldSubmap>, std::vector<WorldNodeRays>>> shares;
  };
  Capture CaptureState() const FLEETSLAM_EXCLUDES(mu_);

 private:
  std::string Where() const { return "map \"" + map_id_ + "\""; }
  MapEvent RebuildLocked() FLEETSLAM_REQUIRES(rebuild_mu_) FLEETSLAM_EXCLUDES(mu_);

  const std::string map_id_;
  const GeodeticOrigin origin_;
  const ProbabilityGridOptions grid_options_;
  const RayInsertionOptions insertion_;
  const RasterLimits raster_limits_;
  const bool has_octomap_;
  // A restored grid that cannot be reassembled from submaps (saved with the pose graph disabled): assembly
  // starts from it. Set at restore, then never changed.
  std::shared_ptr<const ProbabilityGrid> base_grid_;

  Mutex rebuild_mu_ FLEETSLAM_ACQUIRED_BEFORE(mu_);  // one assembly at a time
  mutable SharedMutex mu_;
  ProbabilityGrid grid_ FLEETSLAM_GUARDED_BY(mu_);
  uint64_t version_ FLEETSLAM_GUARDED_BY(mu_) = 0;
  BoundaryMap boundaries_ FLEETSLAM_GUARDED_BY(mu_);
  // By vehicle id (sorted: assembly is deterministic).
  std::map<std::string, VehicleMapPart> parts_ FLEETSLAM_GUARDED_BY(mu_);
  std::optional<std::string> root_vehicle_id_ FLEETSLAM_GUARDED_BY(mu_);
  std::optional<bool> root_gnss_ FLEETSLAM_GUARDED_BY(mu_);  // decided once the root's alignment is
  bool saved_frame_ FLEETSLAM_GUARDED_BY(mu_) = false;        // restored from a saved state
  std::set<std::string> in_map_frame_ FLEETSLAM_GUARDED_BY(mu_);
  // While an assembly is being built: the rays inserted since it read the shares, replayed before the swap.
  std::optional<std::vector<std::vector<Ray>>> inserted_during_rebuild_ FLEETSLAM_GUARDED_BY(mu_);
  uint64_t rebuilds_ FLEETSLAM_GUARDED_BY(mu_) = 0;
  double last_rebuild_wall_s_ FLEETSLAM_GUARDED_BY(mu_) = 0.0;
  std::chrono::steady_clock::time_point last_rebuild_end_ FLEETSLAM_GUARDED_BY(mu_);
  std::unique_ptr<OctoMap3d> octomap_ FLEETSLAM_PT_GUARDED_BY(mu_);  // null when engine.octomap.enabled is false
};

}  // namespace fleetslam
