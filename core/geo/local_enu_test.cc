#include "core/geo/local_enu.h"

#include <gtest/gtest.h>

namespace fleetslam {
namespace {

TEST(LocalEnuFrameTest, OriginMapsToZeroAndRoundTrips) {
  const LocalEnuFrame frame(GeodeticOrigin{57.7089, 11.9746, 10.0});
  EXPECT_NEAR(frame.ToWorld(57.7089, 11.9746, 10.0).norm(), 0.0, 1e-6);
  const Eigen::Vector3d p(1234.5, -678.9, 2.0);
  const GeodeticOrigin g = frame.ToGeodetic(p);
  EXPECT_NEAR((frame.ToWorld(g.latitude_deg, g.longitude_deg, g.altitude_m) - p).norm(), 0.0, 1e-6);
}

TEST(LocalEnuFrameTest, NorthIsPlusYAndEastIsPlusX) {
  const LocalEnuFrame frame(GeodeticOrigin{0.0, 0.0, 0.0});
  // One arc-second of latitude at the equator is about 30.7 m.
  const Eigen::Vector3d north = frame.ToWorld(1.0 / 3600.0, 0.0, 0.0);
  EXPECT_NEAR(north.y(), 30.7, 0.1);
  EXPECT_NEAR(north.x(), 0.0, 1e-6);
  EXPECT_GT(frame.ToWorld(0.0, 1.0 / 3600.0, 0.0).x(), 30.0);
}

}  // namespace
}  // namespace fleetslam
