#include "core/engine/engine_options.h"

#include <cstring>
#include <string>
#include <utility>

#include "core/common/option_checks.h"

namespace fleetslam {
namespace {

// Options whose key in config/server.yaml (below `engine`, read by core/config/server_config.cc) is not their
// path in the option structs below the section that holds them.
constexpr std::pair<const char*, const char*> kKeyOfPath[] = {
    {"frontend.track_min_speed_mps", "frontend.tracker.track_min_speed_mps"},
    {"frontend.track_margin_along_m", "frontend.tracker.track_margin_along_m"},
    {"frontend.track_margin_across_m", "frontend.tracker.track_margin_across_m"},
    {"local_slam.ceres.translation_weight", "local_slam.translation_weight"},
    {"local_slam.ceres.rotation_weight", "local_slam.rotation_weight"},
    {"road_boundaries.ransac.band_width_m", "road_boundaries.band_width_m"},
    {"road_boundaries.edges.occupied_probability", "road_boundaries.occupied_probability"},
    {"pose_graph.solver.incremental_max_iterations", "pose_graph.incremental_max_iterations"},
    {"pose_graph.solver.full_max_iterations", "pose_graph.full_max_iterations"},
    {"pose_graph.loop_closure.search.linear_search_window_m", "pose_graph.loop_linear_search_window_m"},
    {"pose_graph.loop_closure.search.angular_search_window_rad", "pose_graph.loop_angular_search_window_rad"},
    {"pose_graph.loop_closure.search.min_score", "pose_graph.loop_min_score"},
    {"pose_graph.loop_closure_consistency.min_consistent", "pose_graph.loop_min_consistent"},
    {"merged_view.warnings.corridor_half_width_m", "merged_view.corridor_half_width_m"},
    {"merged_view.warnings.deceleration_mps2", "merged_view.deceleration_mps2"},
    {"merged_view.warnings.driver_response_time_s", "merged_view.driver_response_time_s"},
    {"merged_view.warnings.ttc_warning_s", "merged_view.ttc_warning_s"},
    {"merged_view.warnings.ttc_caution_s", "merged_view.ttc_caution_s"},
    {"merged_view.warnings.min_closing_speed_mps", "merged_view.min_closing_speed_mps"},
    {"merged_view.warnings.oncoming_speed_mps", "merged_view.oncoming_speed_mps"},
    {"merged_view.warnings.leader_max_distance_m", "merged_view.leader_max_distance_m"},
    {"merged_view.warnings.see_through_ttc_warning_s", "merged_view.see_through_ttc_warning_s"},
};

// "<path>: <message>" with the path replaced by its key.
std::string WithYamlKey(const std::string& error) {
  for (const auto& [path, key] : kKeyOfPath) {
    const std::size_t n = std::strlen(path);
    if (error.compare(0, n, path) == 0 && error.compare(n, 1, ":") == 0) return key + error.substr(n);
  }
  return error;
}

}  // namespace

bool EngineOptions::IsValid(std::string* error) const {
  std::string e;
  OptionChecks checks(&e);
  checks.AtLeast("worker_threads", worker_threads, 1)
      .AtLeast("queue_capacity_per_vehicle", queue_capacity_per_vehicle, 1)
      .AtLeast("enqueue_timeout_ms", enqueue_timeout_ms, 0)
      .AtLeast("max_batch_per_task", max_batch_per_task, 1)
      .Member("limits", limits)
      .Member("grid", grid)
      .Member("insertion", insertion)
      .Member("map_query", raster)
      .Member("frontend", trajectory.frontend)
      .Member("ekf", trajectory.ekf)
      .Member("world_alignment", trajectory.alignment)
      .Member("local_slam", trajectory.local_slam)
      // Its members valid, what TrajectoryBuilderOptions::IsValid has left to check is max_cycle_span_s, a key
      // of the section `frontend`.
      .Member("frontend", trajectory)
      .Member("world.geodetic_origin", default_origin)
      .Member("live_grid", live_grid)
      .Member("road_boundaries", road_boundaries)
      .Member("boundary_map", boundary_map)
      .Member("pose_graph", pose_graph)
      .Member("pose_graph.gnss_loss", pose_graph.gnss_loss)  // not checked by TrajectoryGraphOptions::IsValid
      .Member("octomap", octomap)
      .Member("merge", merge)
      .Member("merged_view", merged_view);
  if (!checks.ok() && error != nullptr) *error = WithYamlKey(e);
  return checks.ok();
}

}  // namespace fleetslam
