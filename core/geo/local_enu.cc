#include "core/geo/local_enu.h"

#include <GeographicLib/LocalCartesian.hpp>

namespace fleetslam {

LocalEnuFrame::LocalEnuFrame(const GeodeticOrigin& o)
    : impl_(std::make_unique<GeographicLib::LocalCartesian>(o.latitude_deg, o.longitude_deg, o.altitude_m)) {}

LocalEnuFrame::~LocalEnuFrame() = default;

Eigen::Vector3d LocalEnuFrame::ToWorld(double latitude_deg, double longitude_deg, double altitude_m) const {
  Eigen::Vector3d p;
  impl_->Forward(latitude_deg, longitude_deg, altitude_m, p.x(), p.y(), p.z());
  return p;
}

GeodeticOrigin LocalEnuFrame::ToGeodetic(const Eigen::Vector3d& p) const {
  GeodeticOrigin g;
  impl_->Reverse(p.x(), p.y(), p.z(), g.latitude_deg, g.longitude_deg, g.altitude_m);
  return g;
}

}  // namespace fleetslam
