// Vehicle descriptions in YAML (config/vehicles/*.yaml), for `fleetslam register --vehicle FILE`:
//
//   vehicle_id: demo-car
//   map_id: default            # optional
//   fleet_id: default          # optional
//   gnss_antenna_vehicle_m: [0.0, 0.0, 1.6]
//   radars:
//     - sensor_id: front
//       model: continental_ars408   # generic_range | continental_ars408 | delphi_srr | generic_radar
//       T_vehicle_sensor: {x_m: 3.6, y_m: 0.0, z_m: 0.5, yaw_rad: 0.0}
//       azimuth_fov_rad: 1.047
//       elevation_fov_rad: 0.0
//       min_range_m: 0.2
//       max_range_m: 250
//       cycle_time_s: 0.072
//       range_rms_m: 0.3
//       azimuth_rms_rad: 0.005
//       range_rate_rms_mps: 0.1
//   point_clouds:                   # optional: 3D sensors (OctoMap; with synthetic_scan also the 2D grid)
//     - sensor_id: tilted
//       T_vehicle_sensor: {x_m: 3.4, y_m: 0.0, z_m: 1.9, roll_rad: 0.0, pitch_rad: 0.35, yaw_rad: 0.0}
//       max_range_m: 50
//       synthetic_scan:             # optional; absent keys keep the seed 001 values (docs/configuration.md)
//         window_scans: 20
//         insert_distance_m: 0.2
//         normal_radius_m: 0.5
//         max_abs_normal_z: 0.5
//         min_height_m: 0.3
//         max_height_m: 4.0
//         max_range_m: 50
//         angle_bins: 0
//         range_sigma_m: 0.1
#pragma once

#include <string>

#include "core/common/status.h"
#include "core/sensor/rig.h"

namespace fleetslam {

StatusOr<VehicleDescription> ParseVehicleYaml(const std::string& yaml_text, const std::string& file);
StatusOr<VehicleDescription> LoadVehicleYaml(const std::string& path);

}  // namespace fleetslam
