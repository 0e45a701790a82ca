#include "core/config/server_config.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace fleetslam {
namespace {

TEST(ServerConfigTest, EveryShippedConfigFileLoads) {
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator("config")) {
    if (entry.path().extension() != ".yaml") continue;
    if (entry.path().filename().string().rfind("server", 0) != 0) continue;
    const auto config = LoadServerConfig(entry.path().string());
    EXPECT_TRUE(config.ok()) << entry.path() << ": " << config.status().ToString();
    ++loaded;
  }
  EXPECT_GE(loaded, 1) << "no config/server*.yaml found (tests run from the repository root)";
}

TEST(ServerConfigTest, EmptyFileGivesTheDocumentedDefaults) {
  const auto config = ParseServerConfig("", "empty.yaml");
  ASSERT_TRUE(config.ok());
  EXPECT_EQ(config->server.listen_address, "127.0.0.1:50051");
  EXPECT_DOUBLE_EQ(config->engine.grid.resolution_m, 0.2);
}

TEST(ServerConfigTest, ReadsValues) {
  const auto config = ParseServerConfig(
      "server:\n  listen: 0.0.0.0:6000\n  ack_every: 4\nengine:\n  worker_threads: 3\n  grid:\n    resolution_m: 0.5\n"
      "  world:\n    geodetic_origin: {latitude_deg: 57.7, longitude_deg: 11.9}\n",
      "x.yaml");
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  EXPECT_EQ(config->server.listen_address, "0.0.0.0:6000");
  EXPECT_EQ(config->server.ack_every, 4);
  EXPECT_EQ(config->engine.worker_threads, 3);
  EXPECT_DOUBLE_EQ(config->engine.grid.resolution_m, 0.5);
  EXPECT_DOUBLE_EQ(config->engine.default_origin.latitude_deg, 57.7);
}

TEST(ServerConfigTest, ReadsTlsInsecureAndTokensFile) {
  const auto config = ParseServerConfig(
      "server:\n  tls:\n    cert_file: s.pem\n    key_file: s.key\n    client_ca_file: ca.pem\n"
      "  tokens_file: tokens.yaml\n",
      "tls.yaml");
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  EXPECT_EQ(config->server.tls.cert_file, "s.pem");
  EXPECT_EQ(config->server.tls.key_file, "s.key");
  EXPECT_EQ(config->server.tls.client_ca_file, "ca.pem");
  EXPECT_TRUE(config->server.tls.mutual());
  EXPECT_FALSE(config->server.insecure);
  EXPECT_EQ(config->server.tokens_file, "tokens.yaml");
  EXPECT_TRUE(CheckTransportSecurity(config->server).ok());
  const auto typo = ParseServerConfig("server:\n  tls:\n    cert: s.pem\n", "typo.yaml");
  ASSERT_FALSE(typo.ok());
  EXPECT_NE(typo.status().message().find("server.tls.cert: unknown key"), std::string::npos) << typo.status().message();
}

TEST(ServerConfigTest, MetricsListenIsOffByDefaultAndMustBeHostPort) {
  EXPECT_EQ(ParseServerConfig("", "empty.yaml")->server.metrics_listen, "");
  const auto on = ParseServerConfig("server:\n  metrics_listen: 127.0.0.1:9464\n", "m.yaml");
  ASSERT_TRUE(on.ok()) << on.status().ToString();
  EXPECT_EQ(on->server.metrics_listen, "127.0.0.1:9464");
  const auto bad = ParseServerConfig("server:\n  metrics_listen: 9464\n", "m.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("server.metrics_listen: \"9464\" is not HOST:PORT"), std::string::npos)
      << bad.status().message();
}

TEST(ServerConfigTest, LimitsAreReadAndCheckedByName) {
  const auto c = ParseServerConfig(
      "server:\n  keepalive_time_s: 30\n  max_connection_idle_s: 0\n  limits:\n    max_streams: 50\n"
      "    max_streams_per_principal: 5\n    max_messages_per_s_per_principal: 1000\n",
      "l.yaml");
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ(c->server.keepalive_time_s, 30);
  EXPECT_EQ(c->server.max_connection_idle_s, 0);
  EXPECT_EQ(c->server.limits.max_streams, 50);
  EXPECT_EQ(c->server.limits.max_streams_per_principal, 5);
  EXPECT_DOUBLE_EQ(c->server.limits.max_messages_per_s_per_principal, 1000.0);
  const auto bad = ParseServerConfig("server:\n  limits:\n    max_streams: 4\n    max_streams_per_principal: 8\n", "b.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find(
                "server.limits.max_streams_per_principal: must be <= max_streams (4), got 8"),
            std::string::npos)
      << bad.status().message();
  const auto unknown = ParseServerConfig("server:\n  limits:\n    max_rate: 4\n", "u.yaml");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("server.limits.max_rate: unknown key"), std::string::npos)
      << unknown.status().message();
}

