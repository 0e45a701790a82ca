#include "core/engine/trajectory_builder.h"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

#include "core/common/math.h"
#include "core/common/time.h"

namespace fleetslam {

double RadarLongitudinalSpreadM(const SensorRig& rig) {
  if (rig.radars.empty()) return 0.0;
  double min_x = rig.radars.front().T_vehicle_sensor.translation().x(), max_x = min_x;
  for (const RadarMount& m : rig.radars) {
    min_x = std::min(min_x, m.T_vehicle_sensor.translation().x());
    max_x = std::max(max_x, m.T_vehicle_sensor.translation().x());
  }
  return max_x - min_x;
}
namespace {

// The covariance of (x, y, v_x, v_y) in axes rotated by R: blockdiag(R, R) P blockdiag(R, R)^T.
Eigen::Matrix4d RotateStateCovariance(const Eigen::Matrix2d& R, const Eigen::Matrix4d& P) {
  Eigen::Matrix4d R4 = Eigen::Matrix4d::Zero();
  R4.topLeftCorner<2, 2>() = R4.bottomRightCorner<2, 2>() = R;
  return R4 * P * R4.transpose();
}

}  // namespace

bool TrajectoryBuilderOptions::IsValid(std::string* error) const {
  std::string e;
  if (!frontend.IsValid(&e)) {
    *error = "frontend: " + e;
    return false;
  }
  if (!ekf.IsValid(&e)) {
    *error = "ekf: " + e;
    return false;
  }
  if (!(max_cycle_span_s > 0.0 && max_cycle_span_s <= 1.0)) {
    *error = "max_cycle_span_s: must be in (0, 1]";
    return false;
  }
  if (!(doppler_yaw_rate_min_radar_spread_m >= 0.0)) {
    *error = "doppler_yaw_rate_min_radar_spread_m: must be >= 0";
    return false;
  }
  if (!alignment.IsValid(&e)) {
    *error = "alignment: " + e;
    return false;
  }
  if (!local_slam.IsValid(&e)) {
    *error = "local_slam." + e;
    return false;
  }
  if (max_cycle_span_s > ekf.replay_window_s) {
    *error = "max_cycle_span_s: must not exceed ekf.replay_window_s (a cycle's ego-velocity arrives that late)";
    return false;
  }
  return true;
}

StatusOr<TrajectoryBuilder> TrajectoryBuilder::Create(const VehicleDescription& vehicle,
                                                      const TrajectoryBuilderOptions& options,
                                                      const std::optional<GeodeticPoint>& world_origin,
                                                      const RayInsertionOptions& insertion) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgument("trajectory builder options: " + error);
  auto frontend = RadarFrontend::Create(vehicle.rig, options.frontend);
  FLEETSLAM_RETURN_IF_ERROR(frontend.status());
  CtraEkfOptions ekf_options = options.ekf;
  ekf_options.radar_yaw_rate_with_gyro = RadarLongitudinalSpreadM(vehicle.rig) >= options.doppler_yaw_rate_min_radar_spread_m;
  auto ekf = CtraEkf::Create(ekf_options, vehicle.rig.gnss_antenna_vehicle_m.head<2>());
  FLEETSLAM_RETURN_IF_ERROR(ekf.status());
  std::optional<LocalEnuConverter> enu;
  if (world_origin) {
    auto converter = LocalEnuConverter::Create(*world_origin);
    FLEETSLAM_RETURN_IF_ERROR(converter.status());
    enu = std::move(*converter);
  }
  std::unique_ptr<LocalSlam> local_slam;
  if (options.local_slam.enabled) {
    auto created = LocalSlam::Create(options.local_slam, insertion);
    FLEETSLAM_RETURN_IF_ERROR(created.status());
    local_slam = std::move(*created);
  }
  TrajectoryBuilder builder(vehicle, options, std::move(*frontend), std::move(*ekf), std::move(enu));
  builder.local_slam_ = std::move(local_slam);
  for (const PointCloudMount& mount : vehicle.rig.point_clouds) {
    if (!mount.synthetic_scan) continue;
    auto scanner = SyntheticScanner::Create(*mount.synthetic_scan);
    if (!scanner.ok()) return InvalidArgument("vehicle.rig.point_clouds " + mount.sensor_id + ": " + scanner.status().message());
    builder.synthetic_.push_back({mount.sensor_id, mount.T_vehicle_sensor, std::move(*scanner), 0});
  }
  return builder;
}

