// The radar front end: one scan cycle of all radars of a rig in, static detections, moving objects and the
// Doppler ego-velocity out.
//
// Steps: validity filtering per sensor model (detection_filter.h), ego-velocity from the Doppler of all
// radars together (ego_velocity.h; falls back to the no-side-slip model when the full model is not
// observable, e.g. one radar), interference rejection with that velocity, the static / dynamic split (the
// ego-velocity inliers; with odometry given, seed 000 eq. 1), DBSCAN of the dynamic detections (seed 000
// Algorithm 1) and tracking of the clusters (object_tracker.h).
//
// The radars of a rig are not synchronous. A cycle's time is the mean of its scans' stamps weighted by
// their Doppler detections (the instant the constant-velocity least-squares estimate refers to), and every
// output point is moved to that time with the cycle's ego motion (MotionOver()).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/radar/dbscan.h"
#include "core/radar/detection_filter.h"
#include "core/radar/ego_velocity.h"
#include "core/radar/object_tracker.h"
#include "core/sensor/rig.h"
#include "core/sensor/sensor_data.h"

namespace fleetslam {

// A scan and its time; `scan` is borrowed and must outlive the ProcessCycle() call.
struct StampedRadarScan {
  int64_t stamp_ns = 0;
  const RadarScan* scan = nullptr;
};

// kDynamic: moving and part of a DBSCAN cluster (an object); kDynamicIsolated: moving by its Doppler but DBSCAN
// noise, which seed 000 Algorithm 1 discards (a lone reflection: a far or small mover, or clutter).
enum class DetectionLabel : uint8_t { kRejected, kStatic, kDynamic, kDynamicIsolated, kUnclassified };

struct FrontendDetection {
  Eigen::Vector2d point_vehicle_m = Eigen::Vector2d::Zero();  // vehicle frame at the cycle time
  int scan_index = 0;       // into the cycle's scans
  int detection_index = 0;  // into that scan's detections
  double radial_speed_mps = 0.0;  // range rate minus the static prediction; 0 when unclassified
  int object_index = -1;          // dynamic detections: index into RadarCycleResult::objects, -1 if isolated
};

struct RadarCycleResult {
  int64_t stamp_ns = 0;  // the cycle time every output refers to
  std::vector<FrontendDetection> static_detections;
  std::vector<FrontendDetection> dynamic_detections;  // clustered and isolated
  // Kept detections without a static / dynamic label: sensors without range rate, or no ego motion known.
  std::vector<FrontendDetection> unclassified_detections;
  std::vector<DynamicObject> objects;
  std::optional<EgoVelocityEstimate> ego_velocity;  // stamp_ns = the cycle time
  Status ego_velocity_status;                       // why ego_velocity is empty
  FilterCounts filter_counts;                       // all scans, including interference
  std::vector<std::vector<DetectionLabel>> labels;  // [scan][detection]
};

struct RadarFrontendOptions {
  DetectionFilterOptions filter;
  EgoVelocityOptions ego_velocity;                   // model kFull by default
  bool fall_back_to_no_side_slip = true;             // retry with kNoSideSlip when kFull is not observable
  double default_range_rate_stddev_mps = 0.1;        // when neither detection nor mount gives one
  double odometry_dynamic_threshold_mps = 0.5;       // seed 000 eq. 1 threshold ("Three") with odometry
  bool compensate_scan_times = true;                 // move points to the cycle time
  DbscanOptions dbscan;
  ObjectTrackerOptions tracker;
  // Static-looking detections inside the box of a tracked mover faster than track_min_speed_mps (its largest
  // measured extent plus these margins) are labelled dynamic (ObjectTracker::InsideMovingTrack).
  bool static_in_tracks_is_dynamic = true;
  // With a motion prior (ProcessCycle), a Doppler fit that differs from it by more than these is refused: in a
  // sparse scene a large mover's reflections can outnumber the static ones and win the consensus (rural-bends:
  // fits of 29 m/s while the vehicle drove 22 m/s, next to a mover), labelling the mover static and the world dynamic. The cycle is then
  // labelled with the prior (seed 000 eq. 1), as is a cycle whose Doppler fit failed.
  double max_prior_velocity_error_mps = 1.5;
  double max_prior_yaw_rate_error_radps = 0.15;
  double track_min_speed_mps = 2.0;
  double track_margin_along_m = 1.0;
  double track_margin_across_m = 0.5;

  bool IsValid(std::string* error) const;
};

class RadarFrontend {
 public:
  // INVALID_ARGUMENT for invalid options.
  static StatusOr<RadarFrontend> Create(const SensorRig& rig, const RadarFrontendOptions& options);

  // `odometry`: the vehicle's motion at the cycle time from wheel speed and gyro, when known; then the
  // static / dynamic split is seed 000 eq. 1 on it, and it carries the object tracker when the Doppler
  // estimate fails. `prior`: the vehicle's motion from other sensors (wheel speed, gyro): it checks the Doppler
  // fit (see max_prior_velocity_error_mps) and labels the cycle (seed 000 eq. 1) when there is no valid fit. INVALID_ARGUMENT for an empty cycle, a null scan or a
  // sensor the rig does not have.
  StatusOr<RadarCycleResult> ProcessCycle(const std::vector<StampedRadarScan>& scans,
                                          const std::optional<EgoVelocity>& odometry = std::nullopt,
                                          const std::optional<EgoVelocity>& prior = std::nullopt);

  // Vehicle pose at the last cycle in the front end's odometry frame (its integrated ego motion).
  const Rigid2d& T_odom_vehicle() const { return T_odom_vehicle_; }

 private:
  RadarFrontend(const SensorRig& rig, const RadarFrontendOptions& options)
      : rig_(rig), options_(options), tracker_(options.tracker) {}

  SensorRig rig_;
  RadarFrontendOptions options_;
  ObjectTracker tracker_;
  Rigid2d T_odom_vehicle_;
  std::optional<int64_t> last_stamp_ns_;
  EgoVelocity last_motion_;
};

}  // namespace fleetslam
