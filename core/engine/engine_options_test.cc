#include "core/engine/engine_options.h"

#include <gtest/gtest.h>

#include "core/common/testing/invalid_options.h"

namespace fleetslam {
namespace {

// One option per member struct (each struct's own test covers its fields), the engine's own options, and every
// option whose key in config/server.yaml is not its path: the error names the key below `engine`.
TEST(EngineOptionsTest, ErrorsNameTheConfigKey) {
  testing::ExpectErrorsNameTheirKeys<EngineOptions>({
      FLEETSLAM_SPOIL(worker_threads, 0),
      FLEETSLAM_SPOIL(queue_capacity_per_vehicle, 0),
      FLEETSLAM_SPOIL(enqueue_timeout_ms, -1),
      FLEETSLAM_SPOIL(max_batch_per_task, 0),
      FLEETSLAM_SPOIL(limits.max_points_per_cloud, 0),
      FLEETSLAM_SPOIL(grid.max_log_odds, 0.0f),
      FLEETSLAM_SPOIL(insertion.p_free, 0.5),
      {"map_query.max_cells", [](EngineOptions* o) { o->raster.max_cells = 0; }},
      {"frontend.dbscan.epsilon_m", [](EngineOptions* o) { o->trajectory.frontend.dbscan.epsilon_m = 0.0; }},
      {"frontend.max_prior_velocity_error_mps",
       [](EngineOptions* o) { o->trajectory.frontend.max_prior_velocity_error_mps = 0.0; }},
      {"frontend.tracker.track_min_speed_mps", [](EngineOptions* o) { o->trajectory.frontend.track_min_speed_mps = -1.0; }},
      {"frontend.tracker.track_margin_along_m",
       [](EngineOptions* o) { o->trajectory.frontend.track_margin_along_m = -1.0; }},
      {"frontend.tracker.track_margin_across_m",
       [](EngineOptions* o) { o->trajectory.frontend.track_margin_across_m = -1.0; }},
      {"frontend.max_cycle_span_s", [](EngineOptions* o) { o->trajectory.max_cycle_span_s = 2.0; }},
      {"frontend.max_cycle_span_s", [](EngineOptions* o) { o->trajectory.ekf.replay_window_s = 0.05; }},
      {"ekf.process_noise.jerk_y_mps3", [](EngineOptions* o) { o->trajectory.ekf.process_noise.jerk_y_mps3 = -1.0; }},
      {"world_alignment.min_fixes", [](EngineOptions* o) { o->trajectory.alignment.min_fixes = 1; }},
      {"local_slam.scans_per_submap", [](EngineOptions* o) { o->trajectory.local_slam.scans_per_submap = 3; }},
      {"local_slam.translation_weight", [](EngineOptions* o) { o->trajectory.local_slam.ceres.translation_weight = -1.0; }},
      {"local_slam.rotation_weight", [](EngineOptions* o) { o->trajectory.local_slam.ceres.rotation_weight = -1.0; }},
      {"world.geodetic_origin.latitude_deg", [](EngineOptions* o) { o->default_origin.latitude_deg = 95.0; }},
      FLEETSLAM_SPOIL(live_grid.half_life_s, 0.0),
      FLEETSLAM_SPOIL(road_boundaries.challenge_after_m, -1.0),
      FLEETSLAM_SPOIL(road_boundaries.kalman.initial_sigma_a, 0.0),
      {"road_boundaries.band_width_m", [](EngineOptions* o) { o->road_boundaries.ransac.band_width_m = 0.0; }},
      {"road_boundaries.occupied_probability", [](EngineOptions* o) { o->road_boundaries.edges.occupied_probability = 0.5; }},
      FLEETSLAM_SPOIL(boundary_map.min_confidence, 2.0),
      FLEETSLAM_SPOIL(pose_graph.optimize_every_n_nodes, 0),
      {"pose_graph.incremental_max_iterations", [](EngineOptions* o) { o->pose_graph.solver.incremental_max_iterations = 0; }},
      {"pose_graph.full_max_iterations", [](EngineOptions* o) { o->pose_graph.solver.full_max_iterations = 0; }},
      {"pose_graph.loop_linear_search_window_m",
       [](EngineOptions* o) { o->pose_graph.matcher.search.linear_search_window_m = -1.0; }},
      {"pose_graph.loop_angular_search_window_rad",
       [](EngineOptions* o) { o->pose_graph.matcher.search.angular_search_window_rad = 4.0; }},
      {"pose_graph.loop_min_score", [](EngineOptions* o) { o->pose_graph.matcher.search.min_score = 2.0; }},
      {"pose_graph.loop_min_consistent", [](EngineOptions* o) { o->pose_graph.consistency.min_consistent = 0; }},
      {"pose_graph.gnss_loss.scale_sigma", [](EngineOptions* o) { o->pose_graph.gnss_loss = RobustLossOptions::Huber(0.0); }},
      FLEETSLAM_SPOIL(octomap.p_miss, 0.6),
      FLEETSLAM_SPOIL(merged_view.stale_horizon_s, 0.0),
      {"merged_view.corridor_half_width_m",
       [](EngineOptions* o) { o->merged_view.warnings.corridor_half_width_m = 0.0; }},
      {"merged_view.deceleration_mps2", [](EngineOptions* o) { o->merged_view.warnings.deceleration_mps2 = 0.0; }},
      {"merged_view.driver_response_time_s",
       [](EngineOptions* o) { o->merged_view.warnings.driver_response_time_s = -1.0; }},
      {"merged_view.ttc_warning_s", [](EngineOptions* o) { o->merged_view.warnings.ttc_warning_s = 0.0; }},
      {"merged_view.ttc_caution_s", [](EngineOptions* o) { o->merged_view.warnings.ttc_caution_s = 1.0; }},
      {"merged_view.min_closing_speed_mps",
       [](EngineOptions* o) { o->merged_view.warnings.min_closing_speed_mps = -1.0; }},
      {"merged_view.oncoming_speed_mps", [](EngineOptions* o) { o->merged_view.warnings.oncoming_speed_mps = -1.0; }},
      {"merged_view.leader_max_distance_m",
       [](EngineOptions* o) { o->merged_view.warnings.leader_max_distance_m = -1.0; }},
      {"merged_view.see_through_ttc_warning_s",
       [](EngineOptions* o) { o->merged_view.warnings.see_through_ttc_warning_s = 1.0; }},
  });
}

TEST(EngineOptionsTest, TheMessageGivesTheRangeAndTheValue) {
  EngineOptions o;
  o.road_boundaries.challenge_after_m = -1.0;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "road_boundaries.challenge_after_m: must be > 0, got -1");
  EXPECT_FALSE(o.IsValid(nullptr));
}

}  // namespace
}  // namespace fleetslam