TrajectoryBuilder::TrajectoryBuilder(const VehicleDescription& vehicle, const TrajectoryBuilderOptions& options,
                                     RadarFrontend frontend, CtraEkf ekf, std::optional<LocalEnuConverter> enu)
    : vehicle_(vehicle),
      options_(options),
      frontend_(std::move(frontend)),
      ekf_(std::move(ekf)),
      enu_(std::move(enu)),
      alignment_([&] {
        GnssAlignmentOptions a = options.alignment;
        a.enabled = a.enabled && enu_.has_value();
        return a;
      }()) {}

void TrajectoryBuilder::CountEkf(const StatusOr<UpdateOutcome>& outcome) {
  if (!outcome.ok()) {
    ++counters_.ekf_refused;
  } else if (*outcome == UpdateOutcome::kRejectedByGate) {
    ++counters_.ekf_gated;
  }
}

std::vector<Ray> TrajectoryBuilder::AddMessage(const SensorMessage& message) {
  latest_stamp_ns_ = std::max(latest_stamp_ns_, message.stamp_ns);
  const AlignmentState before = alignment_.state();
  alignment_.Observe(message.stamp_ns);
  std::vector<Ray> rays = std::visit(
      [&](const auto& payload) -> std::vector<Ray> {
        using T = std::decay_t<decltype(payload)>;
        if constexpr (std::is_same_v<T, RadarScan>) {
          ++counters_.scans;
          std::vector<Ray> cycle_rays;
          const bool same_radar =
              std::any_of(open_cycle_.begin(), open_cycle_.end(),
                          [&](const RadarScan& s) { return s.sensor_id == payload.sensor_id; });
          if (!open_cycle_.empty() &&
              (same_radar || NanosToSeconds(message.stamp_ns - open_cycle_stamps_ns_.front()) > options_.max_cycle_span_s)) {
            cycle_rays = ProcessCycle();
            std::vector<Ray> synthetic_rays = InsertPendingSynthetic();
            cycle_rays.insert(cycle_rays.end(), synthetic_rays.begin(), synthetic_rays.end());
          }
          open_cycle_.push_back(payload);
          open_cycle_stamps_ns_.push_back(message.stamp_ns);
          return cycle_rays;
        } else if constexpr (std::is_same_v<T, WheelSpeed>) {
          ++counters_.wheel_speeds;
          last_wheel_speed_ns_ = std::max(last_wheel_speed_ns_, message.stamp_ns);
          CountEkf(ekf_.AddWheelSpeed(message.stamp_ns, payload));
        } else if constexpr (std::is_same_v<T, Imu>) {
          ++counters_.imus;
          CountEkf(ekf_.AddImu(message.stamp_ns, payload));
        } else if constexpr (std::is_same_v<T, GnssFix>) {
          ++counters_.gnss_fixes;
          AddGnss(message.stamp_ns, payload);
        } else {
          return AddPointCloud(message.stamp_ns, payload);
        }
        return {};
      },
      message.payload);
  // A radar cycle normally closes with the next radar scan, within a radar period. After a pause of the radars
  // it is processed by the first other message half the EKF's history later, while its pose can still be
  // looked up (later, EkfPoseAt would have to take the filter's latest state, metres away).
  if (!open_cycle_.empty() && !std::holds_alternative<RadarScan>(message.payload) &&
      NanosToSeconds(message.stamp_ns - open_cycle_stamps_ns_.front()) > 0.5 * options_.ekf.history_s) {
    std::vector<Ray> cycle_rays = ProcessCycle();
    rays.insert(rays.end(), cycle_rays.begin(), cycle_rays.end());
    cycle_rays = InsertPendingSynthetic();
    rays.insert(rays.end(), cycle_rays.begin(), cycle_rays.end());
  }
  if (before == AlignmentState::kWaiting && alignment_.state() != AlignmentState::kWaiting) ReleasePending(&rays);
  return rays;
}

