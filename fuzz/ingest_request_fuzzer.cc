// IngestRequest validation and translation, as the server's Ingest stream does it per frame
// (server/ingest_reactor.cc): the bytes as a fleetslam.v1.IngestRequest, its `message` translated by
// FromProto (api/translate.h) and checked by ValidateSensorMessage (core/sensor/message_validation.h) against
// a fixed rig (radars "front", "side" with a 360 deg field of view; point cloud "lidar").
// Checks that neither crashes, hangs nor allocates without bound, and that a message that passes
// validation has what the validator promises: finite values, sizes within the limits, and that it
// translates back (ToProto) to bytes that translate and validate again to the same message.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <variant>

#include "api/translate.h"
#include "core/common/math.h"
#include "core/sensor/message_validation.h"
#include "fleetslam/v1/service.pb.h"
#include "fuzz/fuzz_check.h"
#include "fuzz/proto_bytes.h"

namespace {

using namespace fleetslam;

SensorRig MakeRig() {
  SensorRig rig;
  RadarMount front;
  front.sensor_id = "front";
  front.model = RadarModel::kContinentalArs408;
  front.azimuth_fov_rad = 1.047;
  front.min_range_m = 0.2;
  front.max_range_m = 250.0;
  RadarMount side = front;
  side.sensor_id = "side";
  side.azimuth_fov_rad = 2.0 * kPi;
  rig.radars = {front, side};
  PointCloudMount lidar;
  lidar.sensor_id = "lidar";
  rig.point_clouds = {lidar};
  return rig;
}

struct FiniteCheck {
  const MessageLimits& limits;
  void operator()(const RadarScan& scan) const {
    FUZZ_CHECK(scan.detections.size() <= limits.max_detections_per_scan, "too many detections accepted");
    for (const RadarDetection& d : scan.detections) {
      FUZZ_CHECK(std::isfinite(d.range_m) && std::isfinite(d.azimuth_rad) && std::isfinite(d.rcs_dbsm) &&
                     std::isfinite(d.range_rms_m) && std::isfinite(d.azimuth_rms_rad) &&
                     std::isfinite(d.range_rate_rms_mps),
                 "accepted detection with a non-finite value");
      FUZZ_CHECK(!d.range_rate_mps || std::isfinite(*d.range_rate_mps), "non-finite range rate accepted");
      FUZZ_CHECK(!d.elevation_rad || std::isfinite(*d.elevation_rad), "non-finite elevation accepted");
      FUZZ_CHECK(d.range_m >= 0.0, "negative range accepted");
    }
  }
  void operator()(const WheelSpeed& w) const { FUZZ_CHECK(std::isfinite(w.speed_mps), "non-finite wheel speed"); }
  void operator()(const Imu& imu) const {
    FUZZ_CHECK(imu.angular_velocity_radps.allFinite() && imu.linear_acceleration_mps2.allFinite(), "non-finite IMU");
  }
  void operator()(const GnssFix& g) const {
    FUZZ_CHECK(std::isfinite(g.latitude_deg) && std::isfinite(g.longitude_deg) && std::isfinite(g.altitude_m),
               "non-finite GNSS position");
    FUZZ_CHECK(std::abs(g.latitude_deg) <= 90.0 && std::abs(g.longitude_deg) <= 180.0, "GNSS position out of range");
  }
  void operator()(const PointCloud& c) const {
    FUZZ_CHECK(c.points_m.size() <= limits.max_points_per_cloud, "too many points accepted");
    FUZZ_CHECK(c.intensity.empty() || c.intensity.size() == c.points_m.size(), "intensity size mismatch accepted");
    for (const auto& p : c.points_m) FUZZ_CHECK(p.allFinite(), "non-finite point accepted");
  }
};

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  SilenceProtobufLogs();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const SensorRig rig = MakeRig();
  static const MessageLimits limits;
  v1::IngestRequest request;
  if (!request.ParseFromArray(data, static_cast<int>(size))) return 0;
  if (!request.has_message()) return 0;  // `open` only names the vehicle (checked by the engine's OpenStream)
  StatusOr<SensorMessage> message = FromProto(request.message());
  if (!message.ok()) return 0;
  if (!ValidateSensorMessage(rig, *message, limits).ok()) return 0;
  std::visit(FiniteCheck{limits}, message->payload);

  // Back to the wire and in again: the same message, valid again.
  const v1::SensorMessage wire = ToProto(*message);
  v1::SensorMessage reread;
  FUZZ_CHECK(reread.ParseFromString(wire.SerializeAsString()), "ToProto's message does not parse");
  StatusOr<SensorMessage> again = FromProto(reread);
  FUZZ_CHECK(again.ok(), "ToProto's message does not translate: " + again.status().ToString());
  const Status valid_again = ValidateSensorMessage(rig, *again, limits);
  FUZZ_CHECK(valid_again.ok(), "ToProto's message does not validate: " + valid_again.ToString());
  FUZZ_CHECK(DeterministicBytes(ToProto(*again)) == DeterministicBytes(wire), "a second translation differs from the first");
  return 0;
}
