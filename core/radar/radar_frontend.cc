#include "core/radar/radar_frontend.h"

#include <cmath>

#include "core/common/option_checks.h"
#include "core/common/time.h"

namespace fleetslam {
namespace {

struct DetectionRef {
  int scan = 0;
  int detection = 0;
};

// Cycle time: mean scan stamp weighted by Doppler detections (plain mean when there are none).
int64_t CycleStamp(const std::vector<StampedRadarScan>& scans, const std::vector<DetectionRef>& refs) {
  const int64_t t0 = scans.front().stamp_ns;
  double sum_dt = 0.0;
  if (refs.empty()) {
    for (const StampedRadarScan& s : scans) sum_dt += static_cast<double>(s.stamp_ns - t0);
    return t0 + std::llround(sum_dt / static_cast<double>(scans.size()));
  }
  for (const DetectionRef& r : refs) sum_dt += static_cast<double>(scans[r.scan].stamp_ns - t0);
  return t0 + std::llround(sum_dt / static_cast<double>(refs.size()));
}

}  // namespace

bool RadarFrontendOptions::IsValid(std::string* error) const {
  return OptionChecks(error)
      .Member("filter", filter)
      .Member("ego_velocity", ego_velocity)
      .Member("dbscan", dbscan)
      .Member("tracker", tracker)
      .Positive("default_range_rate_stddev_mps", default_range_rate_stddev_mps)
      .Positive("odometry_dynamic_threshold_mps", odometry_dynamic_threshold_mps)
      .Positive("max_prior_velocity_error_mps", max_prior_velocity_error_mps)
      .Positive("max_prior_yaw_rate_error_radps", max_prior_yaw_rate_error_radps)
      .NonNegative("track_min_speed_mps", track_min_speed_mps)
      .NonNegative("track_margin_along_m", track_margin_along_m)
      .NonNegative("track_margin_across_m", track_margin_across_m)
      .ok();
}

StatusOr<RadarFrontend> RadarFrontend::Create(const SensorRig& rig, const RadarFrontendOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgument("radar front end options: " + error);
  return RadarFrontend(rig, options);
}

StatusOr<RadarCycleResult> RadarFrontend::ProcessCycle(const std::vector<StampedRadarScan>& scans,
                                                    const std::optional<EgoVelocity>& odometry,
                                                    const std::optional<EgoVelocity>& prior) {
  if (scans.empty()) return InvalidArgument("radar cycle: no scans");
  const int n = static_cast<int>(scans.size());
  std::vector<const RadarMount*> mounts(n);
  for (int i = 0; i < n; ++i) {
    const std::string field = "radar cycle: scans[" + std::to_string(i) + "]";
    if (!scans[i].scan) return InvalidArgument(field + ": null scan");
    mounts[i] = rig_.FindRadar(scans[i].scan->sensor_id);
    if (!mounts[i]) return InvalidArgument(field + ": sensor '" + scans[i].scan->sensor_id + "' is not in the rig");
  }
  RadarCycleResult out;
  // 1. Validity filtering; Doppler observations of what is kept.
  std::vector<ScanFilterResult> filtered(n);
  std::vector<Rigid2d> T_vehicle_sensor(n);
  std::vector<DopplerObservation> observations;
  std::vector<DetectionRef> refs;
  std::vector<std::vector<int>> observation_of(n);  // [scan][detection] -> index into observations, or -1
  for (int i = 0; i < n; ++i) {
    filtered[i] = FilterScan(*scans[i].scan, *mounts[i], options_.filter);
    T_vehicle_sensor[i] = mounts[i]->T_vehicle_sensor_2d();
    const auto& dets = scans[i].scan->detections;
    observation_of[i].assign(dets.size(), -1);
    if (!mounts[i]->HasRangeRate()) continue;
    for (size_t j = 0; j < dets.size(); ++j) {
      if (!filtered[i].kept(j) || !dets[j].range_rate_mps) continue;
      observation_of[i][j] = static_cast<int>(observations.size());
      observations.push_back(
          MakeDopplerObservation(dets[j], *mounts[i], T_vehicle_sensor[i], options_.default_range_rate_stddev_mps));
      refs.push_back({i, static_cast<int>(j)});
    }
  }
  out.stamp_ns = CycleStamp(scans, refs);
  // 2. Ego velocity from all radars together.
  StatusOr<EgoVelocityEstimate> estimate = EstimateEgoVelocity(observations, options_.ego_velocity);
  if (!estimate.ok() && options_.fall_back_to_no_side_slip &&
      options_.ego_velocity.model == EgoMotionModel::kFull &&
      estimate.status().code() == StatusCode::kFailedPrecondition) {
    EgoVelocityOptions fallback = options_.ego_velocity;
    fallback.model = EgoMotionModel::kNoSideSlip;
    StatusOr<EgoVelocityEstimate> retry = EstimateEgoVelocity(observations, fallback);
    if (retry.ok()) estimate = std::move(retry);
  }
  if (estimate.ok() && prior) {
    const double dv = (estimate->velocity.velocity_vehicle_mps - prior->velocity_vehicle_mps).norm();
    const double dw = std::abs(estimate->velocity.yaw_rate_radps - prior->yaw_rate_radps);
    if (dv > options_.max_prior_velocity_error_mps || dw > options_.max_prior_yaw_rate_error_radps) {
      estimate = FailedPrecondition("the Doppler fit (" + std::to_string(estimate->velocity.velocity_vehicle_mps.x()) +
                                    " m/s) disagrees with the odometry (" + std::to_string(prior->velocity_vehicle_mps.x()) +
                                    " m/s): a mover won the consensus");
    }
  }
  if (estimate.ok()) {
    out.ego_velocity = *estimate;
    out.ego_velocity->stamp_ns = out.stamp_ns;
  } else {
    out.ego_velocity_status = estimate.status();
  }
  // 3. The motion that labels detections: odometry (seed 000 eq. 1), the Doppler estimate, or the prior when
  // the Doppler fit failed or was refused (otherwise every detection of the cycle would be unclassified, and
  // mapped as it is, movers included).
  std::optional<EgoVelocity> motion = odometry;
  double threshold_mps = options_.odometry_dynamic_threshold_mps;
  if (!motion && out.ego_velocity) {
    motion = out.ego_velocity->velocity;
    threshold_mps = out.ego_velocity->static_threshold_mps;
  }
  if (!motion) motion = prior;
  const EgoVelocity compensation = motion.value_or(last_motion_);
  // 4. Interference, labels, points at the cycle time.
  out.labels.resize(n);
  out.static_detections.reserve(observations.size());
  for (int i = 0; i < n; ++i) {
    const RadarScan& scan = *scans[i].scan;
    if (motion) {
      const Eigen::Vector2d v_sensor_vehicle = PointVelocityVehicle(*motion, T_vehicle_sensor[i].translation());
      RejectInterference(scan, *mounts[i], T_vehicle_sensor[i].rotation().transpose() * v_sensor_vehicle,
                         options_.filter, &filtered[i]);
    }
    out.filter_counts.Add(filtered[i].counts);
    const Rigid2d T_cycle_scan =
        options_.compensate_scan_times
            ? MotionOver(compensation, NanosToSeconds(scans[i].stamp_ns - out.stamp_ns))
            : Rigid2d::Identity();
    const Rigid2d T_cycle_sensor = T_cycle_scan * T_vehicle_sensor[i];
    out.labels[i].assign(scan.detections.size(), DetectionLabel::kRejected);
    for (size_t j = 0; j < scan.detections.size(); ++j) {
      if (!filtered[i].kept(j)) continue;
      const RadarDetection& d = scan.detections[j];
      FrontendDetection fd;
      fd.point_vehicle_m = T_cycle_sensor * d.PointInSensorPlane();
      fd.scan_index = i;
      fd.detection_index = static_cast<int>(j);
      if (observation_of[i][j] < 0 || !motion) {
        out.labels[i][j] = DetectionLabel::kUnclassified;
        out.unclassified_detections.push_back(fd);
        continue;
      }
      const DopplerObservation& o = observations[observation_of[i][j]];
      fd.radial_speed_mps = o.range_rate_mps - PredictedStaticRangeRate(o, *motion);
      const bool dynamic = std::abs(fd.radial_speed_mps) > threshold_mps;
      out.labels[i][j] = dynamic ? DetectionLabel::kDynamic : DetectionLabel::kStatic;
      (dynamic ? out.dynamic_detections : out.static_detections).push_back(fd);
    }
  }
  // 5. DBSCAN of the dynamic detections (seed 000 Algorithm 1), one measurement per cluster.
  std::vector<Eigen::Vector2d> points;
  points.reserve(out.dynamic_detections.size());
  for (const FrontendDetection& d : out.dynamic_detections) points.push_back(d.point_vehicle_m);
  const DbscanResult clusters = Dbscan(points, options_.dbscan);
  std::vector<std::vector<int>> members(clusters.num_clusters);
  for (size_t k = 0; k < points.size(); ++k) {
    FrontendDetection& fd = out.dynamic_detections[k];
    fd.object_index = clusters.labels[k];  // objects come out in cluster order
    if (clusters.labels[k] == kDbscanNoise) {
      out.labels[fd.scan_index][fd.detection_index] = DetectionLabel::kDynamicIsolated;
    } else {
      members[clusters.labels[k]].push_back(static_cast<int>(k));
    }
  }
  std::vector<ObjectMeasurement> measurements;
  measurements.reserve(members.size());
  for (const std::vector<int>& cluster : members) {
    std::vector<Eigen::Vector2d> pts, dirs;
    std::vector<double> radial;
    double stddev_sum = 0.0;
    for (int k : cluster) {
      const FrontendDetection& fd = out.dynamic_detections[k];
      const DopplerObservation& o = observations[observation_of[fd.scan_index][fd.detection_index]];
      pts.push_back(fd.point_vehicle_m);
      dirs.push_back(o.direction_vehicle.normalized());
      radial.push_back(fd.radial_speed_mps / std::max(o.direction_vehicle.norm(), 1e-6));
      stddev_sum += o.stddev_mps;
    }
    measurements.push_back(MakeObjectMeasurement(pts, std::move(dirs), std::move(radial),
                                                 stddev_sum / static_cast<double>(cluster.size())));
  }
  // 6. Track in the front end's odometry frame, integrated from the ego motion between cycles.
  const EgoVelocity now = motion.value_or(last_motion_);
  if (last_stamp_ns_) {
    EgoVelocity mean;
    mean.velocity_vehicle_mps = 0.5 * (now.velocity_vehicle_mps + last_motion_.velocity_vehicle_mps);
    mean.yaw_rate_radps = 0.5 * (now.yaw_rate_radps + last_motion_.yaw_rate_radps);
    T_odom_vehicle_ = T_odom_vehicle_ * MotionOver(mean, NanosToSeconds(out.stamp_ns - *last_stamp_ns_));
  }
  last_stamp_ns_ = out.stamp_ns;
  last_motion_ = now;
  out.objects = tracker_.Update(out.stamp_ns, T_odom_vehicle_, measurements);
  // 7. "Static" detections inside a moving track's box belong to the mover (a car passing beside: its range
  // rate is that of a static object there).
  if (options_.static_in_tracks_is_dynamic) {
    std::vector<FrontendDetection> kept;
    kept.reserve(out.static_detections.size());
    for (FrontendDetection& fd : out.static_detections) {
      if (tracker_.InsideMovingTrack(T_odom_vehicle_ * fd.point_vehicle_m, options_.track_min_speed_mps,
                                     options_.track_margin_along_m, options_.track_margin_across_m)) {
        out.labels[fd.scan_index][fd.detection_index] = DetectionLabel::kDynamicIsolated;
        fd.object_index = -1;
        out.dynamic_detections.push_back(fd);
      } else {
        kept.push_back(fd);
      }
    }
    out.static_detections = std::move(kept);
  }
  return out;
}

}  // namespace fleetslam