std::vector<Ray> TrajectoryBuilder::Flush() {
  std::vector<Ray> rays = open_cycle_.empty() ? std::vector<Ray>{} : ProcessCycle();
  std::vector<Ray> synthetic_rays = InsertPendingSynthetic();
  rays.insert(rays.end(), synthetic_rays.begin(), synthetic_rays.end());
  if (local_slam_) {  // the cycles short of a full scan become the last node
    if (std::optional<LocalSlamNode> node = local_slam_->Flush()) AddGraphNode(std::move(*node));
    // The trajectory ends: its active submaps are finished with the last node not yet taken, or on their own.
    for (auto& submap : local_slam_->FinishSubmaps()) {
      if (!graph_nodes_out_.empty()) graph_nodes_out_.back().node.finished.push_back(std::move(submap));
      else finished_submaps_out_.push_back(std::move(submap));
    }
  }
  if (alignment_.state() == AlignmentState::kWaiting) {
    alignment_.GiveUp();
    ReleasePending(&rays);
  }
  return rays;
}

void TrajectoryBuilder::AddGnss(int64_t stamp_ns, const GnssFix& fix) {
  if (!enu_ || fix.fix_type == GnssFixType::kNone) return;
  const Eigen::Vector2d antenna_world_m =
      enu_->ToEnu(GeodeticPoint{fix.latitude_deg, fix.longitude_deg, fix.altitude_m}).head<2>();
  const double stddev_m =
      fix.horizontal_accuracy_m > 0.0 ? fix.horizontal_accuracy_m : options_.ekf.gnss_default_stddev_m;
  if (local_slam_) {  // a position prior of the next node; fixes beyond the EKF's history can no longer be placed
    const int64_t horizon_ns = stamp_ns - SecondsToNanos(options_.ekf.history_s);
    pending_fixes_.erase(std::remove_if(pending_fixes_.begin(), pending_fixes_.end(),
                                        [&](const PendingFix& f) { return f.stamp_ns < horizon_ns; }),
                         pending_fixes_.end());
    pending_fixes_.push_back({stamp_ns, antenna_world_m, stddev_m});
  }
  if (alignment_.state() != AlignmentState::kWaiting) return;
  const auto estimate = ekf_.EstimateAt(stamp_ns);
  if (!estimate.ok()) return;  // no odometry yet at the fix time
  const Eigen::Vector2d antenna_odom_m =
      T_local_ekf_ * estimate->T_world_vehicle() * vehicle_.rig.gnss_antenna_vehicle_m.head<2>();
  alignment_.AddFix(stamp_ns, antenna_world_m, stddev_m, antenna_odom_m);
}

void TrajectoryBuilder::AddGraphNode(LocalSlamNode node) {
  TrajectoryGraphNodeInput input;
  if (!node_stamps_ns_.empty()) {
    const auto motion = ekf_.RelativeMotion(node_stamps_ns_.back(), node.stamp_ns);
    if (motion.ok()) input.odometry = *motion;
  }
  // Fixes up to the node's time: the antenna at the fix time in the node frame, through the EKF's motion.
  const auto at_node = ekf_.EstimateAt(node.stamp_ns);
  std::vector<PendingFix> later;
  for (const PendingFix& fix : pending_fixes_) {
    if (fix.stamp_ns > node.stamp_ns) {
      later.push_back(fix);
      continue;
    }
    const auto at_fix = ekf_.EstimateAt(fix.stamp_ns);
    if (!at_node.ok() || !at_fix.ok()) continue;  // beyond the filter's history: dropped
    TrajectoryGraphNodeInput::GnssPrior prior;
    prior.p_world_antenna_m = fix.antenna_world_m;
    prior.p_node_antenna_m = at_node->T_world_vehicle().inverse() * at_fix->T_world_vehicle() *
                             vehicle_.rig.gnss_antenna_vehicle_m.head<2>();
    prior.stddev_m = fix.stddev_m;
    input.gnss.push_back(prior);
  }
  pending_fixes_ = std::move(later);
  node_T_local_.push_back(node.T_local_node);
  node_stamps_ns_.push_back(node.stamp_ns);
  input.node = std::move(node);
  graph_nodes_out_.push_back(std::move(input));
}

