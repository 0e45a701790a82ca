#include "core/sensor/message_validation.h"

#include <gtest/gtest.h>

#include <chrono>
#include <limits>

#include "core/common/testing/invalid_options.h"
#include "core/sensor/test_rigs.h"

namespace fleetslam {
namespace {

TEST(MessageLimitsTest, LimitsAreValidated) {
  testing::ExpectErrorsNameTheirKeys<MessageLimits>({
      FLEETSLAM_SPOIL(max_detections_per_scan, 0),
      FLEETSLAM_SPOIL(max_points_per_cloud, 0),
      FLEETSLAM_SPOIL(fov_tolerance_rad, -0.01),
      FLEETSLAM_SPOIL(fov_tolerance_rad, 4.0),
      FLEETSLAM_SPOIL(range_tolerance_m, -0.5),
      FLEETSLAM_SPOIL(max_future_stamp_s, -1.0),
  });
}

SensorMessage Scan(std::vector<RadarDetection> detections, const std::string& sensor = "front") {
  SensorMessage m;
  m.seq = 1;
  m.stamp_ns = 1'000'000'000;
  m.payload = RadarScan{sensor, std::move(detections)};
  return m;
}

RadarDetection Detection(double range_m, double azimuth_rad) {
  RadarDetection d;
  d.range_m = range_m;
  d.azimuth_rad = azimuth_rad;
  d.range_rate_mps = -3.0;
  return d;
}

class MessageValidationTest : public ::testing::Test {
 protected:
  Status Validate(const SensorMessage& m) { return ValidateSensorMessage(rig_, m, limits_); }
  SensorRig rig_ = testing::TestVehicle().rig;
  MessageLimits limits_;
};

TEST_F(MessageValidationTest, AcceptsAGoodScan) { EXPECT_TRUE(Validate(Scan({Detection(20, 0.3)})).ok()); }

TEST_F(MessageValidationTest, RejectsAzimuthOutsideTheFieldOfViewNamingTheDetection) {
  const Status s = Validate(Scan({Detection(20, 0.1), Detection(20, 0.1), Detection(20, 1.2)}));
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("radar_scan.detections[2].azimuth_rad"), std::string::npos) << s.message();
}

TEST_F(MessageValidationTest, RejectsNonFiniteAndOutOfRangeValues) {
  auto d = Detection(20, 0.1);
  d.range_rate_mps = std::numeric_limits<double>::infinity();
  EXPECT_NE(Validate(Scan({d})).message().find("range_rate_mps"), std::string::npos);
  EXPECT_NE(Validate(Scan({Detection(400, 0.0)})).message().find("range_m"), std::string::npos);
  EXPECT_NE(Validate(Scan({Detection(std::nan(""), 0.0)})).message().find("range_m"), std::string::npos);
}

TEST_F(MessageValidationTest, RejectsUnknownSensorAndTooManyDetections) {
  EXPECT_NE(Validate(Scan({}, "rear")).message().find("radar_scan.sensor_id"), std::string::npos);
  limits_.max_detections_per_scan = 2;
  EXPECT_NE(Validate(Scan({Detection(5, 0), Detection(5, 0), Detection(5, 0)})).message().find("exceed the limit"),
            std::string::npos);
}

TEST_F(MessageValidationTest, AStampFarInTheServersFutureIsRejectedUnlessTheLimitIsOff) {
  SensorMessage m;
  m.seq = 1;
  m.payload = WheelSpeed{3.0};
  const int64_t now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                             std::chrono::system_clock::now().time_since_epoch()).count();
  m.stamp_ns = now_ns + 60'000'000'000;  // a minute ahead: a vehicle's clock may be off by that much
  EXPECT_TRUE(Validate(m).ok()) << Validate(m).ToString();
  m.stamp_ns = std::numeric_limits<int64_t>::max();  // the year 2262
  const Status far = Validate(m);
  EXPECT_EQ(far.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(far.message().find("more than engine.limits.max_future_stamp_s (3600 s) ahead of the server's clock"),
            std::string::npos)
      << far.message();
  MessageLimits unlimited;
  unlimited.max_future_stamp_s = 0.0;
  EXPECT_TRUE(ValidateSensorMessage(rig_, m, unlimited).ok());
}

TEST_F(MessageValidationTest, ChecksSeqStampAndOtherPayloads) {
  SensorMessage m;
  m.seq = 0;
  m.stamp_ns = 5;
  m.payload = WheelSpeed{3.0};
  EXPECT_NE(Validate(m).message().find("seq"), std::string::npos);
  m.seq = 3;
  m.stamp_ns = -1;
  EXPECT_NE(Validate(m).message().find("stamp_ns"), std::string::npos);
  m.stamp_ns = 10;
  m.payload = WheelSpeed{250.0};
  EXPECT_NE(Validate(m).message().find("wheel_speed.speed_mps"), std::string::npos);
  Imu imu;
  imu.angular_velocity_radps.z() = std::numeric_limits<double>::quiet_NaN();
  m.payload = imu;
  EXPECT_NE(Validate(m).message().find("imu.angular_velocity_radps.z"), std::string::npos);
  GnssFix fix;
  fix.latitude_deg = 95.0;
  fix.horizontal_accuracy_m = 1.0;
  m.payload = fix;
  EXPECT_NE(Validate(m).message().find("latitude_deg"), std::string::npos);
  fix.latitude_deg = 52.0;
  fix.horizontal_accuracy_m = 0.0;
  fix.fix_type = GnssFixType::kSingle;
  m.payload = fix;
  EXPECT_NE(Validate(m).message().find("horizontal_accuracy_m"), std::string::npos);
}

}  // namespace
}  // namespace fleetslam