TEST(ServerConfigTest, TransportSecurityNeedsTlsOrAnExplicitInsecure) {
  ServerOptions o;
  Status s = CheckTransportSecurity(o);
  EXPECT_EQ(s.code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(s.message().find("server.insecure: true"), std::string::npos) << s.message();
  o.insecure = true;
  EXPECT_TRUE(CheckTransportSecurity(o).ok());  // plain text, every caller the operator
  o.tokens_file = "tokens.yaml";
  EXPECT_TRUE(CheckTransportSecurity(o).ok());  // plain text with tokens
  o.tls.cert_file = "s.pem";
  s = CheckTransportSecurity(o);
  EXPECT_NE(s.message().find("key_file is missing"), std::string::npos) << s.message();
  o.tls.key_file = "s.key";
  s = CheckTransportSecurity(o);
  EXPECT_NE(s.message().find("choose TLS or plain text"), std::string::npos) << s.message();
  o.insecure = false;
  EXPECT_TRUE(CheckTransportSecurity(o).ok());
  o.tokens_file.clear();
  s = CheckTransportSecurity(o);
  EXPECT_NE(s.message().find("server.tokens_file"), std::string::npos) << s.message();
  ServerOptions ca_only;
  ca_only.tls.client_ca_file = "ca.pem";
  ca_only.insecure = true;
  s = CheckTransportSecurity(ca_only);
  EXPECT_NE(s.message().find("client_ca_file"), std::string::npos) << s.message();
}

TEST(ServerConfigTest, UnknownKeysAreErrorsWithFileKeyAndLine) {
  const auto config = ParseServerConfig("server:\n  ack_every: 4\nengine:\n  grid:\n    resolutoin_m: 0.5\n", "my.yaml");
  ASSERT_FALSE(config.ok());
  EXPECT_EQ(config.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(config.status().message().find("my.yaml:5: engine.grid.resolutoin_m: unknown key"), std::string::npos)
      << config.status().message();
}

TEST(ServerConfigTest, ARenamedKeyNamesItsNewName) {
  const auto config = ParseServerConfig("engine:\n  pose_graph:\n    min_scan_match_sigma_m: 0.05\n", "old.yaml");
  ASSERT_FALSE(config.ok());
  EXPECT_NE(config.status().message().find(
                "old.yaml:3: engine.pose_graph.min_scan_match_sigma_m: renamed to scan_match_added_sigma_m"),
            std::string::npos)
      << config.status().message();
  const auto renamed = ParseServerConfig("engine:\n  pose_graph:\n    scan_match_added_sigma_m: 0.05\n", "new.yaml");
  ASSERT_TRUE(renamed.ok()) << renamed.status().ToString();
  EXPECT_EQ(renamed->engine.pose_graph.scan_match_added_sigma_m, 0.05);
}

TEST(ServerConfigTest, TypeAndRangeErrorsNameTheKey) {
  auto c = ParseServerConfig("engine:\n  worker_threads: many\n", "t.yaml");
  EXPECT_NE(c.status().message().find("t.yaml:2: engine.worker_threads"), std::string::npos) << c.status().message();
  c = ParseServerConfig("engine:\n  grid:\n    resolution_m: -1\n", "t.yaml");
  EXPECT_NE(c.status().message().find("engine.grid.resolution_m: -1 outside"), std::string::npos) << c.status().message();
  c = ParseServerConfig("server: [1, 2]\n", "t.yaml");
  EXPECT_FALSE(c.ok());
  c = ParseServerConfig("server:\n  durability: sometimes\n", "t.yaml");
  EXPECT_NE(c.status().message().find("server.durability: \"sometimes\" is not one of log, none"), std::string::npos);
  c = ParseServerConfig("engine:\n  merge:\n    fleet_closures: sometimes\n", "t.yaml");
  EXPECT_NE(c.status().message().find("engine.merge.fleet_closures: \"sometimes\" is not one of off, final, live"),
            std::string::npos)
      << c.status().message();
  c = ParseServerConfig("server:\n  log_format: xml\n", "t.yaml");
  EXPECT_NE(c.status().message().find("server.log_format: \"xml\" is not one of text, json"), std::string::npos)
      << c.status().message();
  c = ParseServerConfig("server:\n  log_format: json\n", "t.yaml");
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ(c->server.log_format, "json");
  c = ParseServerConfig("server:\n  log_level: loud\n", "t.yaml");
  EXPECT_NE(c.status().message().find("log_level"), std::string::npos);
  c = ParseServerConfig("server: {listen: [\n", "t.yaml");
  EXPECT_NE(c.status().message().find("YAML syntax error"), std::string::npos);
}

}  // namespace
}  // namespace fleetslam

