#include "api/translate.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/sensor/test_rigs.h"

namespace fleetslam {
namespace {

TEST(TranslateTest, VehicleRoundTripsThroughProto) {
  auto v = testing::TestVehicle("truck-9");
  v.rig.radars[0].T_vehicle_sensor.rotate(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  const auto back = FromProto(ToProto(v));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->vehicle_id, "truck-9");
  EXPECT_EQ(back->map_id, kDefaultMapId);
  ASSERT_EQ(back->rig.radars.size(), 1u);
  EXPECT_TRUE(back->rig.radars[0].T_vehicle_sensor.isApprox(v.rig.radars[0].T_vehicle_sensor, 1e-12));
  EXPECT_EQ(back->rig.radars[0].model, RadarModel::kContinentalArs408);
}

TEST(TranslateTest, RejectsNonUnitQuaternionAndUnknownModel) {
  v1::Vehicle p = ToProto(testing::TestVehicle());
  p.mutable_rig()->mutable_radars(0)->mutable_t_vehicle_sensor()->mutable_rotation()->set_w(2.0);
  const auto bad = FromProto(p);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("vehicle.rig.radars[0].T_vehicle_sensor.rotation"), std::string::npos);
  p = ToProto(testing::TestVehicle());
  p.mutable_rig()->mutable_radars(0)->set_model(static_cast<v1::RadarModel>(42));
  EXPECT_NE(FromProto(p).status().message().find("model: unknown value 42"), std::string::npos);
}

TEST(TranslateTest, SensorMessagesRoundTripAndEmptyPayloadIsRejected) {
  RadarDetection d;
  d.range_m = 12.5;
  d.azimuth_rad = -0.2;
  d.range_rate_mps = -4.0;
  Ars408Cluster a;
  a.ambig_state = 4;
  a.invalid_state = 0x0E;
  d.ars408 = a;
  const SensorMessage m{7, 123456789, RadarScan{"front", {d}}};
  const auto back = FromProto(ToProto(m));
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->seq, 7u);
  const auto& scan = std::get<RadarScan>(back->payload);
  ASSERT_EQ(scan.detections.size(), 1u);
  EXPECT_DOUBLE_EQ(*scan.detections[0].range_rate_mps, -4.0);
  EXPECT_FALSE(scan.detections[0].elevation_rad.has_value());
  EXPECT_EQ(scan.detections[0].ars408->invalid_state, 0x0Eu);

  v1::SensorMessage empty;
  empty.set_seq(3);
  EXPECT_NE(FromProto(empty).status().message().find("payload"), std::string::npos);
  v1::SensorMessage cloud;
  cloud.mutable_point_cloud()->add_xyz_m(1.0f);
  EXPECT_NE(FromProto(cloud).status().message().find("multiple of 3"), std::string::npos);
}

TEST(TranslateTest, VehicleBoundaryKeepsSideEvidenceAndLocalDirection) {
  BoundaryEstimate e;
  e.track_id = 4;
  e.side = BoundarySideKind::kRight;
  e.points_world = {{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}};
  e.segment_confidence = {0.9, 0.3};
  e.mass = {0.7, 0.1, 0.2};
  e.lateral_distance_m = 3.5;
  e.measured = true;
  const v1::RoadBoundary b = ToProto(e);
  EXPECT_EQ(b.track_id(), 4u);
  EXPECT_EQ(b.side(), v1::BOUNDARY_SIDE_RIGHT);
  ASSERT_EQ(b.points_size(), 3);
  EXPECT_DOUBLE_EQ(b.points(0).yaw_rad(), 0.0);
  EXPECT_DOUBLE_EQ(b.points(1).yaw_rad(), M_PI / 2);  // the segment starting there
  EXPECT_DOUBLE_EQ(b.points(2).yaw_rad(), M_PI / 2);  // the last: the segment ending there
  ASSERT_EQ(b.segment_confidence_size(), 2);
  EXPECT_DOUBLE_EQ(b.segment_confidence(1), 0.3);
  EXPECT_DOUBLE_EQ(b.lateral_distance_m(), 3.5);
  EXPECT_DOUBLE_EQ(b.mass_boundary() + b.mass_not_boundary() + b.mass_unknown(), 1.0);
  EXPECT_TRUE(b.measured());
}

TEST(TranslateTest, FusedBoundarySegmentConfidenceIsTheWeakerVertexMean) {
  FusedBoundary f;
  f.id = 9;
  f.points_world = {{0.0, 0.0}, {0.0, -2.0}, {0.0, -4.0}};
  f.weight = {1.8, 0.6, 2.7};  // summed m(boundary)
  f.observations = {2, 1, 3};  // means 0.9, 0.6, 0.9
  f.mass = {0.8, 0.0, 0.2};
  f.vehicles = {"car-b", "car-a"};
  const v1::RoadBoundary b = ToProto(f);
  EXPECT_EQ(b.side(), v1::BOUNDARY_SIDE_UNSPECIFIED);
  EXPECT_EQ(b.track_id(), 9u);
  EXPECT_DOUBLE_EQ(b.points(0).yaw_rad(), -M_PI / 2);
  ASSERT_EQ(b.segment_confidence_size(), 2);
  EXPECT_NEAR(b.segment_confidence(0), 0.6, 1e-12);
  EXPECT_NEAR(b.segment_confidence(1), 0.6, 1e-12);
  ASSERT_EQ(b.vertex_observations_size(), 3);
  EXPECT_EQ(b.vertex_observations(2), 3u);
  ASSERT_EQ(b.vehicle_ids_size(), 2);
  EXPECT_EQ(b.vehicle_ids(0), "car-a");
  EXPECT_DOUBLE_EQ(b.lateral_distance_m(), 0.0);
}

}  // namespace
}  // namespace fleetslam
