#include "core/sensor/synthetic_scan_options.h"

#include "core/common/option_checks.h"

namespace fleetslam {

bool SyntheticScanOptions::IsValid(std::string* error) const {
  return OptionChecks(error)
      .InClosed("window_scans", window_scans, 1, 10000)
      .InClosed("insert_distance_m", insert_distance_m, 0.0, 100.0)
      .InLeftOpen("normal_radius_m", normal_radius_m, 0.0, 10.0)
      .InLeftOpen("max_abs_normal_z", max_abs_normal_z, 0.0, 1.0)
      .InClosed("min_height_m", min_height_m, -100.0, 100.0)
      .Above("max_height_m", max_height_m, "min_height_m", min_height_m)
      .AtMost("max_height_m", max_height_m, 100.0)
      .InLeftOpen("max_range_m", max_range_m, 0.0, 1000.0)
      .InClosed("angle_bins", angle_bins, 0, 100000)
      .InLeftOpen("range_sigma_m", range_sigma_m, 0.0, 100.0)
      .ok();
}

bool SyntheticScanOptions::operator==(const SyntheticScanOptions& o) const {
  return window_scans == o.window_scans && insert_distance_m == o.insert_distance_m &&
         normal_radius_m == o.normal_radius_m && max_abs_normal_z == o.max_abs_normal_z &&
         min_height_m == o.min_height_m && max_height_m == o.max_height_m && max_range_m == o.max_range_m &&
         angle_bins == o.angle_bins && range_sigma_m == o.range_sigma_m;
}

}  // namespace fleetslam