std::vector<std::shared_ptr<const Submap2d>> TrajectoryBuilder::TakeFinishedSubmaps() {
  std::vector<std::shared_ptr<const Submap2d>> out = std::move(finished_submaps_out_);
  finished_submaps_out_.clear();
  return out;
}

std::vector<TrajectoryGraphNodeInput> TrajectoryBuilder::TakeGraphNodes() {
  std::vector<TrajectoryGraphNodeInput> out = std::move(graph_nodes_out_);
  graph_nodes_out_.clear();
  return out;
}

std::optional<Rigid2d> TrajectoryBuilder::GraphWorldFromLocal() const {
  if (alignment_.state() == AlignmentState::kWaiting) return std::nullopt;
  return alignment_.T_world_odom();
}

void TrajectoryBuilder::SetGraphSnapshot(TrajectoryGraphSnapshot snapshot) { snapshot_ = std::move(snapshot); }

Rigid2d TrajectoryBuilder::T_world_continuous() const { return T_world_local() * alignment_.T_world_odom().inverse(); }

Rigid2d TrajectoryBuilder::T_world_local() const {
  return snapshot_.optimizations > 0 ? snapshot_.T_world_local : alignment_.T_world_odom();
}

void TrajectoryBuilder::ReleasePending(std::vector<Ray>* rays) {
  const Rigid2d& T = alignment_.T_world_odom();
  for (Ray r : pending_rays_odom_) {
    r.origin_m = T * r.origin_m;
    r.hit_m = T * r.hit_m;
    rays->push_back(r);
  }
  counters_.detections_inserted += pending_rays_odom_.size() - synthetic_rays_held_back_;
  synthetic_rays_held_back_ = 0;
  pending_rays_odom_.clear();
  pending_rays_odom_.shrink_to_fit();
}

std::optional<EgoVelocity> TrajectoryBuilder::EkfVelocityAt(int64_t stamp_ns) const {
  const auto estimate = ekf_.EstimateAt(stamp_ns);
  if (!estimate.ok()) return std::nullopt;
  EgoVelocity v;
  v.velocity_vehicle_mps = Eigen::Vector2d(estimate->x(ctra::kVx), estimate->x(ctra::kVy));
  v.yaw_rate_radps = estimate->x(ctra::kW);
  return v;
}

StampedPose2d TrajectoryBuilder::EkfPoseAt(int64_t stamp_ns) const {
  if (const auto estimate = ekf_.EstimateAt(stamp_ns); estimate.ok()) return {stamp_ns, estimate->T_world_vehicle()};
  // Outside the filter's reach (no motion message yet, or beyond its extrapolation limit): its latest state.
  if (const auto latest = ekf_.latest_stamp_ns()) {
    if (const auto estimate = ekf_.EstimateAt(*latest); estimate.ok()) return {*latest, estimate->T_world_vehicle()};
  }
  if (trajectory_odom_.empty()) return {stamp_ns, Rigid2d::Identity()};
  StampedPose2d last = trajectory_odom_.back();  // corrected: undo the correction to stay in the EKF's frame
  last.T_world_vehicle = T_local_ekf_.inverse() * last.T_world_vehicle;
  return last;
}

