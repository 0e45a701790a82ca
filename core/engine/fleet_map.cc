#include "core/engine/fleet_map.h"

#include <utility>

#include "core/mapping/ray_insertion.h"

namespace fleetslam {
namespace {

WorldRegion CellsToRegion(const CellBounds& b, double res) {
  return {static_cast<double>(b.min.x) * res, static_cast<double>(b.min.y) * res,
          static_cast<double>(b.max.x + 1) * res, static_cast<double>(b.max.y + 1) * res};
}

}  // namespace

FleetMap::FleetMap(std::string map_id, const GeodeticOrigin& origin, const EngineOptions& options)
    : map_id_(std::move(map_id)),
      origin_(origin),
      grid_options_(options.grid),
      insertion_(options.insertion),
      raster_limits_(options.raster),
      has_octomap_(options.octomap_enabled),
      grid_(options.grid),
      boundaries_(options.boundary_map) {
  if (has_octomap_) octomap_ = std::make_unique<OctoMap3d>(options.octomap);
}

StatusOr<std::unique_ptr<FleetMap>> FleetMap::FromSaved(SavedMap saved, const EngineOptions& options) {
  auto m = std::make_unique<FleetMap>(saved.map_id, saved.origin, options);
  const std::string where = m->Where();
  // Not yet shared: the lock is taken only for the analysis' sake.
  WriterLock lock(&m->mu_);
  m->saved_frame_ = true;
  if (saved.grid) {
    if (saved.grid->resolution_m() != options.grid.resolution_m) {
      return FailedPrecondition(where + ": saved with grid.resolution_m " + std::to_string(saved.grid->resolution_m()) +
                                ", this server uses " + std::to_string(options.grid.resolution_m));
    }
    m->grid_ = saved.grid->Copy();
    m->base_grid_ = std::make_shared<const ProbabilityGrid>(std::move(*saved.grid));
  }
  m->boundaries_.Restore(std::move(saved.boundaries), saved.next_boundary_id);
  if (!saved.octomap_tree_data.empty()) {
    if (!options.octomap_enabled) {
      return FailedPrecondition(where + " has 3D data (OctoMap) and engine.octomap.enabled is false on this server");
    }
    if (saved.octomap_resolution_m != options.octomap.resolution_m) {
      return FailedPrecondition(where + ": its OctoMap has resolution_m " + std::to_string(saved.octomap_resolution_m) +
                                ", this server's engine.octomap.resolution_m is " +
                                std::to_string(options.octomap.resolution_m));
    }
    FLEETSLAM_RETURN_IF_ERROR(m->octomap_->Restore(saved.octomap_tree_data).WithContext(where));
  }
  return m;
}

std::optional<MapEvent> FleetMap::InsertRays(const std::vector<Ray>& rays_world) {
  if (rays_world.empty()) return std::nullopt;
  WriterLock lock(&mu_);
  const auto touched = fleetslam::InsertRays(rays_world, insertion_, &grid_);
  if (inserted_during_rebuild_) inserted_during_rebuild_->push_back(rays_world);
  if (!touched) return std::nullopt;
  return MapEvent{map_id_, CellsToRegion(*touched, grid_.resolution_m()), ++version_};
}

OctoInsertCounts FleetMap::InsertPointCloud(const Eigen::Vector3d& origin_world_m,
                                            const std::vector<Eigen::Vector3d>& points_world_m) {
  if (!has_octomap_) return {};
  WriterLock lock(&mu_);
  return octomap_->InsertPointCloud(origin_world_m, points_world_m);
}

void FleetMap::AddBoundaryFrame(const std::string& vehicle_id, const BoundaryFrameResult& frame) {
  WriterLock lock(&mu_);
  boundaries_.Add(vehicle_id, frame);
}

void FleetMap::UpdateShare(const std::string& vehicle_id, const std::vector<TrajectoryGraphNodeInput>& nodes,
                           const std::vector<std::shared_ptr<const Submap2d>>& finished,
                           const TrajectoryGraphSnapshot& snapshot) {
  WriterLock lock(&mu_);
  VehicleMapPart& part = parts_[vehicle_id];
  part.AddNodes(nodes);
  part.AddFinishedSubmaps(finished);
  part.SetSnapshot(snapshot);
}

void FleetMap::AddFrozenShare(const std::string& vehicle_id, VehicleMapPart part) {
  WriterLock lock(&mu_);
  parts_[vehicle_id] = std::move(part);
  in_map_frame_.insert(vehicle_id);
}

void FleetMap::RegisterVehicle(const std::string& vehicle_id) {
  WriterLock lock(&mu_);
  if (!root_vehicle_id_ && !saved_frame_) root_vehicle_id_ = vehicle_id;
}

FleetMap::FrameDecision FleetMap::ResolveFrame(const std::string& vehicle_id, bool gnss, std::string* method) {
  WriterLock lock(&mu_);
  if (!root_vehicle_id_ && !saved_frame_) root_vehicle_id_ = vehicle_id;
  if (root_vehicle_id_ == vehicle_id) {
    root_gnss_ = gnss;
    *method = gnss ? "gnss" : "root";
    return FrameDecision::kMapFrame;
  }
  if (!saved_frame_ && !root_gnss_) return FrameDecision::kPending;
  const bool map_is_enu = saved_frame_ || *root_gnss_;
  if (gnss && map_is_enu) {
    *method = "gnss";
    return FrameDecision::kMapFrame;
  }
  return FrameDecision::kOwnFrame;
}

void FleetMap::AdmitToMapFrame(const std::string& vehicle_id) {
  WriterLock lock(&mu_);
  in_map_frame_.insert(vehicle_id);
}

std::vector<MergeTargetSubmap> FleetMap::MergeTargets(const std::string& except_vehicle_id) const {
  std::vector<MergeTargetSubmap> out;
  ReaderLock lock(&mu_);
  for (const auto& [vehicle_id, part] : parts_) {
    if (vehicle_id == except_vehicle_id || in_map_frame_.count(vehicle_id) == 0) continue;
    for (WorldSubmap& w : part.WorldSubmaps()) out.push_back({vehicle_id, std::move(w.submap), w.T_world_submap});
  }
  return out;
}

MapEvent FleetMap::Rebuild() {
  MutexLock rebuild_lock(&rebuild_mu_);
  return RebuildLocked();
}

std::optional<MapEvent> FleetMap::RebuildWithinBudget(double max_busy_fraction) {
  MutexLock rebuild_lock(&rebuild_mu_);
  {
    ReaderLock lock(&mu_);
    const double since_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last_rebuild_end_).count();
    if (rebuilds_ > 0 && since_s * max_busy_fraction < last_rebuild_wall_s_) return std::nullopt;
  }
  return RebuildLocked();
}

