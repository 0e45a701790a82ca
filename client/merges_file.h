// merges.json: how a run (`fleetslam run --out`, `fleetslam export`) merged each vehicle into its map, read by
// `fleetslam eval merge --run DIR` (core/eval/fleet_merge_metrics.h):
//   {"map_id": "default",
//    "vehicles": [{"vehicle_id": "...", "merged": bool,
//                  "method": "root" | "gnss" | "place_recognition" | "leader" | "none",
//                  "merged_at_data_s": s,   // data seconds from the vehicle's first message to its merge
//                                           // (0 for root / gnss at the start); absent or null when not merged
//                  "attempts": n, "mean_attempt_ms": ms, "max_attempt_ms": ms,
//                  "T_map_vehicle_frame": {"x_m", "y_m", "yaw_rad"},
//                  "covariance": [9 numbers, row-major x, y, yaw]}, ...]}
// vehicle_id and merged are required; every other key may be absent (or null), but has the type above when
// present. Other keys are ignored.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>

#include "core/common/status.h"
#include "core/eval/fleet_merge_metrics.h"
#include "core/transform/rigid2.h"

namespace fleetslam {

inline constexpr char kMergesFileName[] = "merges.json";

struct VehicleMergeRecord {
  VehicleMergeState state;
  std::optional<Rigid2d> T_map_vehicle_frame;
  std::optional<std::array<double, 9>> covariance;
};

struct MergesFile {
  std::string map_id;
  std::map<std::string, VehicleMergeRecord> vehicles;  // by vehicle id
};

// INVALID_ARGUMENT naming `source` (and the entry) when the text is not such a file.
StatusOr<MergesFile> ParseMergesFile(const std::string& text, const std::string& source);
// NOT_FOUND when `path` cannot be read.
StatusOr<MergesFile> ReadMergesFile(const std::string& path);

}  // namespace fleetslam