std::vector<Ray> TrajectoryBuilder::ProcessCycle() {
  std::vector<StampedRadarScan> scans;
  scans.reserve(open_cycle_.size());
  for (size_t i = 0; i < open_cycle_.size(); ++i) scans.push_back({open_cycle_stamps_ns_[i], &open_cycle_[i]});
  // The EKF's motion: the labels under the odometry split, and the check of the Doppler fit while wheel speed
  // is being fused (without wheel speed it is mostly the Doppler fits themselves).
  const int64_t cycle_ns = open_cycle_stamps_ns_.front();
  const bool odometry_split = options_.split == StaticDynamicSplit::kOdometry;
  const bool wheel_recent = last_wheel_speed_ns_ > 0 && NanosToSeconds(cycle_ns - last_wheel_speed_ns_) < 1.0;
  const std::optional<EgoVelocity> ekf_motion = odometry_split || wheel_recent ? EkfVelocityAt(cycle_ns) : std::nullopt;
  const std::optional<EgoVelocity> odometry = odometry_split ? ekf_motion : std::nullopt;
  const std::optional<EgoVelocity> prior = wheel_recent ? ekf_motion : std::nullopt;
  auto result = frontend_.ProcessCycle(scans, odometry, prior);
  if (!result.ok()) {  // validation guarantees mounts and non-empty cycles; nothing to insert otherwise
    open_cycle_.clear();
    open_cycle_stamps_ns_.clear();
    return {};
  }
  ++counters_.cycles;
  for (const RadarScan& s : open_cycle_) counters_.detections_in += s.detections.size();
  counters_.detections_rejected += static_cast<uint64_t>(result->filter_counts.rejected());
  counters_.detections_static += result->static_detections.size();
  counters_.detections_dynamic += result->dynamic_detections.size();
  counters_.detections_unclassified += result->unclassified_detections.size();
  if (result->ego_velocity) {
    ++counters_.cycles_with_ego_velocity;
    if (options_.fuse_radar_ego_velocity) CountEkf(ekf_.AddRadarEgoVelocity(*result->ego_velocity));
  }

  // The cycle's mapped detections as rays in the vehicle frame.
  std::vector<Ray> rays_vehicle;
  auto add_rays = [&](const std::vector<FrontendDetection>& detections) {
    for (const FrontendDetection& d : detections) {
      const RadarMount& mount = *vehicle_.rig.FindRadar(open_cycle_[d.scan_index].sensor_id);
      const RadarDetection& raw = open_cycle_[d.scan_index].detections[d.detection_index];
      Ray ray;
      ray.origin_m = mount.T_vehicle_sensor_2d().translation();
      ray.hit_m = d.point_vehicle_m;
      ray.range_sigma_m = raw.range_rms_m > 0.0 ? raw.range_rms_m : mount.range_rms_m;
      rays_vehicle.push_back(ray);
    }
  };
  rays_vehicle.reserve(result->static_detections.size() + result->unclassified_detections.size());
  add_rays(result->static_detections);
  if (options_.insert_unclassified) add_rays(result->unclassified_detections);

  std::vector<Ray> rays_world = InsertCycle(result->stamp_ns, rays_vehicle, /*synthetic=*/false);
  const Rigid2d T_odom_vehicle = trajectory_odom_.back().T_world_vehicle;

  objects_odom_.clear();
  for (const DynamicObject& o : result->objects) {
    WorldObject w;
    w.stamp_ns = result->stamp_ns;
    w.id = o.id;
    w.T_world_object = T_odom_vehicle * Rigid2d(o.position_vehicle_m, o.heading_vehicle_rad);
    w.length_m = o.extent_m.x();
    w.width_m = o.extent_m.y();
    w.velocity_world_mps = T_odom_vehicle.rotation() * o.velocity_vehicle_mps;
    w.covariance_world = RotateStateCovariance(T_odom_vehicle.rotation(), o.covariance);
    w.num_detections = o.num_detections;
    objects_odom_.push_back(w);
  }
  open_cycle_.clear();
  open_cycle_stamps_ns_.clear();
  return rays_world;
}

