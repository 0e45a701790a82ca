// A vehicle's description: its identity, the map it feeds, and its sensor rig.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/sensor/synthetic_scan_options.h"
#include "core/transform/rigid2.h"

namespace fleetslam {

enum class RadarModel { kUnspecified, kGenericRange, kContinentalArs408, kDelphiSrr, kGenericRadar };

const char* RadarModelName(RadarModel model);

struct RadarMount {
  std::string sensor_id;
  RadarModel model = RadarModel::kUnspecified;
  Eigen::Isometry3d T_vehicle_sensor = Eigen::Isometry3d::Identity();
  double azimuth_fov_rad = 0.0;    // full width
  double elevation_fov_rad = 0.0;  // full height; 0 = no elevation measured
  double min_range_m = 0.0;
  double max_range_m = 0.0;
  double cycle_time_s = 0.0;
  double range_rms_m = 0.0;
  double azimuth_rms_rad = 0.0;
  double range_rate_rms_mps = 0.0;

  // True for models that report range rate (Doppler).
  bool HasRangeRate() const { return model != RadarModel::kGenericRange; }
  Rigid2d T_vehicle_sensor_2d() const { return ProjectToPlane(T_vehicle_sensor); }
};

struct PointCloudMount {
  std::string sensor_id;
  Eigen::Isometry3d T_vehicle_sensor = Eigen::Isometry3d::Identity();
  double max_range_m = 0.0;
  // Set: the clouds also become a synthetic 2D scan for the grid and the scan matcher (seed 001 section 3.2);
  // unset: they only go into the map's OctoMap.
  std::optional<SyntheticScanOptions> synthetic_scan;
};

struct SensorRig {
  std::vector<RadarMount> radars;
  std::vector<PointCloudMount> point_clouds;
  Eigen::Vector3d gnss_antenna_vehicle_m = Eigen::Vector3d::Zero();

  const RadarMount* FindRadar(const std::string& sensor_id) const;
  const PointCloudMount* FindPointCloud(const std::string& sensor_id) const;
};

enum class SessionMode { kMapping, kLocalization };

// The fleet and the map of a vehicle whose registration names none; a request with an empty map id (GetMap,
// RunFinalOptimization, ExportOctoMap, ExportPoseGraph, ...) means the default map.
inline constexpr const char* kDefaultFleetId = "default";
inline constexpr const char* kDefaultMapId = "default";
inline std::string MapIdOrDefault(const std::string& map_id) { return map_id.empty() ? kDefaultMapId : map_id; }

struct VehicleDescription {
  std::string vehicle_id;
  std::string fleet_id = kDefaultFleetId;
  std::string map_id = kDefaultMapId;
  SensorRig rig;
  SessionMode mode = SessionMode::kMapping;
};

// OK if the description is complete and every value is in range; otherwise INVALID_ARGUMENT naming the field
// (paths as in the API: "vehicle.rig.radars[1].max_range_m").
Status ValidateVehicleDescription(const VehicleDescription& vehicle);

}  // namespace fleetslam