namespace fleetslam {
namespace {

TEST(ServerConfigTest, FrontendAndEkfSectionsAreReadAndChecked) {
  const auto config = ParseServerConfig(
      "engine:\n  frontend:\n    max_cycle_span_s: 0.05\n    static_dynamic_split: odometry\n"
      "    dbscan: {epsilon_m: 3.0}\n    ego_velocity: {scoring: ransac, min_inliers: 5}\n"
      "  ekf:\n    wheel_speed_stddev_mps: 0.2\n    process_noise: {jerk_x_mps3: 1.5}\n",
      "f.yaml");
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  const TrajectoryBuilderOptions& t = config->engine.trajectory;
  EXPECT_DOUBLE_EQ(t.max_cycle_span_s, 0.05);
  EXPECT_EQ(t.split, StaticDynamicSplit::kOdometry);
  EXPECT_DOUBLE_EQ(t.frontend.dbscan.epsilon_m, 3.0);
  EXPECT_EQ(t.frontend.ego_velocity.scoring, EgoVelocityOptions::Scoring::kRansac);
  EXPECT_EQ(t.frontend.ego_velocity.min_inliers, 5);
  EXPECT_DOUBLE_EQ(t.ekf.wheel_speed_stddev_mps, 0.2);
  EXPECT_DOUBLE_EQ(t.ekf.process_noise.jerk_x_mps3, 1.5);

  const auto bad_choice = ParseServerConfig("engine:\n  frontend:\n    static_dynamic_split: magic\n", "b.yaml");
  ASSERT_FALSE(bad_choice.ok());
  EXPECT_NE(bad_choice.status().message().find("b.yaml:3: engine.frontend.static_dynamic_split"), std::string::npos)
      << bad_choice.status().ToString();
  const auto unknown = ParseServerConfig("engine:\n  ekf:\n    process_noise: {jerk_z_mps3: 1}\n", "u.yaml");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("jerk_z_mps3"), std::string::npos) << unknown.status().ToString();
  // Consistency between options: a cycle longer than the EKF's replay window.
  const auto inconsistent =
      ParseServerConfig("engine:\n  frontend: {max_cycle_span_s: 0.5}\n  ekf: {replay_window_s: 0.1}\n", "i.yaml");
  ASSERT_FALSE(inconsistent.ok());
  EXPECT_NE(inconsistent.status().message().find("max_cycle_span_s"), std::string::npos);
}

// The shipped file documents the defaults: loading it must give exactly the option structs' defaults, so the
// documentation cannot drift from the code (and `fleetslam run` without --config matches the server).
TEST(ServerConfigTest, ShippedServerYamlHoldsTheCodeDefaults) {
  const auto shipped = LoadServerConfig("config/server.yaml");
  ASSERT_TRUE(shipped.ok()) << shipped.status().ToString();
  const ServerOptions server;
  EXPECT_EQ(shipped->server.keepalive_time_s, server.keepalive_time_s);
  EXPECT_EQ(shipped->server.keepalive_timeout_s, server.keepalive_timeout_s);
  EXPECT_EQ(shipped->server.max_connection_idle_s, server.max_connection_idle_s);
  EXPECT_EQ(shipped->server.limits.max_streams, server.limits.max_streams);
  EXPECT_EQ(shipped->server.limits.max_streams_per_principal, server.limits.max_streams_per_principal);
  EXPECT_EQ(shipped->server.limits.max_messages_per_s_per_principal, server.limits.max_messages_per_s_per_principal);
  const MergeOptions merge;
  const MapMergeSearchOptions& m = shipped->engine.merge.search;
  EXPECT_EQ(shipped->engine.merge.enabled, merge.enabled);
  EXPECT_EQ(shipped->engine.merge.fleet_closures, merge.fleet_closures);
  EXPECT_EQ(m.search.min_score, merge.search.search.min_score);
  EXPECT_EQ(m.search.branch_and_bound_depth, merge.search.search.branch_and_bound_depth);
  EXPECT_EQ(m.max_query_points, merge.search.max_query_points);
  EXPECT_EQ(m.min_refined_probability, merge.search.min_refined_probability);
  EXPECT_EQ(m.icp.max_correspondence_m, merge.search.icp.max_correspondence_m);
  EXPECT_EQ(m.min_inlier_fraction, merge.search.min_inlier_fraction);
  EXPECT_EQ(m.max_icp_csm_translation_m, merge.search.max_icp_csm_translation_m);
  EXPECT_EQ(m.max_icp_csm_rotation_rad, merge.search.max_icp_csm_rotation_rad);
  EXPECT_EQ(m.consistency.translation_tolerance_m, merge.search.consistency.translation_tolerance_m);
  EXPECT_EQ(m.consistency.rotation_tolerance_rad, merge.search.consistency.rotation_tolerance_rad);
  EXPECT_EQ(m.consistency.min_consistent, merge.search.consistency.min_consistent);
  EXPECT_EQ(m.max_cached_targets, merge.search.max_cached_targets);
  EXPECT_EQ(shipped->server.ack_every, server.ack_every);
  EXPECT_EQ(shipped->server.ack_interval_ms, server.ack_interval_ms);
  EXPECT_EQ(shipped->server.log_format, server.log_format);
  EXPECT_EQ(shipped->server.durability, server.durability);
  EXPECT_EQ(shipped->server.store_file, server.store_file);
  EXPECT_EQ(shipped->server.store_max_mb, server.store_max_mb);
  EXPECT_EQ(shipped->server.checkpoint_interval_s, server.checkpoint_interval_s);
  EXPECT_EQ(shipped->server.commit_wait_ms, server.commit_wait_ms);
  EXPECT_EQ(shipped->server.metrics_listen, server.metrics_listen);
  const TrajectoryBuilderOptions& s = shipped->engine.trajectory;
  const TrajectoryBuilderOptions d;
  EXPECT_EQ(s.max_cycle_span_s, d.max_cycle_span_s);
  EXPECT_EQ(s.split, d.split);
  EXPECT_EQ(s.insert_unclassified, d.insert_unclassified);
  EXPECT_EQ(s.frontend.odometry_dynamic_threshold_mps, d.frontend.odometry_dynamic_threshold_mps);
  EXPECT_EQ(s.frontend.filter.max_target_speed_mps, d.frontend.filter.max_target_speed_mps);
  EXPECT_EQ(s.frontend.filter.double_bounce_range_tolerance_m, d.frontend.filter.double_bounce_range_tolerance_m);
  EXPECT_EQ(s.frontend.ego_velocity.inlier_threshold_mps, d.frontend.ego_velocity.inlier_threshold_mps);
  EXPECT_EQ(s.frontend.ego_velocity.max_yaw_rate_stddev_radps, d.frontend.ego_velocity.max_yaw_rate_stddev_radps);
  EXPECT_EQ(s.frontend.dbscan.epsilon_m, d.frontend.dbscan.epsilon_m);
  EXPECT_EQ(s.frontend.tracker.gate_chi2, d.frontend.tracker.gate_chi2);
  EXPECT_EQ(s.ekf.imu_gyro_stddev_radps, d.ekf.imu_gyro_stddev_radps);
  EXPECT_EQ(s.ekf.replay_window_s, d.ekf.replay_window_s);
  EXPECT_EQ(s.ekf.process_noise.yaw_rate_bias_radps_per_sqrt_s, d.ekf.process_noise.yaw_rate_bias_radps_per_sqrt_s);
  EXPECT_EQ(s.ekf.process_noise.velocity_mps_per_sqrt_s, d.ekf.process_noise.velocity_mps_per_sqrt_s);
  EXPECT_EQ(s.alignment.min_baseline_m, d.alignment.min_baseline_m);
  EXPECT_EQ(s.local_slam.enabled, d.local_slam.enabled);
  EXPECT_EQ(s.local_slam.cycles_per_scan, d.local_slam.cycles_per_scan);
  EXPECT_EQ(s.local_slam.resolution_m, d.local_slam.resolution_m);
  EXPECT_EQ(s.local_slam.smoothing_sigma_m, d.local_slam.smoothing_sigma_m);
  EXPECT_EQ(s.local_slam.min_mean_probability, d.local_slam.min_mean_probability);
  EXPECT_EQ(s.local_slam.ceres.translation_weight, d.local_slam.ceres.translation_weight);
  EXPECT_EQ(s.alignment.max_first_fix_wait_s, d.alignment.max_first_fix_wait_s);
  EXPECT_EQ(s.local_slam.scans_per_submap, d.local_slam.scans_per_submap);
  EXPECT_EQ(s.local_slam.other_insertion_covariance_scale, d.local_slam.other_insertion_covariance_scale);
  EXPECT_EQ(s.local_slam.recovery_linear_window_m, d.local_slam.recovery_linear_window_m);
  EXPECT_EQ(s.local_slam.recovery_angular_window_rad, d.local_slam.recovery_angular_window_rad);
  EXPECT_EQ(s.local_slam.recovery_angular_window_rad_per_s, d.local_slam.recovery_angular_window_rad_per_s);
  EXPECT_EQ(s.local_slam.recovery_max_angular_window_rad, d.local_slam.recovery_max_angular_window_rad);
  {
    const TrajectoryGraphOptions& p = shipped->engine.pose_graph;
    const TrajectoryGraphOptions q;
    EXPECT_EQ(p.enabled, q.enabled);
    EXPECT_EQ(p.optimize_every_n_nodes, q.optimize_every_n_nodes);
    EXPECT_EQ(p.map_rebuild_interval_s, q.map_rebuild_interval_s);
    EXPECT_EQ(p.map_rebuild_max_busy_fraction, q.map_rebuild_max_busy_fraction);
    EXPECT_EQ(p.solver.incremental_max_iterations, q.solver.incremental_max_iterations);
    EXPECT_EQ(p.solver.full_max_iterations, q.solver.full_max_iterations);
    EXPECT_EQ(p.odometry_added_sigma_m, q.odometry_added_sigma_m);
    EXPECT_EQ(p.odometry_added_sigma_rad, q.odometry_added_sigma_rad);
    EXPECT_EQ(p.scan_match_added_sigma_m, q.scan_match_added_sigma_m);
    EXPECT_EQ(p.scan_match_added_sigma_rad, q.scan_match_added_sigma_rad);
    EXPECT_EQ(p.map_match_added_sigma_m, q.map_match_added_sigma_m);
    EXPECT_EQ(p.map_match_added_sigma_rad, q.map_match_added_sigma_rad);
    EXPECT_EQ(p.unmatched_insertion_sigma_m, q.unmatched_insertion_sigma_m);
    EXPECT_EQ(p.unmatched_insertion_sigma_rad, q.unmatched_insertion_sigma_rad);
    EXPECT_EQ(p.gnss_priors, q.gnss_priors);
    EXPECT_EQ(p.loop_closure, q.loop_closure);
    EXPECT_EQ(p.loop_closure_every_n_nodes, q.loop_closure_every_n_nodes);
    EXPECT_EQ(p.loop_search_radius_m, q.loop_search_radius_m);
    EXPECT_EQ(p.max_loop_candidates_per_node, q.max_loop_candidates_per_node);
    EXPECT_EQ(p.matcher.search.linear_search_window_m, q.matcher.search.linear_search_window_m);
    EXPECT_EQ(p.matcher.search.angular_search_window_rad, q.matcher.search.angular_search_window_rad);
    EXPECT_EQ(p.matcher.search.min_score, q.matcher.search.min_score);
    EXPECT_EQ(p.consistency.min_consistent, q.consistency.min_consistent);
    EXPECT_EQ(p.loop_window_growth_m_per_m, q.loop_window_growth_m_per_m);
    EXPECT_EQ(p.loop_window_growth_rad_per_m, q.loop_window_growth_rad_per_m);
    EXPECT_EQ(p.max_loop_window_m, q.max_loop_window_m);
    EXPECT_EQ(p.max_loop_window_rad, q.max_loop_window_rad);
    EXPECT_EQ(p.loop_closure_dcs_sigma, q.loop_closure_dcs_sigma);
  }
  EXPECT_EQ(shipped->engine.grid.resolution_m, EngineOptions{}.grid.resolution_m);
  EXPECT_EQ(shipped->engine.insertion.p_hit, EngineOptions{}.insertion.p_hit);
  const EngineOptions e;
  EXPECT_EQ(shipped->engine.live_grid.resolution_m, e.live_grid.resolution_m);
  EXPECT_EQ(shipped->engine.live_grid.size_m, e.live_grid.size_m);
  EXPECT_EQ(shipped->engine.live_grid.half_life_s, e.live_grid.half_life_s);
  EXPECT_EQ(shipped->engine.road_boundaries_enabled, e.road_boundaries_enabled);
  const RoadBoundaryOptions& rb = shipped->engine.road_boundaries;
  EXPECT_EQ(rb.frame_interval_s, e.road_boundaries.frame_interval_s);
  EXPECT_EQ(rb.behind_m, e.road_boundaries.behind_m);
  EXPECT_EQ(rb.ahead_m, e.road_boundaries.ahead_m);
  EXPECT_EQ(rb.segment_length_m, e.road_boundaries.segment_length_m);
  EXPECT_EQ(rb.roi_inner_m, e.road_boundaries.roi_inner_m);
  EXPECT_EQ(rb.roi_outer_m, e.road_boundaries.roi_outer_m);
  EXPECT_EQ(rb.ransac.band_width_m, e.road_boundaries.ransac.band_width_m);
  EXPECT_EQ(rb.road_width_m, e.road_boundaries.road_width_m);
  EXPECT_EQ(rb.drop_after_m, e.road_boundaries.drop_after_m);
  EXPECT_EQ(rb.challenge_after_m, e.road_boundaries.challenge_after_m);
  EXPECT_EQ(rb.edges.occupied_probability, e.road_boundaries.edges.occupied_probability);
  EXPECT_EQ(rb.use_tracking, e.road_boundaries.use_tracking);
  EXPECT_EQ(rb.use_width, e.road_boundaries.use_width);
  EXPECT_EQ(rb.use_direction, e.road_boundaries.use_direction);
  EXPECT_EQ(shipped->engine.octomap_enabled, e.octomap_enabled);
  EXPECT_EQ(shipped->engine.octomap.resolution_m, e.octomap.resolution_m);
  EXPECT_EQ(shipped->engine.octomap.max_range_m, e.octomap.max_range_m);
  EXPECT_EQ(shipped->engine.octomap.p_hit, e.octomap.p_hit);
  EXPECT_EQ(shipped->engine.octomap.p_miss, e.octomap.p_miss);
  EXPECT_EQ(shipped->engine.octomap.clamp_min_probability, e.octomap.clamp_min_probability);
  EXPECT_EQ(shipped->engine.octomap.clamp_max_probability, e.octomap.clamp_max_probability);
  const MergedViewOptions& mv = shipped->engine.merged_view;
  EXPECT_EQ(mv.stale_horizon_s, e.merged_view.stale_horizon_s);
  EXPECT_EQ(mv.max_radius_m, e.merged_view.max_radius_m);
  EXPECT_EQ(mv.association_gate_m, e.merged_view.association_gate_m);
  EXPECT_EQ(mv.acceleration_stddev_mps2, e.merged_view.acceleration_stddev_mps2);
  EXPECT_EQ(mv.vehicle_position_stddev_m, e.merged_view.vehicle_position_stddev_m);
  EXPECT_EQ(mv.vehicle_length_m, e.merged_view.vehicle_length_m);
  EXPECT_EQ(mv.vehicle_width_m, e.merged_view.vehicle_width_m);
  EXPECT_EQ(mv.vehicle_center_offset_m, e.merged_view.vehicle_center_offset_m);
  EXPECT_EQ(mv.warnings.corridor_half_width_m, e.merged_view.warnings.corridor_half_width_m);
  EXPECT_EQ(mv.warnings.deceleration_mps2, e.merged_view.warnings.deceleration_mps2);
  EXPECT_EQ(mv.warnings.driver_response_time_s, e.merged_view.warnings.driver_response_time_s);
  EXPECT_EQ(mv.warnings.ttc_warning_s, e.merged_view.warnings.ttc_warning_s);
  EXPECT_EQ(mv.warnings.ttc_caution_s, e.merged_view.warnings.ttc_caution_s);
  EXPECT_EQ(mv.warnings.min_closing_speed_mps, e.merged_view.warnings.min_closing_speed_mps);
  EXPECT_EQ(mv.warnings.oncoming_speed_mps, e.merged_view.warnings.oncoming_speed_mps);
  EXPECT_EQ(mv.warnings.leader_max_distance_m, e.merged_view.warnings.leader_max_distance_m);
  EXPECT_EQ(mv.warnings.see_through_ttc_warning_s, e.merged_view.warnings.see_through_ttc_warning_s);
  EXPECT_EQ(mv.warning_interval_s, e.merged_view.warning_interval_s);
  EXPECT_EQ(mv.warning_radius_m, e.merged_view.warning_radius_m);
}

TEST(ServerConfigTest, MergedViewSectionIsReadAndChecked) {
  const auto config = ParseServerConfig(
      "engine:\n  merged_view:\n    stale_horizon_s: 0.5\n    max_radius_m: 150\n    corridor_half_width_m: 1.2\n"
      "    deceleration_mps2: 3.0\n    driver_response_time_s: 0.7\n    ttc_warning_s: 2.5\n    ttc_caution_s: 4\n"
      "    vehicle_length_m: 5.0\n",
      "m.yaml");
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  const MergedViewOptions& m = config->engine.merged_view;
  EXPECT_DOUBLE_EQ(m.stale_horizon_s, 0.5);
  EXPECT_DOUBLE_EQ(m.max_radius_m, 150.0);
  EXPECT_DOUBLE_EQ(m.vehicle_length_m, 5.0);
  EXPECT_DOUBLE_EQ(m.warnings.corridor_half_width_m, 1.2);
  EXPECT_DOUBLE_EQ(m.warnings.deceleration_mps2, 3.0);
  EXPECT_DOUBLE_EQ(m.warnings.driver_response_time_s, 0.7);
  EXPECT_DOUBLE_EQ(m.warnings.ttc_warning_s, 2.5);
  EXPECT_DOUBLE_EQ(m.warnings.ttc_caution_s, 4.0);

  auto c = ParseServerConfig("engine:\n  merged_view:\n    stale_s: 0.5\n", "u.yaml");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("u.yaml:3: engine.merged_view.stale_s: unknown key"), std::string::npos)
      << c.status().message();
  // A bound between two keys: the error names the key below `merged_view`, not its place in the structs.
  c = ParseServerConfig("engine:\n  merged_view: {ttc_warning_s: 3.0, ttc_caution_s: 2.0}\n", "v.yaml");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find(
                "v.yaml:2: engine.merged_view.ttc_caution_s: must be >= ttc_warning_s (3), got 2"),
            std::string::npos)
      << c.status().message();
  c = ParseServerConfig("engine:\n  merged_view: {max_radius_m: 50, warning_radius_m: 80}\n", "w.yaml");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("engine.merged_view.warning_radius_m: must be <= max_radius_m (50), got 80"),
            std::string::npos)
      << c.status().message();
  c = ParseServerConfig("engine:\n  merged_view: {warning_interval_s: 0.25}\n", "x.yaml");
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_DOUBLE_EQ(c->engine.merged_view.warning_interval_s, 0.25);
}