std::vector<Ray> TrajectoryBuilder::InsertCycle(int64_t stamp_ns, const std::vector<Ray>& rays_vehicle, bool synthetic) {
  // The EKF's pose, corrected by local scan matching: the "odometry" frame from here on is local SLAM's.
  const Rigid2d T_ekf_vehicle = EkfPoseAt(stamp_ns).T_world_vehicle;
  if (local_slam_) {
    // A synthetic scan is a whole scan already (its window spans metres): it completes the local-SLAM scan
    // with the radar cycles pending, so both sensors' points are matched together at its pose.
    std::optional<LocalSlamNode> node = local_slam_->AddCycle(stamp_ns, T_ekf_vehicle, rays_vehicle, synthetic);
    T_local_ekf_ = local_slam_->T_local_odom();
    if (node) AddGraphNode(std::move(*node));
  }
  const Rigid2d T_odom_vehicle = T_local_ekf_ * T_ekf_vehicle;
  if (!trajectory_odom_.empty()) {
    distance_travelled_m_ += (T_odom_vehicle.translation() - trajectory_odom_.back().T_world_vehicle.translation()).norm();
  }
  trajectory_odom_.push_back({stamp_ns, T_odom_vehicle});
  trajectory_node_index_.push_back(static_cast<int>(node_T_local_.size()) - 1);
  const bool hold_back = alignment_.state() == AlignmentState::kWaiting;
  const Rigid2d T_world_vehicle = T_world_local() * T_odom_vehicle;  // odometry frame while held back
  std::vector<Ray> rays_world = rays_vehicle;  // in the odometry frame while held back
  for (Ray& r : rays_world) {
    r.origin_m = T_world_vehicle * r.origin_m;
    r.hit_m = T_world_vehicle * r.hit_m;
  }
  if (hold_back) {
    if (synthetic) synthetic_rays_held_back_ += rays_world.size();
    else counters_.detections_held_back += rays_world.size();
    pending_rays_odom_.insert(pending_rays_odom_.end(), rays_world.begin(), rays_world.end());
    rays_world.clear();
  }
  if (!synthetic) counters_.detections_inserted += rays_world.size();
  return rays_world;
}

std::vector<Ray> TrajectoryBuilder::AddPointCloud(int64_t stamp_ns, const PointCloud& cloud) {
  ++counters_.point_clouds;
  auto sensor = std::find_if(synthetic_.begin(), synthetic_.end(),
                             [&](const SyntheticSensor& s) { return s.sensor_id == cloud.sensor_id; });
  if (sensor == synthetic_.end()) return {};  // OctoMap only
  // The rolling window lives in the EKF's odometry frame (seed 001 section 3.2.1), lifted to 3D at z = 0.
  const Rigid2d T_ekf_vehicle = EkfPoseAt(stamp_ns).T_world_vehicle;
  Eigen::Isometry3d T_odom_vehicle = Eigen::Isometry3d::Identity();
  T_odom_vehicle.translation() << T_ekf_vehicle.translation(), 0.0;
  T_odom_vehicle.rotate(Eigen::AngleAxisd(T_ekf_vehicle.yaw_rad(), Eigen::Vector3d::UnitZ()));
  std::vector<Eigen::Vector3f> points_vehicle_m;
  points_vehicle_m.reserve(cloud.points_m.size());
  const Eigen::Isometry3f T_vehicle_sensor = sensor->T_vehicle_sensor.cast<float>();
  for (const Eigen::Vector3f& p : cloud.points_m) points_vehicle_m.push_back(T_vehicle_sensor * p);
  if (!sensor->scanner.AddCloud(stamp_ns, T_odom_vehicle, points_vehicle_m)) return {};
  // The grid gets the window once it has been renewed (every window_scans insertions), so each classified
  // point is inserted once and a scan's points are at most a window old.
  if (++sensor->inserted_since_scan < sensor->scanner.options().window_scans) return {};
  sensor->inserted_since_scan = 0;
  SyntheticScanCycle cycle{stamp_ns, {}};
  for (const Eigen::Vector2d& p : sensor->scanner.Scan(T_odom_vehicle)) {
    Ray ray;
    ray.origin_m = Eigen::Vector2d::Zero();  // the virtual sensor at the vehicle's base (section 3.2.3)
    ray.hit_m = p;
    ray.range_sigma_m = sensor->scanner.options().range_sigma_m;
    cycle.rays_vehicle.push_back(ray);
  }
  ++synthetic_scans_;
  synthetic_scan_points_ += cycle.rays_vehicle.size();
  pending_synthetic_.push_back(std::move(cycle));
  // Cycles go to local SLAM in time order: an open (older) radar cycle is processed first.
  return open_cycle_.empty() ? InsertPendingSynthetic() : std::vector<Ray>{};
}

