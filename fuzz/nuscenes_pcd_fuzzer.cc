// The nuScenes radar PCD reader (core/dataset/nuscenes_pcd.h, `fleetslam dataset nuscenes`): the bytes as a
// PCD file for ParseNuScenesRadarPcd.
// Checks that nothing crashes, hangs or allocates without bound (POINTS is checked against the data's size),
// and for an accepted file: every detection carries its ARS 408 fields, with rms values from the codes' table
// (or NaN for an invalid code), a range that is not negative, an azimuth within [-pi, pi], and a scan the
// converter can write to a log (ToProto, FromProto of the API).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "api/translate.h"
#include "core/common/math.h"
#include "core/dataset/nuscenes_pcd.h"
#include "fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace fleetslam;
  StatusOr<RadarScan> scan =
      ParseNuScenesRadarPcd(std::string_view(reinterpret_cast<const char*>(data), size), "RADAR_FRONT", "fuzz.pcd");
  if (!scan.ok()) return 0;
  FUZZ_CHECK(scan->detections.size() <= size, "more detections than bytes");
  for (const RadarDetection& d : scan->detections) {
    FUZZ_CHECK(d.ars408.has_value(), "a detection without its ARS 408 fields");
    const Ars408Cluster& c = *d.ars408;
    for (const double rms : {c.x_rms_m, c.y_rms_m, c.vx_rms_mps, c.vy_rms_mps}) {
      // ars408::QualityRmsFromCode: the signal's table (0.005 to 10), NaN for a code beyond it (invalid).
      FUZZ_CHECK(std::isnan(rms) || (rms >= 0.005 && rms <= 10.0), "rms " + std::to_string(rms) + " from a code");
    }
    FUZZ_CHECK(!(d.range_m < 0.0), "negative range");
    FUZZ_CHECK(std::isnan(d.azimuth_rad) || std::abs(d.azimuth_rad) <= kPi, "azimuth outside [-pi, pi]");
  }
  SensorMessage message;
  message.seq = 1;
  message.stamp_ns = 1;
  message.payload = *scan;
  v1::SensorMessage wire;
  FUZZ_CHECK(wire.ParseFromString(ToProto(message).SerializeAsString()), "the scan's message does not parse");
  StatusOr<SensorMessage> back = FromProto(wire);
  FUZZ_CHECK(back.ok(), "the scan's message does not translate: " + back.status().ToString());
  FUZZ_CHECK(std::get<RadarScan>(back->payload).detections.size() == scan->detections.size(), "detections lost");
  return 0;
}