TEST(ServerConfigTest, OctoMapSectionIsReadAndChecked) {
  const auto config = ParseServerConfig(
      "engine:\n  octomap:\n    enabled: false\n    resolution_m: 0.1\n    max_range_m: 40.0\n    p_hit: 0.8\n"
      "    p_miss: 0.3\n    clamp_min_probability: 0.2\n    clamp_max_probability: 0.9\n",
      "o.yaml");
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  EXPECT_FALSE(config->engine.octomap_enabled);
  EXPECT_DOUBLE_EQ(config->engine.octomap.resolution_m, 0.1);
  EXPECT_DOUBLE_EQ(config->engine.octomap.max_range_m, 40.0);
  EXPECT_DOUBLE_EQ(config->engine.octomap.p_hit, 0.8);
  EXPECT_DOUBLE_EQ(config->engine.octomap.p_miss, 0.3);
  EXPECT_DOUBLE_EQ(config->engine.octomap.clamp_min_probability, 0.2);
  EXPECT_DOUBLE_EQ(config->engine.octomap.clamp_max_probability, 0.9);

  auto c = ParseServerConfig("engine:\n  octomap:\n    resolution: 0.1\n", "u.yaml");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("u.yaml:3: engine.octomap.resolution: unknown key"), std::string::npos)
      << c.status().message();
  c = ParseServerConfig("engine:\n  octomap: {p_miss: 0.7}\n", "r.yaml");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("engine.octomap.p_miss"), std::string::npos) << c.status().message();
  // IsValid: the open ends of the ranges.
  c = ParseServerConfig("engine:\n  octomap: {p_hit: 0.5}\n", "v.yaml");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("v.yaml:2: engine.octomap.p_hit: must be in (0.5, 1), got 0.5"), std::string::npos)
      << c.status().message();
  c = ParseServerConfig("engine:\n  octomap: {max_range_m: 0.0}\n", "v.yaml");
  EXPECT_NE(c.status().message().find("max_range_m"), std::string::npos) << c.status().message();
}

