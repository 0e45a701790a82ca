#include "core/engine/vehicle_pipeline.h"

#include <utility>
#include <variant>

namespace fleetslam {

VehiclePipeline::VehiclePipeline(const VehicleDescription& vehicle, TrajectoryBuilder builder,
                                 const EngineOptions& options)
    : vehicle_id_(vehicle.vehicle_id),
      localization_(vehicle.mode == SessionMode::kLocalization),
      road_boundaries_enabled_(options.road_boundaries_enabled),
      octomap_enabled_(options.octomap_enabled),
      builder_(std::move(builder)),
      live_grid_(options.live_grid),
      boundary_tracker_(options.road_boundaries) {}

PipelineStep VehiclePipeline::Process(const SensorMessage& message) {
  PipelineStep step;
  MutexLock lock(&mu_);
  step.rays_world = builder_.AddMessage(message);
  step.pose = builder_.CurrentPose();
  step.boundaries = UpdateSurroundings(step.rays_world);
  // Until the world alignment is decided the pose is in the odometry frame, not the map's (the builder holds
  // its radar rays back then; clouds, being large, are not kept but counted).
  if (std::holds_alternative<PointCloud>(message.payload) && octomap_enabled_ && !localization_) {
    step.map_cloud = builder_.alignment().state() != AlignmentState::kWaiting;
    if (!step.map_cloud) ++point_cloud_map_.clouds_waiting_for_alignment;
  }
  return step;
}

std::optional<BoundaryFrameResult> VehiclePipeline::UpdateSurroundings(const std::vector<Ray>& rays_world) {
  if (rays_world.empty()) return std::nullopt;
  const std::optional<StampedPose2d> node = builder_.LatestNode();
  if (!node) return std::nullopt;
  // The live grid and the tracker work in the continuous (unoptimised) frame of LatestNode(): a solve that
  // moves the trajectory must not smear the window. Their output is moved into the optimised world frame.
  const Rigid2d T_world_continuous = builder_.T_world_continuous();
  const Rigid2d T_continuous_world = T_world_continuous.inverse();
  std::vector<Ray> rays_continuous = rays_world;
  for (Ray& r : rays_continuous) {
    r.origin_m = T_continuous_world * r.origin_m;
    r.hit_m = T_continuous_world * r.hit_m;
  }
  live_grid_.Update(node->stamp_ns, node->T_world_vehicle.translation(), rays_continuous);
  ++live_grid_updates_;
  if (!road_boundaries_enabled_) return std::nullopt;
  auto frame = boundary_tracker_.AddNode(*node, live_grid_);
  if (!frame) return std::nullopt;
  frame->T_world_vehicle = T_world_continuous * frame->T_world_vehicle;
  for (BoundaryEstimate& b : frame->boundaries) {
    for (Eigen::Vector2d& p : b.points_world) p = T_world_continuous * p;
  }
  latest_boundaries_ = *frame;
  return frame;
}

std::vector<Ray> VehiclePipeline::Flush() {
  MutexLock lock(&mu_);
  return builder_.Flush();
}

void VehiclePipeline::CountCloudInserted(const OctoInsertCounts& counts) {
  MutexLock lock(&mu_);
  ++point_cloud_map_.clouds_inserted;
  point_cloud_map_.points_inserted += counts.points_inserted;
  point_cloud_map_.points_out_of_bounds += counts.points_out_of_bounds;
}

AlignmentState VehiclePipeline::alignment_state() const {
  MutexLock lock(&mu_);
  return builder_.alignment().state();
}

GraphInput VehiclePipeline::TakeGraphInput() {
  MutexLock lock(&mu_);
  GraphInput input;
  input.nodes = builder_.TakeGraphNodes();
  input.finished = builder_.TakeFinishedSubmaps();
  input.T_world_local = builder_.GraphWorldFromLocal();
  return input;
}

void VehiclePipeline::SetGraphSnapshot(const TrajectoryGraphSnapshot& snapshot) {
  MutexLock lock(&mu_);
  builder_.SetGraphSnapshot(snapshot);
}

void VehiclePipeline::Publish(std::optional<uint64_t> seq) {
  auto view = std::make_shared<VehicleView>();
  {
    MutexLock lock(&mu_);
    if (seq) last_processed_seq_ = *seq;
    view->pose = builder_.CurrentPose();
    view->last_processed_seq = last_processed_seq_;
    view->optimized = builder_.optimized();
    view->builder = builder_.counters();
    view->local_slam = builder_.local_slam_counters();
    view->boundaries = boundary_tracker_.counters();
    view->point_cloud_map = point_cloud_map_;
    view->world_alignment = AlignmentStateName(builder_.alignment().state());
    view->distance_travelled_m = builder_.distance_travelled_m();
    view->motion = builder_.CurrentMotion();
    if (published_grid_updates_ != live_grid_updates_) {  // a radar cycle changed the grid: copied once
      published_grid_ = std::make_shared<const LiveGridWindow>(live_grid_.Window());
      published_grid_updates_ = live_grid_updates_;
    }
    view->live_grid = published_grid_;
    view->T_world_grid = builder_.T_world_continuous();  // the live grid is kept in the continuous frame
    view->objects = builder_.objects();
  }
  MutexLock lock(&view_mu_);
  view_ = std::move(view);
}

std::shared_ptr<const VehicleView> VehiclePipeline::view() const {
  MutexLock lock(&view_mu_);
  return view_;
}

std::vector<StampedPose2d> VehiclePipeline::Trajectory(bool* optimized) const {
  MutexLock lock(&mu_);
  if (optimized) *optimized = builder_.optimized();
  return builder_.trajectory();
}

std::vector<WorldObject> VehiclePipeline::Objects() const {
  MutexLock lock(&mu_);
  return builder_.objects();
}

std::optional<VehicleSurroundings> VehiclePipeline::Surroundings() const {
  const std::shared_ptr<const VehicleView> v = view();
  if (!v || v->last_processed_seq == 0) return std::nullopt;
  return VehicleSurroundings{v->pose, v->motion, v->live_grid, v->T_world_grid, v->objects};
}

StatusOr<GridRaster> VehiclePipeline::LiveRaster() const {
  MutexLock lock(&mu_);
  if (live_grid_.stamp_ns() == 0) {
    return FailedPrecondition("vehicle \"" + vehicle_id_ + "\" has inserted no radar data into its live grid yet");
  }
  return live_grid_.Raster();
}

std::optional<BoundaryFrameResult> VehiclePipeline::LatestBoundaries() const {
  MutexLock lock(&mu_);
  return latest_boundaries_;
}

TrajectoryRecord VehiclePipeline::Record() const {
  MutexLock lock(&mu_);
  TrajectoryRecord record;
  record.trajectory = builder_.trajectory();
  record.optimized = builder_.optimized();
  record.scans_processed = builder_.counters().scans;
  record.detections_inserted = builder_.counters().detections_inserted;
  record.distance_travelled_m = builder_.distance_travelled_m();
  return record;
}

}  // namespace fleetslam
