// Evaluation of the radar front end's Doppler ego-velocity and static / dynamic labels against nuScenes
// ground truth. A pure function of the reader's output: the sensor data go through RadarFrontend exactly as
// a vehicle's would, the ground truth only scores the result.
//
// Cycles. nuScenes keyframe sweeps come at about 2 Hz per radar, and the five radars of a sample are up to
// ~70 ms apart. kSampleAllRadars (default) takes the five sweeps of one sample as one cycle: the front end
// fits one (v_x, v_y, w) to all of them under constant velocity over the cycle and refers it to the cycle
// time (the Doppler-weighted mean stamp, radar_frontend.h). kPerRadarScan takes every sweep alone; one radar
// cannot observe the full model, so the front end falls back to no side slip (v_y = 0 at the rear axle).
// Ground-truth velocity: central finite differences of the interpolated ego poses at the cycle time, over
// +- gt_half_window_s (0.25 s: the ego poses jitter by ~0.2 m/s over 0.1 s windows, which no car does).
// Dynamic labels. Where the dataset labels every detection (ground_truth.sweep_detection_labels), those
// labels are the truth. Otherwise a kept detection is truly moving when it lies in the footprint (grown by box_margin_m) of
// an annotated box whose speed, from the instance's neighbouring annotations, exceeds
// moving_speed_threshold_mps; the box is moved to the sweep's time with that velocity. Detections in boxes
// whose velocity is unknown are not scored; all others are truly static. Positive = dynamic. Labels are
// scored within eval_range_m of the vehicle: nuScenes' detection benchmark treats annotations as complete
// within 50 m for vehicles (40 m for pedestrians), while the ARS 408 reports movers up to 250 m, so farther
// unannotated traffic would count as false positives. All-range figures are reported as well.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/dataset/nuscenes_reader.h"
#include "core/radar/radar_frontend.h"

namespace fleetslam {

// kEngineCycles groups the sweeps as the engine does (trajectory_builder.h): scans of different radars whose
// stamps lie within max_cycle_span_s of the cycle's first; for drives without dataset cycles (whole-drive
// extracts, docs/datasets.md).
enum class DopplerCycleMode : uint8_t { kSampleAllRadars, kPerRadarScan, kEngineCycles };
const char* DopplerCycleModeName(DopplerCycleMode mode);

struct DopplerEvalOptions {
  RadarFrontendOptions frontend;
  DopplerCycleMode cycle_mode = DopplerCycleMode::kSampleAllRadars;
  double moving_speed_threshold_mps = 0.5;
  double box_margin_m = 0.5;  // ARS 408 position accuracy is a few decimetres; reflections sit on the surface
  double gt_half_window_s = 0.25;
  double eval_range_m = 50.0;
  double max_cycle_span_s = 0.08;  // kEngineCycles: the engine's default
  bool keep_detection_records = false;  // fill DopplerEvalReport::detections

  bool IsValid(std::string* error) const;
};

struct DopplerCycleRecord {
  int64_t stamp_ns = 0;
  int num_scans = 0;
  bool valid = false;      // the front end produced an ego-velocity estimate
  std::string failure;     // why not
  EgoMotionModel model = EgoMotionModel::kFull;
  EgoVelocity estimate;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  EgoVelocity truth;
  int num_observations = 0;
  int num_inliers = 0;
  double static_threshold_mps = 0.0;
};

// One scored detection (with keep_detection_records).
struct DopplerDetectionRecord {
  int cycle = 0;            // index into DopplerEvalReport::cycles
  int sweep = 0;            // index into NuScenesSensorData::sweeps
  int detection = 0;        // index into that sweep's detections
  double range_m = 0.0;
  bool predicted_dynamic = false;  // clustered or isolated
  bool clustered = false;          // part of a DBSCAN cluster
  bool truly_moving = false;
  double box_radial_speed_mps = 0.0;  // |box velocity . line of sight| (truly moving only)
  double radial_speed_mps = 0.0;      // front end: range rate minus static prediction
  double nearest_moving_box_m = 0.0;  // distance to the nearest moving box's footprint (inf if none)
};

struct LabelScore {
  int true_positives = 0, false_positives = 0, false_negatives = 0, true_negatives = 0;
  double precision() const;  // 0 without positives
  double recall() const;
  void Add(bool predicted_dynamic, bool truly_moving);
};

struct DopplerEvalReport {
  std::string scene_name;
  DopplerCycleMode cycle_mode = DopplerCycleMode::kSampleAllRadars;
  int num_cycles = 0;
  int num_valid_cycles = 0;
  double valid_cycle_fraction = 0.0;
  // Over valid cycles. Speed is the planar speed |v|; longitudinal and lateral are v_x, v_y errors.
  double speed_rmse_mps = 0.0;
  double longitudinal_rmse_mps = 0.0;
  double lateral_rmse_mps = 0.0;
  double yaw_rate_rmse_dps = 0.0;
  // Mean signed errors: a bias integrates into heading (yaw rate) and distance (speed) drift.
  double yaw_rate_mean_error_dps = 0.0;
  double longitudinal_mean_error_mps = 0.0;
  double lateral_mean_error_mps = 0.0;
  double speed_max_abs_error_mps = 0.0;
  double yaw_rate_max_abs_error_dps = 0.0;
  double speed_error_over_sigma_rms = 0.0;     // ~1 when the reported covariance is consistent
  // Path length between the first and last valid cycle: trapezoidal integral of the estimated speed vs the
  // ground-truth poses' path. A check of the speed scale that is insensitive to the poses' short-term jitter.
  double distance_radar_m = 0.0;
  double distance_truth_m = 0.0;
  double yaw_rate_error_over_sigma_rms = 0.0;
  // Static / dynamic labels of kept detections within eval_range_m. doppler_labels: positive = moving by its
  // Doppler, clustered or isolated. clustered_labels: positive = kDynamic only, a detection of a moving object
  // (DBSCAN noise discarded, seed 000 Algorithm 1), which is what the front end reports as moving; the
  // headline dynamic_precision / dynamic_recall are clustered_labels' figures.
  LabelScore doppler_labels;
  LabelScore clustered_labels;
  LabelScore doppler_labels_all_ranges;  // no range limit
  double dynamic_precision = 0.0;
  double dynamic_recall = 0.0;
  // Recall over truly moving detections whose box velocity along the line of sight exceeds the cycle's
  // static threshold: the movers a Doppler test can see at all.
  int radially_observable_moving = 0;
  double dynamic_recall_radially_observable = 0.0;
  int detections_unknown_truth = 0;  // in boxes without a velocity: not scored
  int detections_unlabelled = 0;     // kept but unclassified (cycle without ego motion)
  FilterCounts filter_counts;
  std::vector<DopplerCycleRecord> cycles;
  std::vector<DopplerDetectionRecord> detections;
};

// INVALID_ARGUMENT for invalid options or a scene without samples; errors of the front end pass through.
StatusOr<DopplerEvalReport> EvaluateDoppler(const NuScenesScene& scene, const DopplerEvalOptions& options);

}  // namespace fleetslam
