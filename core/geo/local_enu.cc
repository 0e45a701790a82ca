#include "core/geo/local_enu.h"

#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>

#include "core/common/option_checks.h"

namespace fleetslam {

bool GeodeticPoint::IsValid(std::string* error) const {
  return OptionChecks(error)
      .InClosed("latitude_deg", latitude_deg, -90.0, 90.0)
      .InClosed("longitude_deg", longitude_deg, -180.0, 180.0)
      .Finite("altitude_m", altitude_m)
      .ok();
}

struct LocalEnuConverter::Impl {
  GeographicLib::LocalCartesian local;
};

LocalEnuConverter::LocalEnuConverter(const GeodeticPoint& origin)
    : origin_(origin),
      impl_(std::make_unique<Impl>(Impl{GeographicLib::LocalCartesian(origin.latitude_deg, origin.longitude_deg,
                                                                       origin.altitude_m)})) {}

LocalEnuConverter::LocalEnuConverter(const LocalEnuConverter& other)
    : origin_(other.origin_), impl_(std::make_unique<Impl>(*other.impl_)) {}
LocalEnuConverter& LocalEnuConverter::operator=(const LocalEnuConverter& other) {
  if (this != &other) {
    origin_ = other.origin_;
    impl_ = std::make_unique<Impl>(*other.impl_);
  }
  return *this;
}
LocalEnuConverter::LocalEnuConverter(LocalEnuConverter&&) noexcept = default;
LocalEnuConverter& LocalEnuConverter::operator=(LocalEnuConverter&&) noexcept = default;
LocalEnuConverter::~LocalEnuConverter() = default;

StatusOr<LocalEnuConverter> LocalEnuConverter::Create(const GeodeticPoint& origin) {
  if (!std::isfinite(origin.latitude_deg) || !std::isfinite(origin.longitude_deg) || !std::isfinite(origin.altitude_m) ||
      std::abs(origin.latitude_deg) > 90.0) {
    return InvalidArgument("geodetic origin: latitude must be in [-90, 90] deg and all values finite");
  }
  return LocalEnuConverter(origin);
}

Eigen::Vector3d LocalEnuConverter::ToEnu(const GeodeticPoint& p) const {
  Eigen::Vector3d enu;
  impl_->local.Forward(p.latitude_deg, p.longitude_deg, p.altitude_m, enu.x(), enu.y(), enu.z());
  return enu;
}

GeodeticPoint LocalEnuConverter::FromEnu(const Eigen::Vector3d& enu_m) const {
  GeodeticPoint p;
  impl_->local.Reverse(enu_m.x(), enu_m.y(), enu_m.z(), p.latitude_deg, p.longitude_deg, p.altitude_m);
  return p;
}

}  // namespace fleetslam
