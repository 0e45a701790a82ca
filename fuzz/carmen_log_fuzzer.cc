// The CARMEN log reader (core/dataset/carmen_reader.h, `fleetslam dataset carmen`): the bytes as a log's text
// for ParseCarmenLog, an accepted log then through what the converter derives from it (CarmenMaxRangeM,
// CarmenLaserMountOffset, CarmenScanTimes).
// Checks that nothing crashes, hangs or allocates without bound, and for an accepted log: every scan has beams
// with finite ranges, geometry and pose, and the scan times CarmenScanTimes promises (one per scan, strictly
// increasing, > 0) when it accepts them.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/dataset/carmen_odometry.h"
#include "core/dataset/carmen_reader.h"
#include "fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace fleetslam;
  StatusOr<CarmenLog> log = ParseCarmenLog(std::string(reinterpret_cast<const char*>(data), size), "fuzz.log");
  if (!log.ok()) return 0;
  for (const CarmenScan& scan : log->scans) {
    for (const double r : scan.ranges_m) FUZZ_CHECK(std::isfinite(r), "line " + std::to_string(scan.line) + ": range");
    FUZZ_CHECK(std::isfinite(scan.angle_min_rad) && std::isfinite(scan.angle_increment_rad) &&
                   std::isfinite(scan.max_range_m) && std::isfinite(scan.stamp_s),
               "line " + std::to_string(scan.line) + ": beam geometry or stamp not finite");
    FUZZ_CHECK(std::isfinite(scan.x_m) && std::isfinite(scan.y_m) && std::isfinite(scan.theta_rad) &&
                   std::isfinite(scan.laser_x_m) && std::isfinite(scan.laser_y_m) && std::isfinite(scan.laser_theta_rad),
               "line " + std::to_string(scan.line) + ": pose not finite");
  }
  const double max_range_m = CarmenMaxRangeM(*log);
  FUZZ_CHECK(!std::isnan(max_range_m), "CarmenMaxRangeM is NaN");
  const CarmenLaserOffset offset = CarmenLaserMountOffset(*log);
  FUZZ_CHECK(std::isfinite(offset.x_m) && std::isfinite(offset.y_m) && std::isfinite(offset.theta_rad),
             "CarmenLaserMountOffset not finite");
  StatusOr<CarmenTiming> timing = CarmenScanTimes(log->scans);
  if (!timing.ok()) return 0;
  FUZZ_CHECK(timing->scan_stamps_ns.size() == log->scans.size(), "not one stamp per scan");
  for (std::size_t k = 0; k < timing->scan_stamps_ns.size(); ++k) {
    FUZZ_CHECK(timing->scan_stamps_ns[k] > 0, "stamp " + std::to_string(k) + " is not > 0");
    if (k > 0) FUZZ_CHECK(timing->scan_stamps_ns[k] > timing->scan_stamps_ns[k - 1], "stamps not increasing");
  }
  return 0;
}
