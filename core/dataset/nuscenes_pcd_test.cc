#include "core/dataset/nuscenes_pcd.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/dataset/testing/nuscenes_fixture.h"

namespace fleetslam {
namespace {

TEST(NuScenesPcdTest, ParsesExactlyPointsRecordsAndKeepsAllFields) {
  testing::PcdPoint a;
  a.x = 30.0f; a.y = 40.0f; a.id = 17; a.rcs = -3.5f; a.vx = -6.0f; a.vy = 2.0f; a.vx_comp = 0.1f;
  a.dyn_prop = 2; a.ambig_state = 4; a.invalid_state = 0x10; a.pdh0 = 3; a.vx_rms = 16; a.x_rms = 0;
  testing::PcdPoint b;
  b.x = 10.0f; b.y = -0.0f; b.vx = -4.0f; b.id = -2;  // a negative int16 decodes as signed
  const StatusOr<RadarScan> scan = ParseNuScenesRadarPcd(testing::MakeRadarPcd({a, b}, 3726), "RADAR_FRONT", "t.pcd");
  ASSERT_TRUE(scan.ok()) << scan.status().ToString();
  ASSERT_EQ(scan->detections.size(), 2u);  // the padding is not read as points
  EXPECT_EQ(scan->sensor_id, "RADAR_FRONT");
  const RadarDetection& d = scan->detections[0];
  EXPECT_NEAR(d.range_m, 50.0, 1e-5);
  EXPECT_NEAR(d.azimuth_rad, std::atan2(40.0, 30.0), 1e-6);
  EXPECT_FALSE(d.elevation_rad.has_value());
  EXPECT_NEAR(d.rcs_dbsm, -3.5, 1e-6);
  // Range rate: (vx, vy) projected on the line of sight, (-6 * 30 + 2 * 40) / 50 = -2.
  ASSERT_TRUE(d.range_rate_mps.has_value());
  EXPECT_NEAR(*d.range_rate_mps, -2.0, 1e-5);
  ASSERT_TRUE(d.ars408.has_value());
  EXPECT_EQ(d.ars408->cluster_id, 17u);
  EXPECT_EQ(d.ars408->dyn_prop, 2u);
  EXPECT_EQ(d.ars408->ambig_state, 4u);
  EXPECT_EQ(d.ars408->invalid_state, 0x10u);
  EXPECT_EQ(d.ars408->pdh0, 3u);
  EXPECT_EQ(d.ars408->is_quality_valid, 1u);
  EXPECT_DOUBLE_EQ(d.ars408->vx_rms_mps, 0.288);  // code 16
  EXPECT_DOUBLE_EQ(d.ars408->x_rms_m, 0.005);     // code 0
  EXPECT_DOUBLE_EQ(d.ars408->y_rms_m, 0.794);     // code 20
  EXPECT_NEAR(d.ars408->vx_mps, -6.0, 1e-6);
  EXPECT_NEAR(d.ars408->vy_mps, 2.0, 1e-6);
  EXPECT_NEAR(d.ars408->vx_comp_mps, 0.1, 1e-6);
  EXPECT_NEAR(*scan->detections[1].range_rate_mps, -4.0, 1e-6);
  EXPECT_EQ(scan->detections[1].ars408->cluster_id, 0u);  // negative id clamps to 0
}

TEST(NuScenesPcdTest, RejectsMalformedFiles) {
  const std::string good = testing::MakeRadarPcd({testing::PcdPoint{}, testing::PcdPoint{}}, 0);
  EXPECT_EQ(ParseNuScenesRadarPcd(good.substr(0, good.size() - 10), "r", "cut.pcd").status().code(),
            StatusCode::kInvalidArgument);
  std::string ascii = good;
  ascii.replace(ascii.find("DATA binary"), 11, "DATA ascii");
  EXPECT_NE(ParseNuScenesRadarPcd(ascii, "r", "a.pcd").status().message().find("DATA binary"), std::string::npos);
  std::string missing = good;
  missing.replace(missing.find(" pdh0 "), 6, " pdhX ");
  const auto m = ParseNuScenesRadarPcd(missing, "r", "m.pcd");
  EXPECT_NE(m.status().message().find("'pdh0' missing"), std::string::npos) << m.status().message();
  EXPECT_EQ(ReadNuScenesRadarPcd("/nonexistent/x.pcd", "r").status().code(), StatusCode::kNotFound);
}

// Found with fuzz/nuscenes_pcd_fuzzer.cc: SIZE * COUNT beyond int and a code field holding a float beyond uint32
// were undefined behaviour (UBSan: signed integer overflow; 1e+20 outside the range of unsigned int).
TEST(NuScenesPcdTest, HugeCountsAndCodesAreNoUndefinedBehaviour) {
  const std::string good = testing::MakeRadarPcd({testing::PcdPoint{}}, 0);
  std::string huge_count = good;
  huge_count.replace(huge_count.find("COUNT 1 1 1"), 11, "COUNT 1073741824 1 1");
  const auto counted = ParseNuScenesRadarPcd(huge_count, "r", "count.pcd");
  EXPECT_EQ(counted.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(counted.status().message().find("need more than the"), std::string::npos) << counted.status().message();

  // `id` as a 4-byte float holding 1e20: the largest uint32 (no valid cluster id), as a negative one reads 0.
  std::string float_id = good;
  float_id.replace(float_id.find("SIZE 4 4 4 1 2"), 14, "SIZE 4 4 4 1 4");
  float_id.replace(float_id.find("TYPE F F F I I"), 14, "TYPE F F F I F");
  const std::size_t data = float_id.find("DATA binary\n") + 12;
  const float big = 1e20f;
  float_id.replace(data + 13, 2, std::string(reinterpret_cast<const char*>(&big), 4));  // after x y z dyn_prop
  const auto scan = ParseNuScenesRadarPcd(float_id, "r", "id.pcd");
  ASSERT_TRUE(scan.ok()) << scan.status().ToString();
  EXPECT_EQ(scan->detections.at(0).ars408->cluster_id, 4294967295u);
}

}  // namespace
}  // namespace fleetslam
