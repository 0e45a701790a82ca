#include "core/config/trajectory_config.h"

#include <limits>
#include <string>

namespace fleetslam {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Status ReadChoice(YamlSection& s, const std::string& key, const std::string& a, const std::string& b, bool* is_a) {
  std::string value = *is_a ? a : b;
  FLEETSLAM_RETURN_IF_ERROR(s.Get(key, &value));
  if (value != a && value != b) {
    return InvalidArgument(s.Where(key) + ": \"" + value + "\" is not one of " + a + ", " + b);
  }
  *is_a = value == a;
  return Status::Ok();
}

Status ReadFilter(YamlSection s, DetectionFilterOptions* o) {
  int max_pdh0 = static_cast<int>(o->ars408_max_pdh0);
  FLEETSLAM_RETURN_IF_ERROR(s.Get("ars408_max_pdh0", &max_pdh0, 0, 7));
  o->ars408_max_pdh0 = static_cast<uint32_t>(max_pdh0);
  FLEETSLAM_RETURN_IF_ERROR(s.Get("double_bounce_max_multiple", &o->double_bounce_max_multiple, 1, 10));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("double_bounce_range_tolerance_m", &o->double_bounce_range_tolerance_m, 0.0, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(
      s.Get("double_bounce_azimuth_tolerance_rad", &o->double_bounce_azimuth_tolerance_rad, 0.0, 1.0));
  FLEETSLAM_RETURN_IF_ERROR(
      s.Get("double_bounce_range_rate_tolerance_mps", &o->double_bounce_range_rate_tolerance_mps, 0.0, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_ego_speed_mps", &o->max_ego_speed_mps, 0.1, 200.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_target_speed_mps", &o->max_target_speed_mps, 0.1, 200.0));
  return s.CheckNoUnknownKeys();
}

Status ReadEgoVelocity(YamlSection s, RadarFrontendOptions* f) {
  EgoVelocityOptions* o = &f->ego_velocity;
  bool msac = o->scoring == EgoVelocityOptions::Scoring::kMsac;
  FLEETSLAM_RETURN_IF_ERROR(ReadChoice(s, "scoring", "msac", "ransac", &msac));
  o->scoring = msac ? EgoVelocityOptions::Scoring::kMsac : EgoVelocityOptions::Scoring::kRansac;
  FLEETSLAM_RETURN_IF_ERROR(s.Get("fall_back_to_no_side_slip", &f->fall_back_to_no_side_slip));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("inlier_threshold_mps", &o->inlier_threshold_mps, 0.01, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("static_threshold_sigmas", &o->static_threshold_sigmas, 0.0, 20.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_static_threshold_mps", &o->max_static_threshold_mps, 0.01, 20.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_iterations", &o->max_iterations, 1, 100000));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("confidence", &o->confidence, 0.5, 0.999999));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("min_inliers", &o->min_inliers, 2, 10000));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("min_inlier_fraction", &o->min_inlier_fraction, 0.0, 1.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("refinement_passes", &o->refinement_passes, 0, 20));
  FLEETSLAM_RETURN_IF_ERROR(
      s.Get("systematic_velocity_stddev_mps", &o->systematic_velocity_stddev_mps, 0.0, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(
      s.Get("systematic_yaw_rate_stddev_radps", &o->systematic_yaw_rate_stddev_radps, 0.0, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_velocity_stddev_mps", &o->max_velocity_stddev_mps, 0.001, kInf));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_yaw_rate_stddev_radps", &o->max_yaw_rate_stddev_radps, 0.0001, kInf));
  return s.CheckNoUnknownKeys();
}

Status ReadFrontend(YamlSection s, TrajectoryBuilderOptions* o) {
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_cycle_span_s", &o->max_cycle_span_s, 0.001, 1.0));
  FLEETSLAM_RETURN_IF_ERROR(
      s.Get("doppler_yaw_rate_min_radar_spread_m", &o->doppler_yaw_rate_min_radar_spread_m, 0.0, 1000.0));
  bool doppler = o->split == StaticDynamicSplit::kDoppler;
  FLEETSLAM_RETURN_IF_ERROR(ReadChoice(s, "static_dynamic_split", "doppler", "odometry", &doppler));
  o->split = doppler ? StaticDynamicSplit::kDoppler : StaticDynamicSplit::kOdometry;
  FLEETSLAM_RETURN_IF_ERROR(s.Get("insert_unclassified", &o->insert_unclassified));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("fuse_radar_ego_velocity", &o->fuse_radar_ego_velocity));
  RadarFrontendOptions* f = &o->frontend;
  FLEETSLAM_RETURN_IF_ERROR(s.Get("default_range_rate_stddev_mps", &f->default_range_rate_stddev_mps, 0.001, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("odometry_dynamic_threshold_mps", &f->odometry_dynamic_threshold_mps, 0.01, 20.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("compensate_scan_times", &f->compensate_scan_times));
  auto filter = s.Child("filter");
  FLEETSLAM_RETURN_IF_ERROR(filter.status());
  FLEETSLAM_RETURN_IF_ERROR(ReadFilter(*filter, &f->filter));
  auto ego = s.Child("ego_velocity");
  FLEETSLAM_RETURN_IF_ERROR(ego.status());
  FLEETSLAM_RETURN_IF_ERROR(ReadEgoVelocity(*ego, f));
  auto dbscan = s.Child("dbscan");
  FLEETSLAM_RETURN_IF_ERROR(dbscan.status());
  FLEETSLAM_RETURN_IF_ERROR(dbscan->Get("epsilon_m", &f->dbscan.epsilon_m, 0.01, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(dbscan->Get("min_neighbours", &f->dbscan.min_neighbours, 0, 1000));
  FLEETSLAM_RETURN_IF_ERROR(dbscan->CheckNoUnknownKeys());
  auto tracker = s.Child("tracker");
  FLEETSLAM_RETURN_IF_ERROR(tracker.status());
  ObjectTrackerOptions* t = &f->tracker;
  FLEETSLAM_RETURN_IF_ERROR(tracker->Get("initial_velocity_stddev_mps", &t->initial_velocity_stddev_mps, 0.01, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(tracker->Get("acceleration_stddev_mps2", &t->acceleration_stddev_mps2, 0.01, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(tracker->Get("position_stddev_m", &t->position_stddev_m, 0.01, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(tracker->Get("gate_chi2", &t->gate_chi2, 0.1, 1000.0));
  FLEETSLAM_RETURN_IF_ERROR(tracker->Get("max_coast_s", &t->max_coast_s, 0.0, 60.0));
  FLEETSLAM_RETURN_IF_ERROR(tracker->Get("static_in_tracks_is_dynamic", &f->static_in_tracks_is_dynamic));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_prior_velocity_error_mps", &f->max_prior_velocity_error_mps, 0.01, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_prior_yaw_rate_error_radps", &f->max_prior_yaw_rate_error_radps, 0.001, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(tracker->Get("track_min_speed_mps", &f->track_min_speed_mps, 0.0, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(tracker->Get("track_margin_along_m", &f->track_margin_along_m, 0.0, 20.0));
  FLEETSLAM_RETURN_IF_ERROR(tracker->Get("track_margin_across_m", &f->track_margin_across_m, 0.0, 20.0));
  FLEETSLAM_RETURN_IF_ERROR(tracker->CheckNoUnknownKeys());
  return s.CheckNoUnknownKeys();
}

Status ReadEkf(YamlSection s, CtraEkfOptions* o) {
  FLEETSLAM_RETURN_IF_ERROR(s.Get("wheel_speed_stddev_mps", &o->wheel_speed_stddev_mps, 1e-4, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("zero_lateral_speed_stddev_mps", &o->zero_lateral_speed_stddev_mps, 0.0, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("imu_accel_stddev_mps2", &o->imu_accel_stddev_mps2, 1e-4, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("imu_gyro_stddev_radps", &o->imu_gyro_stddev_radps, 1e-6, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("gnss_default_stddev_m", &o->gnss_default_stddev_m, 0.01, 1000.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("radar_covariance_scale", &o->radar_covariance_scale, 1e-3, 1e3));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("gate_innovations", &o->gate_innovations));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_consecutive_gated", &o->max_consecutive_gated, 0, 100000));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("velocity_corrects_pose", &o->velocity_corrects_pose));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("replay_window_s", &o->replay_window_s, 0.0, 60.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("history_s", &o->history_s, 0.1, 3600.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_predict_step_s", &o->max_predict_step_s, 1e-4, 1.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_extrapolation_s", &o->max_extrapolation_s, 0.0, 60.0));
  auto q = s.Child("process_noise");
  FLEETSLAM_RETURN_IF_ERROR(q.status());
  ctra::ProcessNoise* p = &o->process_noise;
  FLEETSLAM_RETURN_IF_ERROR(q->Get("jerk_x_mps3", &p->jerk_x_mps3, 0.0, 1000.0));
  FLEETSLAM_RETURN_IF_ERROR(q->Get("jerk_y_mps3", &p->jerk_y_mps3, 0.0, 1000.0));
  FLEETSLAM_RETURN_IF_ERROR(q->Get("yaw_acceleration_radps2", &p->yaw_acceleration_radps2, 0.0, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(q->Get("accel_bias_mps2_per_sqrt_s", &p->accel_bias_mps2_per_sqrt_s, 0.0, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(
      q->Get("yaw_rate_bias_radps_per_sqrt_s", &p->yaw_rate_bias_radps_per_sqrt_s, 0.0, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(q->Get("yaw_rate_gain_per_sqrt_s", &p->yaw_rate_gain_per_sqrt_s, 0.0, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(q->Get("position_m_per_sqrt_s", &p->position_m_per_sqrt_s, 0.0, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(q->Get("heading_rad_per_sqrt_s", &p->heading_rad_per_sqrt_s, 0.0, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(q->Get("velocity_mps_per_sqrt_s", &p->velocity_mps_per_sqrt_s, 0.0, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(q->CheckNoUnknownKeys());
  return s.CheckNoUnknownKeys();
}

Status ReadAlignment(YamlSection s, GnssAlignmentOptions* o) {
  FLEETSLAM_RETURN_IF_ERROR(s.Get("enabled", &o->enabled));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("min_fixes", &o->min_fixes, 2, 100000));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("min_baseline_m", &o->min_baseline_m, 1.0, 1e5));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_fix_stddev_m", &o->max_fix_stddev_m, 0.01, 1000.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_wait_s", &o->max_wait_s, 0.0, 86400.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_first_fix_wait_s", &o->max_first_fix_wait_s, 0.0, 86400.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_rms_residual_m", &o->max_rms_residual_m, 0.01, 1000.0));
  return s.CheckNoUnknownKeys();
}

Status ReadLocalSlam(YamlSection s, LocalSlamOptions* o) {
  FLEETSLAM_RETURN_IF_ERROR(s.Get("enabled", &o->enabled));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("cycles_per_scan", &o->cycles_per_scan, 1, 1000));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("min_points", &o->min_points, 3, 100000));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_range_m", &o->max_range_m, 1.0, 1000.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("resolution_m", &o->resolution_m, 0.02, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("smoothing_sigma_m", &o->smoothing_sigma_m, 0.0, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("min_mean_probability", &o->min_mean_probability, 0.0, 1.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_correction_m", &o->max_correction_m, 0.001, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_correction_rad", &o->max_correction_rad, 0.0001, 3.2));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("scans_per_submap", &o->scans_per_submap, 2, 100000));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("translation_weight", &o->ceres.translation_weight, 0.0, 1e6));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("rotation_weight", &o->ceres.rotation_weight, 0.0, 1e6));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("other_insertion_covariance_scale", &o->other_insertion_covariance_scale, 0.0, 1e12));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("recovery_linear_window_m", &o->recovery_linear_window_m, 0.0, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("recovery_angular_window_rad", &o->recovery_angular_window_rad, 0.0, 3.2));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("recovery_angular_window_rad_per_s", &o->recovery_angular_window_rad_per_s, 0.0, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("recovery_max_angular_window_rad", &o->recovery_max_angular_window_rad, 0.0, 3.2));
  return s.CheckNoUnknownKeys();
}

}  // namespace

Status ReadTrajectoryOptions(YamlSection& engine, TrajectoryBuilderOptions* options) {
  auto frontend = engine.Child("frontend");
  FLEETSLAM_RETURN_IF_ERROR(frontend.status());
  FLEETSLAM_RETURN_IF_ERROR(ReadFrontend(*frontend, options));
  auto ekf = engine.Child("ekf");
  FLEETSLAM_RETURN_IF_ERROR(ekf.status());
  FLEETSLAM_RETURN_IF_ERROR(ReadEkf(*ekf, &options->ekf));
  auto alignment = engine.Child("world_alignment");
  FLEETSLAM_RETURN_IF_ERROR(alignment.status());
  FLEETSLAM_RETURN_IF_ERROR(ReadAlignment(*alignment, &options->alignment));
  auto local_slam = engine.Child("local_slam");
  FLEETSLAM_RETURN_IF_ERROR(local_slam.status());
  FLEETSLAM_RETURN_IF_ERROR(ReadLocalSlam(*local_slam, &options->local_slam));
  return Status::Ok();
}

}  // namespace fleetslam
