#include "core/config/server_config.h"

#include <fstream>
#include <limits>
#include <sstream>

#include "core/config/trajectory_config.h"
#include "core/config/yaml_section.h"

namespace fleetslam {
namespace {

// OK when `options` are valid (IsValid, which names the failing key first: "key: must be ..."); else
// INVALID_ARGUMENT with that key placed in section `s` (file, line and path).
template <typename Options>
Status CheckOptions(const YamlSection& s, const Options& options) {
  std::string error;
  if (options.IsValid(&error)) return Status::Ok();
  const std::string key = error.substr(0, error.find(": "));
  return InvalidArgument(s.WherePath(key) + error.substr(key.size()));
}

Status ReadServer(YamlSection s, ServerOptions* o) {
  FLEETSLAM_RETURN_IF_ERROR(s.Get("listen", &o->listen_address));
  auto tls = s.Child("tls");
  FLEETSLAM_RETURN_IF_ERROR(tls.status());
  FLEETSLAM_RETURN_IF_ERROR(tls->Get("cert_file", &o->tls.cert_file));
  FLEETSLAM_RETURN_IF_ERROR(tls->Get("key_file", &o->tls.key_file));
  FLEETSLAM_RETURN_IF_ERROR(tls->Get("client_ca_file", &o->tls.client_ca_file));
  FLEETSLAM_RETURN_IF_ERROR(tls->CheckNoUnknownKeys());
  FLEETSLAM_RETURN_IF_ERROR(s.Get("insecure", &o->insecure));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("tokens_file", &o->tokens_file));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("ack_every", &o->ack_every, 1, 100000));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("ack_interval_ms", &o->ack_interval_ms, 0, 60000));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_message_bytes", &o->max_message_bytes, 1024, 1024 * 1024 * 1024));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("grpc_threads", &o->grpc_threads, 2, 1024));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("shutdown_grace_s", &o->shutdown_grace_s, 0, 3600));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("processing_timeout_ms", &o->processing_timeout_ms, 1, 3600 * 1000));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("subscriber_queue", &o->subscriber_queue, 1, 1000000));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("log_level", &o->log_level));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("log_format", &o->log_format));
  if (o->log_format != "text" && o->log_format != "json") {
    return InvalidArgument("server.log_format: \"" + o->log_format + "\" is not one of text, json");
  }
  FLEETSLAM_RETURN_IF_ERROR(s.Get("state_dir", &o->state_dir));
  if (o->state_dir.empty()) return InvalidArgument("server.state_dir: must not be empty");
  FLEETSLAM_RETURN_IF_ERROR(s.Get("save_state_on_shutdown", &o->save_state_on_shutdown));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("durability", &o->durability));
  if (o->durability != "log" && o->durability != "none") {
    return InvalidArgument("server.durability: \"" + o->durability + "\" is not one of log, none");
  }
  FLEETSLAM_RETURN_IF_ERROR(s.Get("store_file", &o->store_file));
  if (o->store_file.empty()) return InvalidArgument("server.store_file: must not be empty");
  FLEETSLAM_RETURN_IF_ERROR(s.Get("store_max_mb", &o->store_max_mb, 0, 1024 * 1024));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("checkpoint_interval_s", &o->checkpoint_interval_s, 1, 7 * 24 * 3600));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("commit_wait_ms", &o->commit_wait_ms, 1, 600 * 1000));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("metrics_listen", &o->metrics_listen));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("keepalive_time_s", &o->keepalive_time_s, 1, 24 * 3600));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("keepalive_timeout_s", &o->keepalive_timeout_s, 1, 3600));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_connection_idle_s", &o->max_connection_idle_s, 0, 7 * 24 * 3600));
  auto limits = s.Child("limits");
  FLEETSLAM_RETURN_IF_ERROR(limits.status());
  FLEETSLAM_RETURN_IF_ERROR(limits->Get("max_streams", &o->limits.max_streams, 1, 1000000));
  FLEETSLAM_RETURN_IF_ERROR(limits->Get("max_streams_per_principal", &o->limits.max_streams_per_principal, 1, 1000000));
  FLEETSLAM_RETURN_IF_ERROR(
      limits->Get("max_messages_per_s_per_principal", &o->limits.max_messages_per_s_per_principal, 0.0, 1e9));
  FLEETSLAM_RETURN_IF_ERROR(limits->CheckNoUnknownKeys());
  FLEETSLAM_RETURN_IF_ERROR(CheckOptions(*limits, o->limits));
  if (!o->metrics_listen.empty() && o->metrics_listen.find(':') == std::string::npos) {
    return InvalidArgument("server.metrics_listen: \"" + o->metrics_listen +
                           "\" is not HOST:PORT (e.g. 127.0.0.1:9464; empty: no metrics endpoint)");
  }
  static const std::set<std::string> kLevels = {"trace", "debug", "info", "warn", "error"};
  if (kLevels.count(o->log_level) == 0) {
    return InvalidArgument("server.log_level: \"" + o->log_level + "\" is not one of trace, debug, info, warn, error");
  }
  return s.CheckNoUnknownKeys();
}

