#include "core/geo/local_enu.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/testing/invalid_options.h"

namespace fleetslam {
namespace {

TEST(LocalEnuTest, GeodeticPointsAreValidated) {
  testing::ExpectErrorsNameTheirKeys<GeodeticPoint>({
      FLEETSLAM_SPOIL(latitude_deg, 90.5),
      FLEETSLAM_SPOIL(longitude_deg, -180.5),
      FLEETSLAM_SPOIL(altitude_m, std::nan("")),
  });
}

TEST(LocalEnuTest, ForwardAndReverseAroundBoston) {
  const StatusOr<LocalEnuConverter> enu = LocalEnuConverter::Create({42.336849, -71.057853, 10.0});
  ASSERT_TRUE(enu.ok());
  EXPECT_NEAR(enu->ToEnu({42.336849, -71.057853, 10.0}).norm(), 0.0, 1e-6);
  // 0.001 deg of latitude is about 111 m north; of longitude about 111 m * cos(lat) east.
  const Eigen::Vector3d north = enu->ToEnu({42.337849, -71.057853, 10.0});
  EXPECT_NEAR(north.y(), 111.08, 0.1);
  EXPECT_NEAR(north.x(), 0.0, 1e-6);
  const Eigen::Vector3d east = enu->ToEnu({42.336849, -71.056853, 10.0});
  EXPECT_NEAR(east.x(), 82.3, 0.2);
  const GeodeticPoint back = enu->FromEnu(Eigen::Vector3d(120.0, -45.0, 1.0));
  EXPECT_NEAR((enu->ToEnu(back) - Eigen::Vector3d(120.0, -45.0, 1.0)).norm(), 0.0, 1e-6);
  EXPECT_EQ(LocalEnuConverter::Create({91.0, 0.0, 0.0}).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace fleetslam