TEST(ServerConfigTest, LiveGridAndRoadBoundarySectionsAreReadAndChecked) {
  const auto config = ParseServerConfig(
      "engine:\n  live_grid: {resolution_m: 0.25, size_m: 80.0, half_life_s: 2.0}\n"
      "  road_boundaries:\n    enabled: false\n    segment_length_m: 8.0\n    band_width_m: 0.8\n"
      "    road_width_m: 7.5\n    use_width: false\n",
      "b.yaml");
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  EXPECT_DOUBLE_EQ(config->engine.live_grid.resolution_m, 0.25);
  EXPECT_DOUBLE_EQ(config->engine.live_grid.size_m, 80.0);
  EXPECT_DOUBLE_EQ(config->engine.live_grid.half_life_s, 2.0);
  EXPECT_FALSE(config->engine.road_boundaries_enabled);
  EXPECT_DOUBLE_EQ(config->engine.road_boundaries.segment_length_m, 8.0);
  EXPECT_DOUBLE_EQ(config->engine.road_boundaries.ransac.band_width_m, 0.8);
  EXPECT_DOUBLE_EQ(config->engine.road_boundaries.road_width_m, 7.5);
  EXPECT_FALSE(config->engine.road_boundaries.use_width);
  EXPECT_TRUE(config->engine.road_boundaries.use_tracking);

  auto c = ParseServerConfig("engine:\n  road_boundaries:\n    band_widht_m: 0.5\n", "u.yaml");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("u.yaml:3: engine.road_boundaries.band_widht_m: unknown key"), std::string::npos)
      << c.status().message();
  c = ParseServerConfig("engine:\n  live_grid:\n    forgetting: 0.5\n", "u.yaml");
  EXPECT_NE(c.status().message().find("engine.live_grid.forgetting: unknown key"), std::string::npos) << c.status().message();
  c = ParseServerConfig("engine:\n  road_boundaries:\n    use_width: sometimes\n", "t.yaml");
  EXPECT_NE(c.status().message().find("engine.road_boundaries.use_width"), std::string::npos) << c.status().message();
  // IsValid: consistency between keys.
  c = ParseServerConfig("engine:\n  road_boundaries: {roi_inner_m: 5.0, roi_outer_m: 3.0}\n", "v.yaml");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("v.yaml:2: engine.road_boundaries.roi_outer_m: must be > roi_inner_m (5), got 3"),
            std::string::npos)
      << c.status().message();
  c = ParseServerConfig("engine:\n  live_grid: {resolution_m: 1.0, size_m: 2.0}\n", "v.yaml");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("engine.live_grid.size_m: must be >= 4 * resolution_m (4), got 2"),
            std::string::npos)
      << c.status().message();
  c = ParseServerConfig("engine:\n  road_boundaries: {segment_length_m: 1.0}\n", "v.yaml");
  EXPECT_NE(c.status().message().find("engine.road_boundaries.segment_length_m: must be >= path_step_m (2), got 1"),
            std::string::npos)
      << c.status().message();
}