std::vector<Ray> TrajectoryBuilder::InsertPendingSynthetic() {
  std::vector<Ray> rays;
  for (const SyntheticScanCycle& c : pending_synthetic_) {
    std::vector<Ray> r = InsertCycle(c.stamp_ns, c.rays_vehicle, /*synthetic=*/true);
    rays.insert(rays.end(), r.begin(), r.end());
  }
  pending_synthetic_.clear();
  return rays;
}

VehicleMotion TrajectoryBuilder::CurrentMotion() const {
  VehicleMotion m;
  const auto estimate = ekf_.EstimateAt(EkfPoseAt(latest_stamp_ns_).stamp_ns);
  if (!estimate.ok()) return m;
  m.velocity_vehicle_mps = Eigen::Vector2d(estimate->x(ctra::kVx), estimate->x(ctra::kVy));
  m.velocity_covariance = estimate->P.block<2, 2>(ctra::kVx, ctra::kVx);
  m.yaw_rate_radps = estimate->x(ctra::kW);
  return m;
}

StampedPose2d TrajectoryBuilder::CurrentPose() const {
  StampedPose2d p = EkfPoseAt(latest_stamp_ns_);
  p.T_world_vehicle = T_world_local() * T_local_ekf_ * p.T_world_vehicle;
  return p;
}

std::vector<StampedPose2d> TrajectoryBuilder::trajectory() const {
  std::vector<StampedPose2d> out = trajectory_odom_;
  const Rigid2d T_world_local_newest = T_world_local();
  const std::size_t solved = snapshot_.T_world_node.size();
  // The solution's correction of the local frame at node n: T_world_node * T_local_node^-1.
  auto correction = [&](std::size_t n) {
    return snapshot_.T_world_node[n] * node_T_local_[n].inverse();
  };
  for (std::size_t i = 0; i < out.size(); ++i) {
    const int node = std::max(trajectory_node_index_[i], 0);  // cycles before the first node ride on it
    const auto n = static_cast<std::size_t>(node);
    if (n >= solved) {
      out[i].T_world_vehicle = T_world_local_newest * out[i].T_world_vehicle;
      continue;
    }
    // Between two solved nodes the correction is interpolated in time, so a cycle does not jump where the
    // node it rides on changes.
    Rigid2d C = correction(n);
    if (n + 1 < solved && out[i].stamp_ns > node_stamps_ns_[n]) {
      const Rigid2d next = correction(n + 1);
      const double f = std::clamp(static_cast<double>(out[i].stamp_ns - node_stamps_ns_[n]) /
                                      static_cast<double>(std::max<int64_t>(1, node_stamps_ns_[n + 1] - node_stamps_ns_[n])),
                                  0.0, 1.0);
      C = Rigid2d((1.0 - f) * C.translation() + f * next.translation(),
                  C.yaw_rad() + f * NormalizeAngle(next.yaw_rad() - C.yaw_rad()));
    }
    out[i].T_world_vehicle = C * out[i].T_world_vehicle;
  }
  return out;
}

std::optional<StampedPose2d> TrajectoryBuilder::LatestNode() const {
  if (trajectory_odom_.empty()) return std::nullopt;
  StampedPose2d p = trajectory_odom_.back();
  p.T_world_vehicle = alignment_.T_world_odom() * p.T_world_vehicle;
  return p;
}

std::vector<WorldObject> TrajectoryBuilder::objects() const {
  std::vector<WorldObject> out = objects_odom_;
  const Rigid2d T = T_world_local();
  for (WorldObject& o : out) {
    o.T_world_object = T * o.T_world_object;
    o.velocity_world_mps = T.rotation() * o.velocity_world_mps;
    o.covariance_world = RotateStateCovariance(T.rotation(), o.covariance_world);
  }
  return out;
}

}  // namespace fleetslam
