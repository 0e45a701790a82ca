#include "core/dataset/doppler_eval.h"

#include <cmath>
#include <limits>
#include <unordered_map>

#include "core/common/math.h"
#include "core/common/time.h"
#include "core/dataset/ground_truth.h"

namespace fleetslam {
namespace {

constexpr double kRadToDeg = 180.0 / kPi;

enum class Truth { kStatic, kMoving, kUnknown };

struct TruthLabel {
  Truth truth = Truth::kStatic;
  double radial_speed_mps = 0.0;  // box velocity along the line of sight (moving only)
};

TruthLabel LabelDetection(const std::vector<const NuScenesBox*>& boxes, const Eigen::Vector2d& point_global_m,
                          const Eigen::Vector2d& direction_global, int64_t stamp_ns, const DopplerEvalOptions& o) {
  TruthLabel label;
  for (const NuScenesBox* box : boxes) {
    if (!BoxFootprintContains(*box, point_global_m, stamp_ns, o.box_margin_m)) continue;
    if (!box->velocity_global_mps) {
      if (label.truth == Truth::kStatic) label.truth = Truth::kUnknown;
      continue;
    }
    if (box->velocity_global_mps->norm() > o.moving_speed_threshold_mps) {
      const double radial = std::abs(box->velocity_global_mps->dot(direction_global));
      if (label.truth != Truth::kMoving || radial > label.radial_speed_mps) label.radial_speed_mps = radial;
      label.truth = Truth::kMoving;
    }
  }
  return label;
}

// The engine's cycles (trajectory_builder.h): a scan of a radar already in the open cycle, or one beyond
// max_span_s after the cycle's first scan, closes it.
std::vector<std::vector<int>> EngineCycles(const std::vector<NuScenesRadarSweep>& sweeps, double max_span_s) {
  std::vector<std::vector<int>> cycles;
  std::vector<int> open;
  for (size_t i = 0; i < sweeps.size(); ++i) {
    bool closes = !open.empty() && NanosToSeconds(sweeps[i].stamp_ns - sweeps[open.front()].stamp_ns) > max_span_s;
    for (const int j : open) closes = closes || sweeps[j].channel == sweeps[i].channel;
    if (closes) cycles.push_back(std::move(open)), open.clear();
    open.push_back(static_cast<int>(i));
  }
  if (!open.empty()) cycles.push_back(std::move(open));
  return cycles;
}

double Rms(double sum_sq, int n) { return n > 0 ? std::sqrt(sum_sq / n) : 0.0; }

}  // namespace

double LabelScore::precision() const {
  const int p = true_positives + false_positives;
  return p > 0 ? static_cast<double>(true_positives) / p : 0.0;
}

double LabelScore::recall() const {
  const int m = true_positives + false_negatives;
  return m > 0 ? static_cast<double>(true_positives) / m : 0.0;
}

void LabelScore::Add(bool predicted, bool moving) {
  true_positives += predicted && moving;
  false_positives += predicted && !moving;
  false_negatives += !predicted && moving;
  true_negatives += !predicted && !moving;
}

const char* DopplerCycleModeName(DopplerCycleMode mode) {
  switch (mode) {
    case DopplerCycleMode::kSampleAllRadars: return "sample_all_radars";
    case DopplerCycleMode::kPerRadarScan: return "per_radar_scan";
    case DopplerCycleMode::kEngineCycles: return "engine_cycles";
  }
  return "?";
}

bool DopplerEvalOptions::IsValid(std::string* error) const {
  std::string e;
  auto fail = [&](const std::string& m) { if (error) *error = m; return false; };
  if (!frontend.IsValid(&e)) return fail("frontend." + e);
  if (!(moving_speed_threshold_mps >= 0.0)) return fail("moving_speed_threshold_mps: must be >= 0");
  if (!(box_margin_m >= 0.0)) return fail("box_margin_m: must be >= 0");
  if (!(gt_half_window_s > 0.0)) return fail("gt_half_window_s: must be > 0");
  if (!(eval_range_m > 0.0)) return fail("eval_range_m: must be > 0");
  if (!(max_cycle_span_s > 0.0)) return fail("max_cycle_span_s: must be > 0");
  return true;
}

StatusOr<DopplerEvalReport> EvaluateDoppler(const NuScenesScene& scene, const DopplerEvalOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgument("doppler evaluation options: " + error);
  const NuScenesSensorData& data = scene.sensor_data;
  const NuScenesGroundTruth& gt = scene.ground_truth;
  if ((data.samples.empty() && options.cycle_mode == DopplerCycleMode::kSampleAllRadars) ||
      gt.sweep_ego_poses.size() != data.sweeps.size()) {
    return InvalidArgument("doppler evaluation: scene '" + data.scene_name + "' has no samples or no sweep poses");
  }
  const bool detection_labels = !gt.sweep_detection_labels.empty();
  if (detection_labels && gt.sweep_detection_labels.size() != data.sweeps.size()) {
    return InvalidArgument("doppler evaluation: " + std::to_string(gt.sweep_detection_labels.size()) +
                           " sweeps' detection labels for " + std::to_string(data.sweeps.size()) + " sweeps");
  }
  StatusOr<RadarFrontend> frontend = RadarFrontend::Create(data.rig, options.frontend);
  if (!frontend.ok()) return frontend.status();
  std::unordered_map<std::string, std::vector<const NuScenesBox*>> boxes_of_sample;
  for (const NuScenesBox& b : gt.boxes) boxes_of_sample[b.sample_token].push_back(&b);
  std::vector<std::vector<int>> cycles;
  if (options.cycle_mode == DopplerCycleMode::kSampleAllRadars) {
    for (const NuScenesSample& s : data.samples) {
      if (!s.sweep_indices.empty()) cycles.push_back(s.sweep_indices);
    }
  } else if (options.cycle_mode == DopplerCycleMode::kPerRadarScan) {
    for (size_t i = 0; i < data.sweeps.size(); ++i) cycles.push_back({static_cast<int>(i)});
  } else {
    cycles = EngineCycles(data.sweeps, options.max_cycle_span_s);
  }

  DopplerEvalReport report;
  report.scene_name = data.scene_name;
  report.cycle_mode = options.cycle_mode;
  double sq_speed = 0, sq_long = 0, sq_lat = 0, sq_yaw = 0, sq_speed_n = 0, sq_yaw_n = 0;
  double sum_yaw = 0, sum_long = 0, sum_lat = 0;
  int observable_hits = 0;
  for (const std::vector<int>& cycle : cycles) {
    std::vector<StampedRadarScan> scans;
    for (int s : cycle) scans.push_back({data.sweeps[s].stamp_ns, &data.sweeps[s].scan});
    StatusOr<RadarCycleResult> result = frontend->ProcessCycle(scans);
    if (!result.ok()) return result.status();
    report.filter_counts.Add(result->filter_counts);
    DopplerCycleRecord rec;
    rec.stamp_ns = result->stamp_ns;
    rec.num_scans = static_cast<int>(cycle.size());
    const StatusOr<EgoVelocity> truth = FiniteDifferenceEgoVelocity(gt.ego_poses, rec.stamp_ns, options.gt_half_window_s);
    if (!truth.ok()) continue;  // cycle at the very ends of the pose track: not scored
    rec.truth = *truth;
    ++report.num_cycles;
    if (result->ego_velocity) {
      const EgoVelocityEstimate& est = *result->ego_velocity;
      rec.valid = true;
      rec.model = est.model;
      rec.estimate = est.velocity;
      rec.covariance = est.covariance;
      rec.num_observations = est.num_observations;
      rec.num_inliers = est.num_inliers;
      rec.static_threshold_mps = est.static_threshold_mps;
      ++report.num_valid_cycles;
      const Eigen::Vector2d v = est.velocity.velocity_vehicle_mps, v_gt = truth->velocity_vehicle_mps;
      const double e_speed = v.norm() - v_gt.norm();
      const double e_yaw = est.velocity.yaw_rate_radps - truth->yaw_rate_radps;
      sq_speed += e_speed * e_speed;
      sq_long += std::pow(v.x() - v_gt.x(), 2);
      sq_lat += std::pow(v.y() - v_gt.y(), 2);
      sq_yaw += e_yaw * e_yaw;
      sum_yaw += e_yaw;
      sum_long += v.x() - v_gt.x();
      sum_lat += v.y() - v_gt.y();
      report.speed_max_abs_error_mps = std::max(report.speed_max_abs_error_mps, std::abs(e_speed));
      report.yaw_rate_max_abs_error_dps = std::max(report.yaw_rate_max_abs_error_dps, std::abs(e_yaw) * kRadToDeg);
      // Speed variance: the covariance projected on the direction of travel.
      const Eigen::Vector2d dir = v.norm() > 1e-6 ? Eigen::Vector2d(v.normalized()) : Eigen::Vector2d::UnitX();
      const double var_speed = dir.dot(est.covariance.topLeftCorner<2, 2>() * dir);
      if (var_speed > 0.0) sq_speed_n += e_speed * e_speed / var_speed;
      if (est.covariance(2, 2) > 0.0) sq_yaw_n += e_yaw * e_yaw / est.covariance(2, 2);
    } else {
      rec.failure = result->ego_velocity_status.message();
    }
    report.cycles.push_back(rec);
    // Labels against the annotated boxes, each detection at its own sweep's time and pose.
    std::unordered_map<int64_t, double> radial_speed;  // (scan << 32 | detection) -> front end residual
    if (options.keep_detection_records) {
      for (const auto* list : {&result->static_detections, &result->dynamic_detections}) {
        for (const FrontendDetection& fd : *list) {
          radial_speed[(int64_t{fd.scan_index} << 32) | fd.detection_index] = fd.radial_speed_mps;
        }
      }
    }
    const double static_threshold_mps = result->ego_velocity ? result->ego_velocity->static_threshold_mps
                                                             : options.frontend.ego_velocity.inlier_threshold_mps;
    for (size_t k = 0; k < cycle.size(); ++k) {
      const NuScenesRadarSweep& sweep = data.sweeps[cycle[k]];
      const RadarMount* mount = data.rig.FindRadar(sweep.channel);
      if (!mount) return InvalidArgument("doppler evaluation: sweep channel '" + sweep.channel + "' is not in the rig");
      const Eigen::Isometry3d T_global_sensor = gt.sweep_ego_poses[cycle[k]].T_global_vehicle * mount->T_vehicle_sensor;
      const auto boxes = boxes_of_sample.find(sweep.sample_token);
      for (size_t j = 0; j < sweep.scan.detections.size(); ++j) {
        const DetectionLabel label = result->labels[k][j];
        if (label == DetectionLabel::kRejected) continue;
        if (label == DetectionLabel::kUnclassified) { ++report.detections_unlabelled; continue; }
        const RadarDetection& d = sweep.scan.detections[j];
        const Eigen::Vector2d p = d.PointInSensorPlane();
        const Eigen::Vector3d p_global = T_global_sensor * Eigen::Vector3d(p.x(), p.y(), 0.0);
        const Eigen::Vector3d u_global = T_global_sensor.linear() * Eigen::Vector3d(p.x(), p.y(), 0.0).normalized();
        TruthLabel t;
        if (detection_labels) {
          const std::vector<int32_t>& labels = gt.sweep_detection_labels[static_cast<size_t>(cycle[k])];
          if (labels.size() != sweep.scan.detections.size()) { ++report.detections_unknown_truth; continue; }
          t.truth = labels[j] == gt.static_label ? Truth::kStatic : Truth::kMoving;
        } else if (boxes != boxes_of_sample.end()) {
          t = LabelDetection(boxes->second, p_global.head<2>(), u_global.head<2>(), sweep.stamp_ns, options);
        }
        if (t.truth == Truth::kUnknown) { ++report.detections_unknown_truth; continue; }
        const bool clustered = label == DetectionLabel::kDynamic;
        const bool predicted = clustered || label == DetectionLabel::kDynamicIsolated;
        const bool moving = t.truth == Truth::kMoving;
        report.doppler_labels_all_ranges.Add(predicted, moving);
        if (options.keep_detection_records) {
          double nearest = std::numeric_limits<double>::infinity();
          if (boxes != boxes_of_sample.end()) {
            for (const NuScenesBox* b : boxes->second) {
              if (!b->velocity_global_mps || b->velocity_global_mps->norm() <= options.moving_speed_threshold_mps) continue;
              for (double m = 0.0; m <= 5.0 && m < nearest; m += 0.25) {
                if (BoxFootprintContains(*b, p_global.head<2>(), sweep.stamp_ns, m)) nearest = m;
              }
            }
          }
          report.detections.push_back({static_cast<int>(report.cycles.size()) - 1, cycle[k], static_cast<int>(j),
                                       d.range_m, predicted, clustered, moving, t.radial_speed_mps,
                                       radial_speed[(int64_t{static_cast<int>(k)} << 32) | static_cast<int64_t>(j)],
                                       nearest});
        }
        if (d.range_m > options.eval_range_m) continue;
        report.doppler_labels.Add(predicted, moving);
        report.clustered_labels.Add(clustered, moving);
        if (moving && t.radial_speed_mps > static_threshold_mps) {
          ++report.radially_observable_moving;
          observable_hits += predicted;
        }
      }
    }
  }
  // Distance check over consecutive valid cycles (time-ordered in both modes).
  const DopplerCycleRecord* previous = nullptr;
  for (const DopplerCycleRecord& c : report.cycles) {
    if (!c.valid) continue;
    if (previous) {
      const double dt_s = NanosToSeconds(c.stamp_ns - previous->stamp_ns);
      report.distance_radar_m +=
          0.5 * dt_s * (c.estimate.velocity_vehicle_mps.norm() + previous->estimate.velocity_vehicle_mps.norm());
      const StatusOr<Rigid2d> a = InterpolatePose2d(gt.ego_poses, previous->stamp_ns);
      const StatusOr<Rigid2d> b = InterpolatePose2d(gt.ego_poses, c.stamp_ns);
      if (!a.ok() || !b.ok()) continue;  // cannot happen: both cycles had a ground-truth velocity
      // Ground-truth path at the poses' own resolution between the two cycle times.
      Eigen::Vector2d last = a->translation();
      for (const NuScenesEgoPose& p : gt.ego_poses) {
        if (p.stamp_ns <= previous->stamp_ns || p.stamp_ns >= c.stamp_ns) continue;
        report.distance_truth_m += (p.T_global_vehicle.translation().head<2>() - last).norm();
        last = p.T_global_vehicle.translation().head<2>();
      }
      report.distance_truth_m += (b->translation() - last).norm();
    }
    previous = &c;
  }
  report.valid_cycle_fraction = report.num_cycles > 0 ? static_cast<double>(report.num_valid_cycles) / report.num_cycles : 0.0;
  const int n = report.num_valid_cycles;
  report.speed_rmse_mps = Rms(sq_speed, n);
  report.longitudinal_rmse_mps = Rms(sq_long, n);
  report.lateral_rmse_mps = Rms(sq_lat, n);
  report.yaw_rate_rmse_dps = Rms(sq_yaw, n) * kRadToDeg;
  if (n > 0) {
    report.yaw_rate_mean_error_dps = sum_yaw / n * kRadToDeg;
    report.longitudinal_mean_error_mps = sum_long / n;
    report.lateral_mean_error_mps = sum_lat / n;
  }
  report.speed_error_over_sigma_rms = Rms(sq_speed_n, n);
  report.yaw_rate_error_over_sigma_rms = Rms(sq_yaw_n, n);
  report.dynamic_precision = report.clustered_labels.precision();
  report.dynamic_recall = report.clustered_labels.recall();
  report.dynamic_recall_radially_observable =
      report.radially_observable_moving > 0 ? static_cast<double>(observable_hits) / report.radially_observable_moving : 0.0;
  return report;
}

}  // namespace fleetslam