// `engine.live_grid` and `engine.road_boundaries`: the keys a user tunes; the rest keep the code defaults
// (core/mapping/live_grid.h, core/boundaries/road_boundary_tracker.h). Checked by EngineOptions::IsValid.
Status ReadLiveGrid(YamlSection s, LiveGridOptions* o) {
  FLEETSLAM_RETURN_IF_ERROR(s.Get("resolution_m", &o->resolution_m, 0.01, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("size_m", &o->size_m, 1.0, 10000.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("half_life_s", &o->half_life_s, 0.01, 3600.0));
  return s.CheckNoUnknownKeys();
}

Status ReadRoadBoundaries(YamlSection s, EngineOptions* e) {
  RoadBoundaryOptions* o = &e->road_boundaries;
  FLEETSLAM_RETURN_IF_ERROR(s.Get("enabled", &e->road_boundaries_enabled));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("frame_interval_s", &o->frame_interval_s, 0.0, 60.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("behind_m", &o->behind_m, 0.0, 500.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("ahead_m", &o->ahead_m, 0.0, 500.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("segment_length_m", &o->segment_length_m, 0.5, 500.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("roi_inner_m", &o->roi_inner_m, 0.0, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("roi_outer_m", &o->roi_outer_m, 0.1, 200.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("band_width_m", &o->ransac.band_width_m, 0.01, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("occupied_probability", &o->edges.occupied_probability, 0.5, 0.999));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("road_width_m", &o->road_width_m, 0.0, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("drop_after_m", &o->drop_after_m, 0.1, 100000.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("challenge_after_m", &o->challenge_after_m, 0.1, 100000.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("use_tracking", &o->use_tracking));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("use_width", &o->use_width));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("use_direction", &o->use_direction));
  return s.CheckNoUnknownKeys();
}

// `engine.pose_graph` (core/engine/trajectory_graph.h): the keys a user tunes; the rest keep the code defaults.
Status ReadPoseGraph(YamlSection s, TrajectoryGraphOptions* o) {
  FLEETSLAM_RETURN_IF_ERROR(s.Get("enabled", &o->enabled));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("optimize_every_n_nodes", &o->optimize_every_n_nodes, 1, 1000000));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("incremental_max_iterations", &o->solver.incremental_max_iterations, 1, 1000));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("full_max_iterations", &o->solver.full_max_iterations, 1, 100000));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("map_rebuild_interval_s", &o->map_rebuild_interval_s, 0.0, 86400.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("map_rebuild_max_busy_fraction", &o->map_rebuild_max_busy_fraction, 0.001, 1.0));
  // Named min_*_sigma_* until 0.1: they were never floors but standard deviations whose variances are added.
  for (const char* kind : {"odometry", "scan_match", "map_match"}) {
    for (const char* unit : {"m", "rad"}) {
      s.Renamed(std::string("min_") + kind + "_sigma_" + unit, std::string(kind) + "_added_sigma_" + unit);
    }
  }
  FLEETSLAM_RETURN_IF_ERROR(s.Get("odometry_added_sigma_m", &o->odometry_added_sigma_m, 1e-6, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("odometry_added_sigma_rad", &o->odometry_added_sigma_rad, 1e-7, 3.2));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("scan_match_added_sigma_m", &o->scan_match_added_sigma_m, 1e-6, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("scan_match_added_sigma_rad", &o->scan_match_added_sigma_rad, 1e-7, 3.2));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("map_match_added_sigma_m", &o->map_match_added_sigma_m, 1e-6, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("map_match_added_sigma_rad", &o->map_match_added_sigma_rad, 1e-7, 3.2));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("unmatched_insertion_sigma_m", &o->unmatched_insertion_sigma_m, 1e-6, 1000.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("unmatched_insertion_sigma_rad", &o->unmatched_insertion_sigma_rad, 1e-7, 3.2));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("gnss_priors", &o->gnss_priors));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("loop_closure", &o->loop_closure));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("loop_closure_every_n_nodes", &o->loop_closure_every_n_nodes, 1, 1000000));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_loop_candidates_per_node", &o->max_loop_candidates_per_node, 1, 1000));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("loop_search_radius_m", &o->loop_search_radius_m, 0.1, 10000.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("loop_linear_search_window_m", &o->matcher.search.linear_search_window_m, 0.1, 1000.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("loop_angular_search_window_rad", &o->matcher.search.angular_search_window_rad, 0.001, 3.2));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("loop_min_score", &o->matcher.search.min_score, 0.0, 1.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("loop_min_consistent", &o->consistency.min_consistent, std::size_t{1}, std::size_t{1000}));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("loop_window_growth_m_per_m", &o->loop_window_growth_m_per_m, 0.0, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("loop_window_growth_rad_per_m", &o->loop_window_growth_rad_per_m, 0.0, 1.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_loop_window_m", &o->max_loop_window_m, 0.0, 1000.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_loop_window_rad", &o->max_loop_window_rad, 0.0, 3.2));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("loop_closure_dcs_sigma", &o->loop_closure_dcs_sigma, 0.0, 1000.0));
  return s.CheckNoUnknownKeys();
}

// `engine.octomap`: the 3D occupancy of each map from point clouds (core/mapping/octo_map_3d.h). Ranges here
// are the keys' own; OctoMap3dOptions::IsValid (through EngineOptions::IsValid) states the exact bounds.
Status ReadOctoMap(YamlSection s, EngineOptions* e) {
  OctoMap3dOptions* o = &e->octomap;
  FLEETSLAM_RETURN_IF_ERROR(s.Get("enabled", &e->octomap_enabled));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("resolution_m", &o->resolution_m, 0.001, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_range_m", &o->max_range_m, 0.0, 1000.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("p_hit", &o->p_hit, 0.5, 1.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("p_miss", &o->p_miss, 0.0, 0.5));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("clamp_min_probability", &o->clamp_min_probability, 0.0, 0.5));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("clamp_max_probability", &o->clamp_max_probability, 0.5, 1.0));
  return s.CheckNoUnknownKeys();
}

// `engine.merge` (core/engine/vehicle_merge.h, core/merging/map_merge_search.h; docs/fleet.md).
Status ReadMerge(YamlSection s, MergeOptions* o) {
  MapMergeSearchOptions* m = &o->search;
  FLEETSLAM_RETURN_IF_ERROR(s.Get("enabled", &o->enabled));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("fleet_closures", &o->fleet_closures));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("min_search_score", &m->search.min_score, 0.0, 1.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("branch_and_bound_depth", &m->search.branch_and_bound_depth, 1, 12));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_query_points", &m->max_query_points, std::size_t{3}, std::size_t{100000}));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("min_refined_probability", &m->min_refined_probability, 0.0, 1.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("icp_max_correspondence_m", &m->icp.max_correspondence_m, 0.01, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("min_inlier_fraction", &m->min_inlier_fraction, 0.0, 1.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_icp_csm_translation_m", &m->max_icp_csm_translation_m, 0.0, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_icp_csm_rotation_rad", &m->max_icp_csm_rotation_rad, 0.0, 3.2));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("consistency_translation_m", &m->consistency.translation_tolerance_m, 0.0, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("consistency_rotation_rad", &m->consistency.rotation_tolerance_rad, 0.0, 3.2));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("min_consistent", &m->consistency.min_consistent, std::size_t{1}, std::size_t{100}));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_cached_targets", &m->max_cached_targets, 1, 100000));
  return s.CheckNoUnknownKeys();
}

// `engine.merged_view` (core/engine/merged_view.h, collision_warning.h; docs/fleet.md "Merged views"). Ranges
// here are the keys' own; MergedViewOptions::IsValid (through EngineOptions::IsValid) checks how they relate.
Status ReadMergedView(YamlSection s, MergedViewOptions* o) {
  CollisionWarningOptions* w = &o->warnings;
  FLEETSLAM_RETURN_IF_ERROR(s.Get("stale_horizon_s", &o->stale_horizon_s, 0.001, 3600.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_radius_m", &o->max_radius_m, 1.0, 2000.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("association_gate_m", &o->association_gate_m, 0.0, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("acceleration_stddev_mps2", &o->acceleration_stddev_mps2, 0.0, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("vehicle_position_stddev_m", &o->vehicle_position_stddev_m, 0.0, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("vehicle_length_m", &o->vehicle_length_m, 0.1, 50.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("vehicle_width_m", &o->vehicle_width_m, 0.1, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("vehicle_center_offset_m", &o->vehicle_center_offset_m, -50.0, 50.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("corridor_half_width_m", &w->corridor_half_width_m, 0.01, 50.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("deceleration_mps2", &w->deceleration_mps2, 0.01, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("driver_response_time_s", &w->driver_response_time_s, 0.0, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("ttc_warning_s", &w->ttc_warning_s, 0.01, 60.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("ttc_caution_s", &w->ttc_caution_s, 0.01, 60.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("min_closing_speed_mps", &w->min_closing_speed_mps, 0.0, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("oncoming_speed_mps", &w->oncoming_speed_mps, 0.0, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("leader_max_distance_m", &w->leader_max_distance_m, 0.0, 1000.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("see_through_ttc_warning_s", &w->see_through_ttc_warning_s, 0.0, 60.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("warning_interval_s", &o->warning_interval_s, 0.0, 3600.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("warning_radius_m", &o->warning_radius_m, 1.0, 2000.0));
  return s.CheckNoUnknownKeys();
}

Status ReadEngine(YamlSection s, EngineOptions* o) {
  FLEETSLAM_RETURN_IF_ERROR(s.Get("worker_threads", &o->worker_threads, 1, 256));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("queue_capacity_per_vehicle", &o->queue_capacity_per_vehicle, std::size_t{1},
                                  std::size_t{1} << 24));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("enqueue_timeout_ms", &o->enqueue_timeout_ms, 0, 3600 * 1000));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_batch_per_task", &o->max_batch_per_task, 1, 1 << 20));

  auto limits = s.Child("limits");
  FLEETSLAM_RETURN_IF_ERROR(limits.status());
  FLEETSLAM_RETURN_IF_ERROR(limits->Get("max_detections_per_scan", &o->limits.max_detections_per_scan,
                                        std::size_t{1}, std::size_t{1} << 20));
  FLEETSLAM_RETURN_IF_ERROR(limits->Get("max_points_per_cloud", &o->limits.max_points_per_cloud, std::size_t{1},
                                        std::size_t{1} << 26));
  FLEETSLAM_RETURN_IF_ERROR(limits->Get("fov_tolerance_rad", &o->limits.fov_tolerance_rad, 0.0, 1.0));
  FLEETSLAM_RETURN_IF_ERROR(limits->Get("range_tolerance_m", &o->limits.range_tolerance_m, 0.0, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(limits->Get("max_seq_gap", &o->limits.max_seq_gap, std::size_t{0},
                                        std::numeric_limits<std::size_t>::max()));
  FLEETSLAM_RETURN_IF_ERROR(limits->Get("max_future_stamp_s", &o->limits.max_future_stamp_s, 0.0, 1e9));
  FLEETSLAM_RETURN_IF_ERROR(limits->Get("max_vehicles", &o->max_vehicles, std::size_t{1}, std::size_t{1} << 24));
  FLEETSLAM_RETURN_IF_ERROR(limits->Get("max_maps", &o->max_maps, std::size_t{1}, std::size_t{1} << 24));
  FLEETSLAM_RETURN_IF_ERROR(limits->CheckNoUnknownKeys());

  auto grid = s.Child("grid");
  FLEETSLAM_RETURN_IF_ERROR(grid.status());
  FLEETSLAM_RETURN_IF_ERROR(grid->Get("resolution_m", &o->grid.resolution_m, 0.01, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(grid->Get("tile_size_cells", &o->grid.tile_size_cells, 8, 4096));
  FLEETSLAM_RETURN_IF_ERROR(grid->Get("min_log_odds", &o->grid.min_log_odds, -50.0f, 0.0f));
  FLEETSLAM_RETURN_IF_ERROR(grid->Get("max_log_odds", &o->grid.max_log_odds, 0.0f, 50.0f));
  FLEETSLAM_RETURN_IF_ERROR(grid->CheckNoUnknownKeys());

  auto ins = s.Child("insertion");
  FLEETSLAM_RETURN_IF_ERROR(ins.status());
  FLEETSLAM_RETURN_IF_ERROR(ins->Get("p_hit", &o->insertion.p_hit, 0.5, 0.99));
  FLEETSLAM_RETURN_IF_ERROR(ins->Get("p_free", &o->insertion.p_free, 0.01, 0.5));
  FLEETSLAM_RETURN_IF_ERROR(ins->Get("min_range_sigma_m", &o->insertion.min_range_sigma_m, 0.0, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(ins->Get("max_free_ray_m", &o->insertion.max_free_ray_m, 0.0, 1000.0));
  FLEETSLAM_RETURN_IF_ERROR(
      ins->Get("stop_free_at_probability", &o->insertion.stop_free_at_probability, 0.0, 0.999));
  FLEETSLAM_RETURN_IF_ERROR(ins->CheckNoUnknownKeys());

  auto query = s.Child("map_query");
  FLEETSLAM_RETURN_IF_ERROR(query.status());
  FLEETSLAM_RETURN_IF_ERROR(query->Get("max_cells", &o->raster.max_cells, std::size_t{1}, std::size_t{1} << 32));
  FLEETSLAM_RETURN_IF_ERROR(query->CheckNoUnknownKeys());

  auto world = s.Child("world");
  FLEETSLAM_RETURN_IF_ERROR(world.status());
  auto origin = world->Child("geodetic_origin");
  FLEETSLAM_RETURN_IF_ERROR(origin.status());
  FLEETSLAM_RETURN_IF_ERROR(origin->Get("latitude_deg", &o->default_origin.latitude_deg, -90.0, 90.0));
  FLEETSLAM_RETURN_IF_ERROR(origin->Get("longitude_deg", &o->default_origin.longitude_deg, -180.0, 180.0));
  FLEETSLAM_RETURN_IF_ERROR(origin->Get("altitude_m", &o->default_origin.altitude_m, -1e4, 1e5));
  FLEETSLAM_RETURN_IF_ERROR(origin->CheckNoUnknownKeys());
  FLEETSLAM_RETURN_IF_ERROR(world->CheckNoUnknownKeys());
  auto live = s.Child("live_grid");
  FLEETSLAM_RETURN_IF_ERROR(live.status());
  FLEETSLAM_RETURN_IF_ERROR(ReadLiveGrid(*live, &o->live_grid));
  auto boundaries = s.Child("road_boundaries");
  FLEETSLAM_RETURN_IF_ERROR(boundaries.status());
  FLEETSLAM_RETURN_IF_ERROR(ReadRoadBoundaries(*boundaries, o));
  auto octomap = s.Child("octomap");
  FLEETSLAM_RETURN_IF_ERROR(octomap.status());
  FLEETSLAM_RETURN_IF_ERROR(ReadOctoMap(*octomap, o));
  auto pose_graph = s.Child("pose_graph");
  FLEETSLAM_RETURN_IF_ERROR(pose_graph.status());
  FLEETSLAM_RETURN_IF_ERROR(ReadPoseGraph(*pose_graph, &o->pose_graph));
  auto merge = s.Child("merge");
  FLEETSLAM_RETURN_IF_ERROR(merge.status());
  FLEETSLAM_RETURN_IF_ERROR(ReadMerge(*merge, &o->merge));
  auto merged_view = s.Child("merged_view");
  FLEETSLAM_RETURN_IF_ERROR(merged_view.status());
  FLEETSLAM_RETURN_IF_ERROR(ReadMergedView(*merged_view, &o->merged_view));
  FLEETSLAM_RETURN_IF_ERROR(ReadTrajectoryOptions(s, &o->trajectory));
  FLEETSLAM_RETURN_IF_ERROR(s.CheckNoUnknownKeys());
  // Every option, including those the file does not hold, in its valid range; the error names the key.
  return CheckOptions(s, *o);
}

}  // namespace

StatusOr<ServerConfig> ParseServerConfig(const std::string& yaml_text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    return InvalidArgument(file + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  ServerConfig config;
  YamlSection top(root, file, "");
  FLEETSLAM_RETURN_IF_ERROR(top.CheckIsMap());
  auto server = top.Child("server");
  FLEETSLAM_RETURN_IF_ERROR(server.status());
  FLEETSLAM_RETURN_IF_ERROR(ReadServer(*server, &config.server));
  auto engine = top.Child("engine");
  FLEETSLAM_RETURN_IF_ERROR(engine.status());
  FLEETSLAM_RETURN_IF_ERROR(ReadEngine(*engine, &config.engine));
  FLEETSLAM_RETURN_IF_ERROR(top.CheckNoUnknownKeys());
  return config;
}

Status CheckTransportSecurity(const ServerOptions& o) {
  const TlsOptions& tls = o.tls;
  if (tls.enabled() && (tls.cert_file.empty() || tls.key_file.empty())) {
    return FailedPrecondition(std::string("server.tls: ") + (tls.cert_file.empty() ? "cert_file" : "key_file") +
                              " is missing (TLS needs the certificate and its key; --tls-cert, --tls-key)");
  }
  if (tls.mutual() && !tls.enabled()) {
    return FailedPrecondition("server.tls.client_ca_file (--tls-client-ca) needs server.tls.cert_file and key_file");
  }
  if (tls.enabled() && o.insecure) {
    return FailedPrecondition("server.insecure: true and server.tls both set: choose TLS or plain text");
  }
  if (!tls.enabled() && !o.insecure) {
    return FailedPrecondition(
        "no transport security: set server.tls.cert_file and key_file (--tls-cert, --tls-key), or server.insecure: "
        "true (--insecure) to serve plain text (docs/security.md)");
  }
  if (tls.enabled() && o.tokens_file.empty()) {
    return FailedPrecondition(
        "server.tls is set but server.tokens_file (--tokens) is not: no caller could be given a role; without a "
        "tokens file only server.insecure: true serves, and then every caller is the operator (docs/security.md)");
  }
  return Status::Ok();
}

StatusOr<ServerConfig> LoadServerConfig(const std::string& path) {
  std::ifstream f(path);
  if (!f) return NotFound("config file " + path + " cannot be read");
  std::stringstream buffer;
  buffer << f.rdbuf();
  return ParseServerConfig(buffer.str(), path);
}

}  // namespace fleetslam
