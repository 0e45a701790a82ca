#include "core/sensor/sensor_data.h"

#include <cmath>

namespace fleetslam {

Eigen::Vector2d RadarDetection::PointInSensorPlane() const {
  const double ground_range_m = elevation_rad ? range_m * std::cos(*elevation_rad) : range_m;
  return {ground_range_m * std::cos(azimuth_rad), ground_range_m * std::sin(azimuth_rad)};
}

std::string SensorKey(const SensorMessage& message) {
  struct Visitor {
    std::string operator()(const RadarScan& s) const { return "radar:" + s.sensor_id; }
    std::string operator()(const WheelSpeed&) const { return "wheel_speed"; }
    std::string operator()(const Imu&) const { return "imu"; }
    std::string operator()(const GnssFix&) const { return "gnss"; }
    std::string operator()(const PointCloud& c) const { return "point_cloud:" + c.sensor_id; }
  };
  return std::visit(Visitor{}, message.payload);
}

}  // namespace fleetslam
