// The world frame: a local East-North-Up frame anchored at a map's geodetic origin (docs/frames.md).
// Conversions use GeographicLib's LocalCartesian (exact on the WGS84 ellipsoid, not a flat-earth shortcut).
#pragma once

#include <Eigen/Core>
#include <memory>

#include "core/engine/engine_options.h"

namespace GeographicLib {
class LocalCartesian;
}

namespace fleetslam {

class LocalEnuFrame {
 public:
  explicit LocalEnuFrame(const GeodeticOrigin& origin);
  ~LocalEnuFrame();
  LocalEnuFrame(const LocalEnuFrame&) = delete;
  LocalEnuFrame& operator=(const LocalEnuFrame&) = delete;

  // WGS84 -> world frame (x east, y north, z up), metres.
  Eigen::Vector3d ToWorld(double latitude_deg, double longitude_deg, double altitude_m) const;
  // World frame -> WGS84 (latitude_deg, longitude_deg, altitude_m).
  GeodeticOrigin ToGeodetic(const Eigen::Vector3d& p_world_m) const;

 private:
  std::unique_ptr<GeographicLib::LocalCartesian> impl_;
};

}  // namespace fleetslam
