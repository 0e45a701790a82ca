// Geodetic (WGS84) to the local ENU world frame (x east, y north, z up) at a fixed origin, via
// GeographicLib::LocalCartesian. GeographicLib stays out of this header.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

#include "core/common/status.h"

namespace fleetslam {

struct GeodeticPoint {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double altitude_m = 0.0;

  // Latitude in [-90, 90], longitude in [-180, 180] deg, altitude finite.
  bool IsValid(std::string* error) const;
};

class LocalEnuConverter {
 public:
  // INVALID_ARGUMENT for a non-finite origin or latitude outside [-90, 90].
  static StatusOr<LocalEnuConverter> Create(const GeodeticPoint& origin);

  LocalEnuConverter(const LocalEnuConverter& other);
  LocalEnuConverter& operator=(const LocalEnuConverter& other);
  LocalEnuConverter(LocalEnuConverter&&) noexcept;
  LocalEnuConverter& operator=(LocalEnuConverter&&) noexcept;
  ~LocalEnuConverter();

  // Position of `point` in the ENU frame of the origin, m.
  Eigen::Vector3d ToEnu(const GeodeticPoint& point) const;
  // The inverse: geodetic position of an ENU point.
  GeodeticPoint FromEnu(const Eigen::Vector3d& enu_m) const;
  const GeodeticPoint& origin() const { return origin_; }

 private:
  struct Impl;
  explicit LocalEnuConverter(const GeodeticPoint& origin);
  GeodeticPoint origin_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fleetslam