// Values inside a key's range that the options' IsValid refuses (open ends, bounds between keys): the error
// names the key, with the line of its value when the file has it.
TEST(ServerConfigTest, EveryOptionIsCheckedAndTheErrorNamesItsKey) {
  const struct {
    const char* yaml;
    const char* error;
  } cases[] = {
      {"engine:\n  insertion:\n    p_hit: 0.5\n", "c.yaml:3: engine.insertion.p_hit: must be in (0.5, 1), got 0.5"},
      {"engine:\n  grid:\n    min_log_odds: 0\n", "c.yaml:3: engine.grid.min_log_odds: must be < 0, got 0"},
      {"engine:\n  frontend:\n    filter:\n      double_bounce_range_tolerance_m: 0\n",
       "c.yaml:4: engine.frontend.filter.double_bounce_range_tolerance_m: must be > 0"},
      {"engine:\n  frontend:\n    tracker:\n      max_coast_s: 0\n", "c.yaml:4: engine.frontend.tracker.max_coast_s: must be > 0"},
      {"engine:\n  ekf:\n    history_s: 0.5\n", "c.yaml:3: engine.ekf.history_s: must be >= replay_window_s (1), got 0.5"},
      {"engine:\n  world_alignment:\n    max_first_fix_wait_s: 100\n",
       "c.yaml:3: engine.world_alignment.max_first_fix_wait_s: must be in [0, max_wait_s]"},
      {"engine:\n  local_slam:\n    scans_per_submap: 3\n", "c.yaml:3: engine.local_slam.scans_per_submap: must be even"},
      // A key the file does not give, made invalid by one it does: no line.
      {"engine:\n  ekf:\n    replay_window_s: 0.05\n", "c.yaml: engine.frontend.max_cycle_span_s: must not exceed"},
      {"engine:\n  road_boundaries:\n    occupied_probability: 0.5\n",
       "c.yaml:3: engine.road_boundaries.occupied_probability: must be in (0.5, 1), got 0.5"},
      {"engine:\n  pose_graph:\n    loop_angular_search_window_rad: 3.2\n",
       "c.yaml:3: engine.pose_graph.loop_angular_search_window_rad: must be in [0, pi]"},
      {"engine:\n  octomap: {clamp_min_probability: 0}\n",
       "c.yaml:2: engine.octomap.clamp_min_probability: must be in (0, 0.5), got 0"},
  };
  for (const auto& c : cases) {
    const auto config = ParseServerConfig(c.yaml, "c.yaml");
    ASSERT_FALSE(config.ok()) << c.yaml;
    EXPECT_EQ(config.status().code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(config.status().message().rfind(c.error, 0), 0u) << config.status().message();
  }
}

}  // namespace
}  // namespace fleetslam
