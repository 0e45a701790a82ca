#include "tools/sim/default_rig.h"

namespace fleetslam::sim {
namespace {

RadarMount Mount(const std::string& id, RadarModel model, double x, double y, double yaw, double fov, double min_r,
                 double max_r, double cycle, double range_rms, double az_rms, double rr_rms) {
  RadarMount m;
  m.sensor_id = id;
  m.model = model;
  m.T_vehicle_sensor = Eigen::Isometry3d::Identity();
  m.T_vehicle_sensor.translation() = Eigen::Vector3d(x, y, 0.5);
  m.T_vehicle_sensor.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  m.azimuth_fov_rad = fov;
  m.min_range_m = min_r;
  m.max_range_m = max_r;
  m.cycle_time_s = cycle;
  m.range_rms_m = range_rms;
  m.azimuth_rms_rad = az_rms;
  m.range_rate_rms_mps = rr_rms;
  return m;
}

}  // namespace

VehicleDescription DefaultCarRig(const std::string& vehicle_id) {
  VehicleDescription v;
  v.vehicle_id = vehicle_id;
  v.rig.gnss_antenna_vehicle_m = Eigen::Vector3d(1.2, 0.0, 1.6);
  const auto srr = RadarModel::kDelphiSrr;
  v.rig.radars = {
      Mount("front", RadarModel::kContinentalArs408, 3.7, 0.0, 0.0, 1.047, 0.2, 120.0, 0.072, 0.25, 0.005, 0.1),
      Mount("front_left", srr, 3.5, 0.8, 0.785, 2.6, 0.5, 60.0, 0.05, 0.2, 0.01, 0.15),
      Mount("front_right", srr, 3.5, -0.8, -0.785, 2.6, 0.5, 60.0, 0.05, 0.2, 0.01, 0.15),
      Mount("rear_left", srr, -0.8, 0.8, 2.356, 2.6, 0.5, 60.0, 0.05, 0.2, 0.01, 0.15),
      Mount("rear_right", srr, -0.8, -0.8, -2.356, 2.6, 0.5, 60.0, 0.05, 0.2, 0.01, 0.15),
  };
  return v;
}

VehicleDescription SeedTruckRig(const std::string& vehicle_id) {
  VehicleDescription v;
  v.vehicle_id = vehicle_id;
  // Origin between the rear axles (seed 003 section 3.2); a tractor unit with the cab front 5.6 m ahead.
  v.rig.gnss_antenna_vehicle_m = Eigen::Vector3d(3.5, 0.0, 3.2);
  const auto srr = RadarModel::kDelphiSrr;
  const double fov = 150.0 * 3.14159265358979323846 / 180.0;
  v.rig.radars = {
      Mount("front_left", srr, 5.4, 1.2, 1.571, fov, 0.5, 80.0, 0.05, 0.2, 0.01, 0.15),
      Mount("front_right", srr, 5.4, -1.2, -1.571, fov, 0.5, 80.0, 0.05, 0.2, 0.01, 0.15),
      Mount("rear_left", srr, -1.3, 1.2, 2.443, fov, 0.5, 80.0, 0.05, 0.2, 0.01, 0.15),
      Mount("rear_right", srr, -1.3, -1.2, -2.443, fov, 0.5, 80.0, 0.05, 0.2, 0.01, 0.15),
  };
  return v;
}

void AddTiltedLidar(bool synthetic_scan, VehicleDescription* vehicle) {
  PointCloudMount lidar;
  lidar.sensor_id = "tilted";
  lidar.T_vehicle_sensor = Eigen::Isometry3d::Identity();
  lidar.T_vehicle_sensor.translation() = Eigen::Vector3d(3.4, 0.0, 1.9);
  lidar.T_vehicle_sensor.linear() = Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitY()).toRotationMatrix();
  lidar.max_range_m = 40.0;
  if (synthetic_scan) {
    // At 25 Hz and 10 m/s the sweeps lie 0.4 m apart: the normal radius must reach the next sweep's points.
    SyntheticScanOptions o;
    o.window_scans = 20;        // about 8 m of road at 10 m/s
    o.insert_distance_m = 0.1;
    o.normal_radius_m = 0.6;
    o.max_abs_normal_z = 0.5;   // seed 001 section 3.2.2
    o.min_height_m = 0.3;       // above curbs and the ground's noise
    o.max_height_m = 4.0;
    o.max_range_m = 40.0;
    o.angle_bins = 0;
    o.range_sigma_m = 0.1;
    lidar.synthetic_scan = o;
  }
  vehicle->rig.point_clouds.push_back(lidar);
}

}  // namespace fleetslam::sim