MapEvent FleetMap::RebuildLocked() {
  const auto start = std::chrono::steady_clock::now();
  std::map<std::string, VehicleMapPart> parts;
  {
    WriterLock lock(&mu_);
    for (const auto& [vehicle_id, part] : parts_) {
      if (in_map_frame_.count(vehicle_id) > 0) parts.emplace(vehicle_id, part);
    }
    inserted_during_rebuild_.emplace();
  }
  ProbabilityGrid grid = base_grid_ ? base_grid_->Copy() : ProbabilityGrid(grid_options_);
  for (const auto& [vehicle_id, part] : parts) part.AddTo(insertion_, &grid);
  WriterLock lock(&mu_);
  for (const std::vector<Ray>& rays : *inserted_during_rebuild_) fleetslam::InsertRays(rays, insertion_, &grid);
  inserted_during_rebuild_.reset();
  grid_ = std::move(grid);
  ++rebuilds_;
  last_rebuild_end_ = std::chrono::steady_clock::now();
  last_rebuild_wall_s_ = std::chrono::duration<double>(last_rebuild_end_ - start).count();
  MapEvent event{map_id_, WorldRegion{}, ++version_};
  if (const auto b = grid_.KnownBounds()) event.changed_region = CellsToRegion(*b, grid_.resolution_m());
  return event;
}

std::vector<WorldSubmap> FleetMap::FinishedSubmapsOf(const std::vector<std::string>& vehicle_ids) const {
  std::vector<WorldSubmap> out;
  ReaderLock lock(&mu_);
  for (const std::string& id : vehicle_ids) {
    const auto part = parts_.find(id);
    if (part == parts_.end() || in_map_frame_.count(id) == 0) continue;
    for (WorldSubmap& w : part->second.WorldSubmaps()) out.push_back(std::move(w));
  }
  return out;
}

StatusOr<GridRaster> FleetMap::Raster(const std::optional<WorldRegion>& region, double resolution_m) const {
  ReaderLock lock(&mu_);
  return Rasterize(grid_, region, resolution_m, raster_limits_);
}

std::vector<FusedBoundary> FleetMap::Boundaries(const std::optional<WorldRegion>& region) const {
  ReaderLock lock(&mu_);
  return boundaries_.Query(region);
}

StatusOr<std::string> FleetMap::ExportOctoMap() const {
  if (!has_octomap_) return FailedPrecondition("3D mapping is disabled (engine.octomap.enabled)");
  ReaderLock lock(&mu_);
  if (octomap_->empty()) return FailedPrecondition(Where() + " has no 3D data yet (point clouds)");
  return octomap_->WriteBinary();
}

MapStatusInfo FleetMap::Status() const {
  ReaderLock lock(&mu_);
  MapStatusInfo info;
  info.map_id = map_id_;
  info.origin = origin_;
  info.resolution_m = grid_.resolution_m();
  info.tiles = grid_.tile_count();
  info.memory_bytes = grid_.MemoryBytes();
  if (const auto b = grid_.KnownBounds()) info.extent = CellsToRegion(*b, grid_.resolution_m());
  info.rebuilds = rebuilds_;
  info.last_rebuild_wall_s = last_rebuild_wall_s_;
  if (octomap_) {
    info.octomap_nodes = octomap_->node_count();
    info.octomap_memory_bytes = octomap_->MemoryBytes();
  }
  return info;
}

FleetMap::Capture FleetMap::CaptureState() const {
  Capture capture;
  SavedMap& saved = capture.map;
  saved.map_id = map_id_;
  saved.origin = origin_;
  ReaderLock lock(&mu_);
  // A vehicle still in its own frame has no place in the map yet (vehicle_merge.h).
  for (const auto& [vehicle_id, part] : parts_) {
    if (in_map_frame_.count(vehicle_id) == 0) continue;
    capture.shares[vehicle_id] = {part.WorldSubmaps(), part.WorldRecentNodes()};
  }
  if (parts_.empty() && grid_.tile_count() > 0) saved.grid = grid_.Copy();
  saved.boundaries = boundaries_.lines();
  saved.next_boundary_id = boundaries_.next_id();
  if (octomap_ && !octomap_->empty()) {
    saved.octomap_tree_data = octomap_->WriteTreeData();
    saved.octomap_resolution_m = octomap_->resolution_m();
  }
  return capture;
}

}  // namespace fleetslam
