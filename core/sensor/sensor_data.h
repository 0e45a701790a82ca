// Sensor data as core/ sees it: plain structs, SI units in every name, frames as in docs/frames.md.
// api/translate converts the API's protobuf messages into these after validation.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace fleetslam {

// Continental ARS 408 cluster attributes, as reported (codes: core/radar/ars408.h).
struct Ars408Cluster {
  uint32_t cluster_id = 0;
  uint32_t dyn_prop = 0;
  uint32_t ambig_state = 0;
  uint32_t invalid_state = 0;
  uint32_t is_quality_valid = 0;
  uint32_t pdh0 = 0;
  double x_rms_m = 0.0, y_rms_m = 0.0;
  double vx_rms_mps = 0.0, vy_rms_mps = 0.0;
  double vx_mps = 0.0, vy_mps = 0.0;
  double vx_comp_mps = 0.0, vy_comp_mps = 0.0;
};

// One detection in the frame of its radar (x boresight, y left, z up).
struct RadarDetection {
  double range_m = 0.0;
  double azimuth_rad = 0.0;
  std::optional<double> elevation_rad;
  std::optional<double> range_rate_mps;
  double rcs_dbsm = 0.0;
  double range_rms_m = 0.0;  // 0 = unknown: the mount's default applies
  double azimuth_rms_rad = 0.0;
  double range_rate_rms_mps = 0.0;
  std::optional<Ars408Cluster> ars408;

  // Position in the sensor frame, projected onto the sensor's x-y plane.
  Eigen::Vector2d PointInSensorPlane() const;
};

struct RadarScan {
  std::string sensor_id;
  std::vector<RadarDetection> detections;
};

struct WheelSpeed {
  double speed_mps = 0.0;  // longitudinal, signed
};

struct Imu {
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();   // vehicle frame
  Eigen::Vector3d linear_acceleration_mps2 = Eigen::Vector3d::Zero(); // vehicle frame, specific force
};

enum class GnssFixType { kUnspecified, kNone, kSingle, kDgps, kRtkFloat, kRtkFixed };

struct GnssFix {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double altitude_m = 0.0;
  double horizontal_accuracy_m = 0.0;  // 1-sigma
  double vertical_accuracy_m = 0.0;
  GnssFixType fix_type = GnssFixType::kUnspecified;
};

struct PointCloud {
  std::string sensor_id;
  std::vector<Eigen::Vector3f> points_m;  // sensor frame
  std::vector<float> intensity;           // empty or one per point
};

using SensorPayload = std::variant<RadarScan, WheelSpeed, Imu, GnssFix, PointCloud>;

// One timestamped message of one vehicle; `seq` is the vehicle's sequence number.
struct SensorMessage {
  uint64_t seq = 0;
  int64_t stamp_ns = 0;
  SensorPayload payload;
};

// The key under which per-sensor time ordering is checked: "radar:<id>", "wheel_speed", "imu", ...
std::string SensorKey(const SensorMessage& message);

}  // namespace fleetslam
