#include "core/sensor/message_validation.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "core/common/math.h"
#include "core/common/option_checks.h"

namespace fleetslam {

bool MessageLimits::IsValid(std::string* error) const {
  return OptionChecks(error)
      .AtLeast("max_detections_per_scan", max_detections_per_scan, 1)
      .AtLeast("max_points_per_cloud", max_points_per_cloud, 1)
      .InClosed("fov_tolerance_rad", fov_tolerance_rad, 0.0, kPi)
      .NonNegative("range_tolerance_m", range_tolerance_m)
      .NonNegative("max_future_stamp_s", max_future_stamp_s)
      .ok();
}
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

Status CheckRange(const std::string& field, double v, double lo, double hi) {
  if (!std::isfinite(v)) return InvalidArgument(field + ": must be finite, got " + Num(v));
  if (v < lo || v > hi) return InvalidArgument(field + ": " + Num(v) + " outside [" + Num(lo) + ", " + Num(hi) + "]");
  return Status::Ok();
}

Status ValidateDetection(const std::string& f, const RadarMount& mount, const RadarDetection& d,
                         const MessageLimits& limits) {
  FLEETSLAM_RETURN_IF_ERROR(CheckRange(f + ".range_m", d.range_m, 0.0, 1e4));
  if (d.range_m < mount.min_range_m - limits.range_tolerance_m ||
      d.range_m > mount.max_range_m + limits.range_tolerance_m) {
    return InvalidArgument(f + ".range_m: " + Num(d.range_m) + " outside the mount's range [" +
                           Num(mount.min_range_m) + ", " + Num(mount.max_range_m) + "]");
  }
  if (!std::isfinite(d.azimuth_rad)) return InvalidArgument(f + ".azimuth_rad: must be finite");
  const double half_fov = 0.5 * mount.azimuth_fov_rad + limits.fov_tolerance_rad;
  if (std::abs(d.azimuth_rad) > half_fov && mount.azimuth_fov_rad < 2.0 * kPi) {
    return InvalidArgument(f + ".azimuth_rad: " + Num(d.azimuth_rad) + " outside the mount's field of view +-" +
                           Num(0.5 * mount.azimuth_fov_rad));
  }
  if (d.elevation_rad) FLEETSLAM_RETURN_IF_ERROR(CheckRange(f + ".elevation_rad", *d.elevation_rad, -kPi / 2, kPi / 2));
  if (d.range_rate_mps) FLEETSLAM_RETURN_IF_ERROR(CheckRange(f + ".range_rate_mps", *d.range_rate_mps, -200.0, 200.0));
  FLEETSLAM_RETURN_IF_ERROR(CheckRange(f + ".rcs_dbsm", d.rcs_dbsm, -100.0, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(CheckRange(f + ".range_rms_m", d.range_rms_m, 0.0, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(CheckRange(f + ".azimuth_rms_rad", d.azimuth_rms_rad, 0.0, kPi));
  FLEETSLAM_RETURN_IF_ERROR(CheckRange(f + ".range_rate_rms_mps", d.range_rate_rms_mps, 0.0, 100.0));
  if (d.ars408) {
    const auto& a = *d.ars408;
    if (a.ambig_state > 4) return InvalidArgument(f + ".ars408.ambig_state: " + Num(a.ambig_state) + " outside [0, 4]");
    if (a.invalid_state > 17) {
      return InvalidArgument(f + ".ars408.invalid_state: " + Num(a.invalid_state) + " outside [0, 17]");
    }
    for (double v : {a.x_rms_m, a.y_rms_m, a.vx_rms_mps, a.vy_rms_mps, a.vx_mps, a.vy_mps, a.vx_comp_mps, a.vy_comp_mps}) {
      if (!std::isfinite(v)) return InvalidArgument(f + ".ars408: velocity and rms fields must be finite");
    }
  }
  return Status::Ok();
}

struct PayloadValidator {
  const SensorRig& rig;
  const MessageLimits& limits;

  Status operator()(const RadarScan& scan) const {
    const RadarMount* mount = rig.FindRadar(scan.sensor_id);
    if (mount == nullptr) {
      return InvalidArgument("radar_scan.sensor_id: \"" + scan.sensor_id + "\" is not a radar of this vehicle's rig");
    }
    if (scan.detections.size() > limits.max_detections_per_scan) {
      return InvalidArgument("radar_scan.detections: " + std::to_string(scan.detections.size()) +
                             " detections exceed the limit of " + std::to_string(limits.max_detections_per_scan));
    }
    for (std::size_t i = 0; i < scan.detections.size(); ++i) {
      FLEETSLAM_RETURN_IF_ERROR(ValidateDetection("radar_scan.detections[" + std::to_string(i) + "]", *mount,
                                                  scan.detections[i], limits));
    }
    return Status::Ok();
  }
  Status operator()(const WheelSpeed& w) const { return CheckRange("wheel_speed.speed_mps", w.speed_mps, -100.0, 100.0); }
  Status operator()(const Imu& imu) const {
    static const char* kAxes[] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) {
      FLEETSLAM_RETURN_IF_ERROR(CheckRange(std::string("imu.angular_velocity_radps.") + kAxes[i],
                                           imu.angular_velocity_radps[i], -10.0, 10.0));
      FLEETSLAM_RETURN_IF_ERROR(CheckRange(std::string("imu.linear_acceleration_mps2.") + kAxes[i],
                                           imu.linear_acceleration_mps2[i], -100.0, 100.0));
    }
    return Status::Ok();
  }
  Status operator()(const GnssFix& g) const {
    FLEETSLAM_RETURN_IF_ERROR(CheckRange("gnss.position.latitude_deg", g.latitude_deg, -90.0, 90.0));
    FLEETSLAM_RETURN_IF_ERROR(CheckRange("gnss.position.longitude_deg", g.longitude_deg, -180.0, 180.0));
    FLEETSLAM_RETURN_IF_ERROR(CheckRange("gnss.position.altitude_m", g.altitude_m, -1e4, 1e5));
    FLEETSLAM_RETURN_IF_ERROR(CheckRange("gnss.vertical_accuracy_m", g.vertical_accuracy_m, 0.0, 1e4));
    if (g.fix_type != GnssFixType::kNone) {
      FLEETSLAM_RETURN_IF_ERROR(CheckRange("gnss.horizontal_accuracy_m", g.horizontal_accuracy_m, 0.0, 1e4));
      if (!(g.horizontal_accuracy_m > 0.0)) return InvalidArgument("gnss.horizontal_accuracy_m: must be > 0 for a fix");
    }
    return Status::Ok();
  }
  Status operator()(const PointCloud& c) const {
    const PointCloudMount* mount = rig.FindPointCloud(c.sensor_id);
    if (mount == nullptr) {
      return InvalidArgument("point_cloud.sensor_id: \"" + c.sensor_id +
                             "\" is not a point-cloud sensor of this vehicle's rig");
    }
    if (c.points_m.size() > limits.max_points_per_cloud) {
      return InvalidArgument("point_cloud.xyz_m: " + std::to_string(c.points_m.size()) +
                             " points exceed the limit of " + std::to_string(limits.max_points_per_cloud));
    }
    if (!c.intensity.empty() && c.intensity.size() != c.points_m.size()) {
      return InvalidArgument("point_cloud.intensity: " + std::to_string(c.intensity.size()) + " values for " +
                             std::to_string(c.points_m.size()) + " points");
    }
    for (std::size_t i = 0; i < c.points_m.size(); ++i) {
      if (!c.points_m[i].allFinite()) {
        return InvalidArgument("point_cloud.xyz_m: point " + std::to_string(i) + " is not finite");
      }
    }
    return Status::Ok();
  }
};

}  // namespace

Status ValidateSensorMessage(const SensorRig& rig, const SensorMessage& message, const MessageLimits& limits) {
  if (message.seq == 0) return InvalidArgument("seq: must be >= 1");
  if (message.stamp_ns <= 0) return InvalidArgument("stamp_ns: must be > 0, got " + std::to_string(message.stamp_ns));
  if (limits.max_future_stamp_s > 0.0) {
    const double now_ns = static_cast<double>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
    if (static_cast<double>(message.stamp_ns) > now_ns + limits.max_future_stamp_s * 1e9) {
      return InvalidArgument("stamp_ns: " + std::to_string(message.stamp_ns) +
                             " is more than engine.limits.max_future_stamp_s (" + Num(limits.max_future_stamp_s) +
                             " s) ahead of the server's clock (" + std::to_string(static_cast<int64_t>(now_ns)) +
                             "): a clock or encoding error");
    }
  }
  return std::visit(PayloadValidator{rig, limits}, message.payload);
}

}  // namespace fleetslam
