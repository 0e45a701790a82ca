// `fleetslam eval ...`: scores results against ground truth (simulator truth files, the ground truth of converted
// dataset logs) or a reference trajectory.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>

#include "client/commands/cli_util.h"
#include "client/commands/commands.h"
#include "client/dataset/nuscenes_log.h"
#include "client/merges_file.h"
#include "core/config/server_config.h"
#include "core/dataset/doppler_eval.h"
#include "core/eval/boundary_metrics.h"
#include "core/eval/fleet_merge_metrics.h"
#include "core/eval/map_metrics.h"
#include "core/eval/merge_metrics.h"
#include "core/eval/trajectory_metrics.h"
#include "core/io/map_image.h"
#include "tools/sim/truth.h"

namespace fleetslam::cli {
namespace {

// A value, or null when there is none.
nlohmann::json OptionalJson(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

// The reference trajectory: a TUM file, or one vehicle of a truth file (named, or guessed from the estimate's
// file name trajectory_<vehicle>.tum, or the only vehicle).
StatusOr<std::vector<StampedPose2d>> ReadReference(const std::string& path, std::string vehicle, const std::string& estimate) {
  if (!sim::IsTruthFile(path)) return ReadTumFile(path);
  auto truth = sim::ReadTruth(path);
  if (!truth.ok()) return truth.status();
  if (vehicle.empty()) {
    const std::string stem = std::filesystem::path(estimate).stem().string();
    if (stem.rfind("trajectory_", 0) == 0) vehicle = stem.substr(11);
    else if (truth->poses.size() == 1) vehicle = truth->poses.begin()->first;
  }
  const auto it = truth->poses.find(vehicle);
  if (it == truth->poses.end()) {
    std::string known;
    for (const auto& [id, p] : truth->poses) known += (known.empty() ? "" : ", ") + id;
    return InvalidArgument("--vehicle: \"" + vehicle + "\" is not in " + path + " (vehicles: " + known + ")");
  }
  return it->second;
}

nlohmann::json LabelScoreJson(const LabelScore& s) {
  return {{"precision", s.precision()}, {"recall", s.recall()}, {"true_positives", s.true_positives},
          {"false_positives", s.false_positives}, {"false_negatives", s.false_negatives},
          {"true_negatives", s.true_negatives}};
}

nlohmann::json FilterCountsJson(const FilterCounts& c) {
  nlohmann::json j = {{"input", c.input}};
  for (int i = 0; i < kNumRejectReasons; ++i) j[RejectReasonName(static_cast<RejectReason>(i))] = c.by_reason[i];
  return j;
}

// The targets for `eval doppler`.
constexpr double kSpeedRmseTargetMps = 0.15, kYawRateRmseTargetDps = 1.5, kLabelTarget = 0.8;

// "Dynamic" in the headline figures is what the front end outputs as moving objects: detections of a
// DBSCAN cluster (seed 000 Algorithm 1 clusters the moving detections and discards the noise). Moving by
// Doppler alone (clustered or isolated) is reported under doppler_*.
nlohmann::json DopplerReportJson(const DopplerEvalReport& r, double eval_range_m) {
  const LabelScore& dynamic = r.clustered_labels;
  nlohmann::json invalid_cycles = nlohmann::json::array();
  for (const DopplerCycleRecord& c : r.cycles) {
    if (!c.valid) invalid_cycles.push_back({{"stamp_ns", c.stamp_ns}, {"scans", c.num_scans}, {"failure", c.failure}});
  }
  return {
      {"scene", r.scene_name}, {"cycle_mode", DopplerCycleModeName(r.cycle_mode)},
      {"num_cycles", r.num_cycles}, {"num_valid_cycles", r.num_valid_cycles},
      {"valid_cycle_fraction", r.valid_cycle_fraction}, {"invalid_cycles", invalid_cycles},
      {"speed_rmse_mps", r.speed_rmse_mps}, {"longitudinal_rmse_mps", r.longitudinal_rmse_mps},
      {"lateral_rmse_mps", r.lateral_rmse_mps}, {"yaw_rate_rmse_dps", r.yaw_rate_rmse_dps},
      {"yaw_rate_mean_error_dps", r.yaw_rate_mean_error_dps},
      {"longitudinal_mean_error_mps", r.longitudinal_mean_error_mps},
      {"lateral_mean_error_mps", r.lateral_mean_error_mps},
      {"speed_max_abs_error_mps", r.speed_max_abs_error_mps},
      {"yaw_rate_max_abs_error_dps", r.yaw_rate_max_abs_error_dps},
      {"speed_error_over_sigma_rms", r.speed_error_over_sigma_rms},
      {"yaw_rate_error_over_sigma_rms", r.yaw_rate_error_over_sigma_rms},
      {"distance_radar_m", r.distance_radar_m}, {"distance_truth_m", r.distance_truth_m},
      {"eval_range_m", eval_range_m},
      {"dynamic_definition", "clustered: moving by Doppler and in a DBSCAN cluster (seed 000 Algorithm 1, noise "
                             "discarded), within eval_range_m"},
      {"dynamic_precision", r.dynamic_precision}, {"dynamic_recall", r.dynamic_recall},
      {"doppler_dynamic_precision", r.doppler_labels.precision()},
      {"doppler_dynamic_recall", r.doppler_labels.recall()},
      {"labels", {{"clustered", LabelScoreJson(r.clustered_labels)},
                  {"doppler", LabelScoreJson(r.doppler_labels)},
                  {"doppler_all_ranges", LabelScoreJson(r.doppler_labels_all_ranges)}}},
      {"radially_observable_moving", r.radially_observable_moving},
      {"doppler_recall_radially_observable", r.dynamic_recall_radially_observable},
      {"detections_unknown_truth", r.detections_unknown_truth},
      {"detections_unlabelled", r.detections_unlabelled},
      {"filter_counts", FilterCountsJson(r.filter_counts)},
      {"targets_met", {{"speed_rmse_mps", r.speed_rmse_mps < kSpeedRmseTargetMps},
                       {"yaw_rate_rmse_dps", r.yaw_rate_rmse_dps < kYawRateRmseTargetDps},
                       {"dynamic_precision", dynamic.precision() > kLabelTarget},
                       {"dynamic_recall", dynamic.recall() > kLabelTarget}}}};
}

}  // namespace

int EvalTrajectory(const Global& g, const EvalOptions& o) {
  auto reference = ReadReference(o.reference, o.vehicle, o.estimate);
  if (!reference.ok()) return Fail("eval trajectory", reference.status());
  auto estimate = ReadTumFile(o.estimate);
  if (!estimate.ok()) return Fail("eval trajectory", estimate.status());
  TrajectoryMetricsOptions options;
  options.rpe_delta_s = o.rpe_delta_s;
  options.segment_m = o.segment_m;
  const auto m = EvaluateTrajectory(*reference, *estimate, options);
  if (!m.ok()) return Fail("eval trajectory", m.status());
  std::optional<MapRelativeError> map_relative;
  if (!o.map_estimate.empty()) {
    auto map_reference = ReadReference(o.map_reference.empty() ? o.reference : o.map_reference, o.map_vehicle.empty() ? o.vehicle : o.map_vehicle, o.map_estimate);
    if (!map_reference.ok()) return Fail("eval trajectory: --map-reference", map_reference.status());
    auto map_estimate = ReadTumFile(o.map_estimate);
    if (!map_estimate.ok()) return Fail("eval trajectory: --map-estimate", map_estimate.status());
    auto r = EvaluateMapRelative(*reference, *estimate, *map_reference, *map_estimate, options);
    if (!r.ok()) return Fail("eval trajectory: map-relative error", r.status());
    map_relative = *r;
  }
  nlohmann::json j = {{"matched_poses", m->matched_poses}, {"ate_rmse_m", m->ate_rmse_m}, {"ate_max_m", m->ate_max_m},
                            {"world_rmse_m", m->world_rmse_m},
                            {"rpe_delta_s", options.rpe_delta_s}, {"rpe_trans_m", m->rpe_trans_m},
                            {"rpe_rot_deg", m->rpe_rot_deg}, {"rpe_pairs", m->rpe_pairs},
                            {"segment_m", options.segment_m}, {"drift_pct", OptionalJson(m->drift_pct)},
                            {"drift_rot_deg_per_100m", OptionalJson(m->drift_rot_deg_per_100m)},
                            {"drift_segments", m->drift_segments}, {"reference_length_m", m->reference_length_m},
                            {"segment_drift_pct", OptionalJson(m->segment_drift_pct)},
                            {"segment_drift_rot_deg_per_100m", OptionalJson(m->segment_drift_rot_deg_per_100m)},
                            {"segment_drift_segments", m->segment_drift_segments},
                            {"segment_drift_lengths_m", m->segment_drift_lengths_m}};
  if (!m->drift_pct) j["drift_note"] = m->drift_note;
  if (map_relative) {
    j["map_relative_rmse_m"] = map_relative->rmse_m;
    j["map_relative_poses"] = map_relative->compared_poses;
  }
  if (g.json) PrintJson(j);
  else {
    char drift[200];
    if (m->drift_pct) {
      std::snprintf(drift, sizeof(drift), "drift %.2f %% over %.0f m segments", *m->drift_pct, options.segment_m);
    } else {
      std::snprintf(drift, sizeof(drift), "drift n/a (%s)", m->drift_note.c_str());
    }
    char segment[200] = "";
    if (m->segment_drift_pct) {
      std::snprintf(segment, sizeof(segment), ", KITTI segment drift %.2f %% / %.3f deg per 100 m (%zu segments of %g-%g m)",
                    *m->segment_drift_pct, *m->segment_drift_rot_deg_per_100m, m->segment_drift_segments,
                    m->segment_drift_lengths_m.front(), m->segment_drift_lengths_m.back());
    }
    std::printf("ATE %.3f m (max %.3f), RPE over %.1f s: %.3f m / %.3f deg, %s%s (%zu poses matched)\n", m->ate_rmse_m,
                m->ate_max_m, options.rpe_delta_s, m->rpe_trans_m, m->rpe_rot_deg, drift, segment, m->matched_poses);
  }
  return 0;
}

int EvalMap(const Global& g, const EvalOptions& o) {
  auto truth = sim::ReadTruth(o.reference);
  if (!truth.ok()) return Fail("eval map", truth.status());
  auto map = ReadMapServerMap(o.map_dir + "/map.yaml");
  if (!map.ok()) return Fail("eval map", map.status());
  MapMetricsOptions options;
  options.tolerance_m = o.tolerance_m;
  const auto m = EvaluateMap(*map, truth->SurfacePoints(0.5 * map->resolution_m), options);
  if (!m.ok()) return Fail("eval map", m.status());
  const nlohmann::json j = {{"precision", m->precision}, {"recall", m->recall}, {"f1", m->f1},
                            {"tolerance_m", options.tolerance_m}, {"occupied_percent", options.occupied_percent},
                            {"estimated_occupied_cells", m->estimated_occupied}, {"reference_cells", m->reference_cells},
                            {"reference_observed_cells", m->reference_observed}, {"observed_fraction", m->observed_fraction}};
  if (g.json) PrintJson(j);
  else std::printf("map: precision %.3f, recall %.3f, F1 %.3f at %.2f m tolerance (%.0f %% of true surfaces observed)\n",
                   m->precision, m->recall, m->f1, options.tolerance_m, 100.0 * m->observed_fraction);
  return 0;
}

namespace {

// `eval merge --estimate FILE`: one relative pose.
int EvalMergeRelativePose(const Global& g, const EvalOptions& o) {
  auto truth = sim::ReadTruth(o.reference);
  if (!truth.ok()) return Fail("eval merge", truth.status());
  std::ifstream f(o.estimate);
  if (!f) return Fail("eval merge", NotFound("cannot read " + o.estimate));
  try {
    // {"vehicle_a": "...", "vehicle_b": "...", "stamp_ns": N, "T_a_b": {"x_m":..,"y_m":..,"yaw_rad":..}}
    const auto e = nlohmann::json::parse(f);
    const std::string a = e.at("vehicle_a"), b = e.at("vehicle_b");
    const int64_t stamp = e.at("stamp_ns");
    const Rigid2d est({e.at("T_a_b").at("x_m").get<double>(), e.at("T_a_b").at("y_m").get<double>()},
                      e.at("T_a_b").at("yaw_rad").get<double>());
    if (!truth->poses.count(a) || !truth->poses.count(b)) {
      return Fail("eval merge", InvalidArgument("vehicles " + a + " / " + b + " are not both in " + o.reference));
    }
    const auto pa = InterpolatePose(truth->poses.at(a), stamp, 0.5), pb = InterpolatePose(truth->poses.at(b), stamp, 0.5);
    if (!pa || !pb) return Fail("eval merge", InvalidArgument("stamp_ns outside the truth's time span"));
    const auto err = EvaluateRelativePose(est, pa->inverse() * *pb);
    const nlohmann::json j = {{"translation_error_m", err.translation_m}, {"orientation_error_deg", err.orientation_deg}};
    if (g.json) PrintJson(j);
    else std::printf("relative pose %s -> %s: %.3f m, %.3f deg\n", a.c_str(), b.c_str(), err.translation_m, err.orientation_deg);
    return 0;
  } catch (const nlohmann::json::exception& ex) {
    return Fail("eval merge", InvalidArgument(o.estimate + ": " + ex.what()));
  }
}

nlohmann::json PoseJson(const Rigid2d& T) { return {{"x_m", T.x_m()}, {"y_m", T.y_m()}, {"yaw_rad", T.yaw_rad()}}; }

std::string OptionalText(const std::optional<double>& v, const char* format) {
  if (!v) return "n/a";
  char text[64];
  std::snprintf(text, sizeof(text), format, *v);
  return text;
}

// `eval merge --run DIR`: every vehicle of the truth that has a trajectory in DIR (core/eval/fleet_merge_metrics.h).
int EvalMergeRun(const Global& g, const EvalOptions& o) {
  const char* what = "eval merge";
  auto truth = sim::ReadTruth(o.reference);
  if (!truth.ok()) return Fail(what, truth.status());
  std::error_code ec;
  if (!std::filesystem::is_directory(o.run_dir, ec)) {
    return Fail(what, NotFound("--run: " + o.run_dir + " is not a directory (fleetslam run --out, fleetslam export)"));
  }
  const std::string merges_path = o.run_dir + "/" + kMergesFileName;
  std::optional<MergesFile> merges;
  if (std::filesystem::exists(merges_path, ec)) {
    auto m = ReadMergesFile(merges_path);
    if (!m.ok()) return Fail(what, m.status());
    merges = *std::move(m);
  }
  std::vector<FleetMergeVehicle> vehicles;
  std::vector<std::string> missing;
  for (const auto& [id, poses] : truth->poses) {
    const std::string path = o.run_dir + "/trajectory_" + id + ".tum";
    if (!std::filesystem::exists(path, ec)) {
      missing.push_back(id);
      continue;
    }
    auto estimate = ReadTumFile(path);
    if (!estimate.ok()) return Fail(what, estimate.status());
    FleetMergeVehicle& v = vehicles.emplace_back();
    v.vehicle_id = id;
    v.reference = poses;
    v.estimate = *std::move(estimate);
    if (merges) {
      // A vehicle the run's merges.json does not list stays unknown.
      if (const auto it = merges->vehicles.find(id); it != merges->vehicles.end()) v.merge = it->second.state;
    }
  }
  for (const std::string& id : missing) {
    std::fprintf(stderr, "fleetslam: %s: warning: %s has no trajectory_%s.tum: vehicle %s not scored\n", what,
                 o.run_dir.c_str(), id.c_str(), id.c_str());
  }
  if (vehicles.empty()) {
    return Fail(what, NotFound(o.run_dir + " holds no trajectory_<vehicle>.tum of any vehicle of " + o.reference));
  }
  const auto m = EvaluateFleetMerge(vehicles);
  if (!m.ok()) return Fail(what, m.status().WithContext(o.reference + " vs " + o.run_dir));
  // Every vehicle of the truth: one without a trajectory has not merged into the run's map either.
  const bool all_merged = m->all_merged && missing.empty();

  const auto merged_json = [](const std::optional<bool>& b) {
    return b ? nlohmann::json(*b) : nlohmann::json(nullptr);
  };
  nlohmann::json pairs = nlohmann::json::array(), scored = nlohmann::json::array();
  for (const FleetMergePairScore& p : m->pairs) {
    pairs.push_back({{"vehicle_a", p.vehicle_a}, {"vehicle_b", p.vehicle_b}, {"merged", merged_json(p.merged)},
                     {"translation_error_m", p.translation_error_m}, {"orientation_error_deg", p.orientation_error_deg},
                     {"merge_data_time_s", OptionalJson(p.merge_data_time_s)},
                     {"merge_compute_ms", OptionalJson(p.merge_compute_ms)}});
  }
  for (const FleetMergeVehicleScore& v : m->vehicles) {
    scored.push_back({{"vehicle_id", v.vehicle_id}, {"poses_used", v.poses_used}, {"ate_rmse_m", v.ate_rmse_m},
                      {"T_reference_estimate", PoseJson(v.T_reference_estimate)},
                      {"merged", v.merge ? nlohmann::json(v.merge->merged) : nlohmann::json(nullptr)},
                      {"method", v.merge ? nlohmann::json(v.merge->method) : nlohmann::json(nullptr)},
                      {"merged_at_data_s",
                       v.merge ? OptionalJson(v.merge->merged_at_data_s) : nlohmann::json(nullptr)}});
  }
  if (g.json) {
    PrintJson({{"pairs", pairs}, {"all_merged", all_merged}, {"fleet_ate_rmse_m", m->fleet_ate_rmse_m},
               {"poses_used", m->poses_used}, {"vehicles", scored}, {"missing_vehicles", missing},
               {"merges_file", merges ? nlohmann::json(merges_path) : nlohmann::json(nullptr)}});
    return 0;
  }
  for (const FleetMergePairScore& p : m->pairs) {
    std::string merged = !p.merged ? (merges ? "merge unknown" : "merge unknown (no merges.json)")
                                   : (*p.merged ? "merged" : "not merged");
    if (p.merge_data_time_s) {
      merged += " after " + OptionalText(p.merge_data_time_s, "%.1f") + " s of data (" +
                OptionalText(p.merge_compute_ms, "%.1f") + " ms per attempt)";
    }
    std::printf("%s / %s: %.3f m, %.3f deg; %s\n", p.vehicle_a.c_str(), p.vehicle_b.c_str(), p.translation_error_m,
                p.orientation_error_deg, merged.c_str());
  }
  std::string missing_text;
  for (const std::string& id : missing) missing_text += (missing_text.empty() ? "" : ", ") + id;
  std::printf("fleet of %zu vehicles (%zu poses): ATE %.3f m in one frame; all merged: %s%s%s\n", m->vehicles.size(),
              m->poses_used, m->fleet_ate_rmse_m,
              all_merged ? "yes" : (merges ? "no" : "no (unknown: no merges.json in the run)"),
              missing.empty() ? "" : "; no trajectory of ", missing_text.c_str());
  return 0;
}

}  // namespace

int EvalMerge(const Global& g, const EvalOptions& o) {
  if (o.estimate.empty() == o.run_dir.empty()) {
    return Fail("eval merge", InvalidArgument("give exactly one of --estimate FILE (one relative pose) and --run DIR "
                                              "(a run's vehicles)")) + 1;
  }
  return o.estimate.empty() ? EvalMergeRun(g, o) : EvalMergeRelativePose(g, o);
}

int EvalBoundaries(const Global& g, const EvalOptions& o) {
  auto truth = sim::ReadTruth(o.reference);
  if (!truth.ok()) return Fail("eval boundaries", truth.status());
  const std::string frames_path = o.run_dir + "/boundary_frames.json";
  std::ifstream f(frames_path);
  if (!f) {
    return Fail("eval boundaries", FailedPrecondition(frames_path + " does not exist: is DIR a `fleetslam run` output, with "
                                                      "engine.road_boundaries.enabled?"));
  }
  if (truth->road_boundaries.empty()) {
    return Fail("eval boundaries", FailedPrecondition(o.reference + " has no road_boundaries (scenario " + truth->scenario + ")"));
  }
  // Per frame, the reference is the boundaries of the road(s) the vehicle is on (RoadsAt): physical boundaries
  // for the score, carriageway edges of the same roads for carriageway_f_score. Files without
  // road_boundary_roads score against every boundary; their road_boundaries are the carriageway edges.
  const bool own_road = truth->road_boundary_roads.size() == truth->road_boundaries.size() && !truth->road_centrelines.empty();
  const std::vector<Polyline>& edges = truth->carriageway_edges.empty() ? truth->road_boundaries : truth->carriageway_edges;
  // Boundaries are scored relative to the vehicle, as seeds 000 and 002 score theirs (in the vehicle's grid and
  // image): each frame's estimate is moved by T_true * T_est^-1, so the trajectory's global drift (scored by
  // `eval trajectory`) does not count twice; world_f_score keeps the absolute score. Frames of vehicles the
  // truth does not know, or without a stamp, stay in the world frame.
  std::vector<BoundaryFrame> frames, carriageway_frames, world_frames;
  std::size_t frames_off_road = 0, frames_relative = 0;
  // The reference lines (physical boundaries or carriageway edges) of the road(s) at a position.
  const auto reference_at = [&](const std::vector<Polyline>& lines, const std::vector<std::size_t>& roads) {
    return own_road ? LinesOfRoads(lines, truth->road_boundary_roads, roads) : lines;
  };
  try {
    // [{"T_world_vehicle": {"x_m","y_m","yaw_rad"}, "boundaries": [[[x, y], ...], ...], "ms": 1.2}, ...]
    double ms_total = 0.0;
    const auto j = nlohmann::json::parse(f);
    for (const auto& fr : j) {
      BoundaryFrame frame;
      frame.T_world_vehicle = Rigid2d({fr.at("T_world_vehicle").at("x_m").get<double>(), fr.at("T_world_vehicle").at("y_m").get<double>()},
                                      fr.at("T_world_vehicle").at("yaw_rad").get<double>());
      for (const auto& l : fr.at("boundaries")) {
        Polyline line;
        for (const auto& p : l) line.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
        frame.estimated.push_back(std::move(line));
      }
      world_frames.push_back(frame);
      world_frames.back().reference = reference_at(
          truth->road_boundaries, own_road ? RoadsAt(truth->road_centrelines, frame.T_world_vehicle.translation()) : std::vector<std::size_t>{});
      const auto poses = truth->poses.find(fr.value("vehicle_id", std::string()));
      if (poses != truth->poses.end() && fr.contains("stamp_ns")) {
        if (const auto T_true = InterpolatePose(poses->second, fr.at("stamp_ns").get<int64_t>(), 0.5)) {
          const Rigid2d T_true_est = *T_true * frame.T_world_vehicle.inverse();
          for (auto& line : frame.estimated)
            for (auto& p : line) p = T_true_est * p;
          frame.T_world_vehicle = *T_true;
          ++frames_relative;
        }
      }
      BoundaryFrame carriageway = frame;
      const auto roads = own_road ? RoadsAt(truth->road_centrelines, frame.T_world_vehicle.translation()) : std::vector<std::size_t>{};
      if (own_road && roads.empty()) ++frames_off_road;
      frame.reference = reference_at(truth->road_boundaries, roads);
      carriageway.reference = reference_at(edges, roads);
      ms_total += fr.value("ms", 0.0);
      frames.push_back(std::move(frame));
      carriageway_frames.push_back(std::move(carriageway));
    }
    BoundaryMetricsOptions options;
    options.tolerance_m = o.tolerance_m;
    const auto m = EvaluateBoundaries(frames, options);
    if (!m.ok()) return Fail("eval boundaries", m.status());
    const auto c = EvaluateBoundaries(carriageway_frames, options);
    if (!c.ok()) return Fail("eval boundaries", c.status());
    const auto w = EvaluateBoundaries(world_frames, options);
    if (!w.ok()) return Fail("eval boundaries", w.status());
    nlohmann::json regions = nlohmann::json::array();
    for (const auto& r : m->regions) {
      regions.push_back({{"side", r.left ? "left" : "right"}, {"x_min_m", r.x_min_m}, {"x_max_m", r.x_max_m},
                         {"precision", r.precision()}, {"recall", r.recall()}, {"estimated_cells", r.estimated},
                         {"reference_cells", r.reference}});
    }
    const nlohmann::json out = {{"precision", m->precision}, {"recall", m->recall}, {"f_score", m->f_score},
                                {"detection_rate", m->detection_rate}, {"tpr", m->tpr}, {"fpr", m->fpr},
                                {"frames", m->frames}, {"ms_per_frame", ms_total / static_cast<double>(frames.size())},
                                {"carriageway_f_score", c->f_score},
                                {"reference", own_road ? "own_road" : "all_boundaries"},
                                {"frames_off_road", frames_off_road}, {"frames_relative_to_vehicle", frames_relative},
                                {"world_f_score", w->f_score}, {"regions", regions}};
    if (g.json) PrintJson(out);
    else std::printf("boundaries: P %.3f R %.3f F %.3f, detection rate %.3f (F against carriageway edges %.3f)\n",
                     m->precision, m->recall, m->f_score, m->detection_rate, c->f_score);
    return 0;
  } catch (const nlohmann::json::exception& ex) {
    return Fail("eval boundaries", InvalidArgument(frames_path + ": " + ex.what()));
  }
}

int EvalDoppler(const Global& g, const EvalDopplerOptions& o) {
  auto scene = ReadNuScenesSceneFromLog(o.log);
  if (!scene.ok()) return Fail("eval doppler", scene.status());
  DopplerEvalOptions options;
  if (!o.config.empty()) {
    const auto config = LoadServerConfig(o.config);
    if (!config.ok()) return Fail("eval doppler", config.status());
    options.frontend = config->engine.trajectory.frontend;
    options.max_cycle_span_s = config->engine.trajectory.max_cycle_span_s;
  }
  options.eval_range_m = o.eval_range_m;
  options.keep_detection_records = !o.detections_csv.empty();
  // Whole-drive logs (dataset nuscenes-sweeps, radarscenes) have no dataset cycles: the engine's are used.
  options.cycle_mode = o.per_radar                       ? DopplerCycleMode::kPerRadarScan
                       : scene->sensor_data.samples.empty() ? DopplerCycleMode::kEngineCycles
                                                            : DopplerCycleMode::kSampleAllRadars;
  const auto r = EvaluateDoppler(*scene, options);
  if (!r.ok()) return Fail("eval doppler", r.status());
  nlohmann::json j = DopplerReportJson(*r, options.eval_range_m);
  j["log"] = o.log;
  j["scans_without_reference"] = scene->ground_truth.sweeps_without_pose;
  if (!o.detections_csv.empty()) {
    std::string csv = "cycle,sweep,detection,sensor_id,range_m,truly_moving,predicted_dynamic,clustered,"
                      "radial_speed_mps,static_threshold_mps\n";
    char line[256];
    for (const DopplerDetectionRecord& d : r->detections) {
      std::snprintf(line, sizeof(line), "%d,%d,%d,%s,%.3f,%d,%d,%d,%.4f,%.4f\n", d.cycle, d.sweep, d.detection,
                    scene->sensor_data.sweeps[static_cast<size_t>(d.sweep)].channel.c_str(), d.range_m,
                    d.truly_moving ? 1 : 0, d.predicted_dynamic ? 1 : 0, d.clustered ? 1 : 0, d.radial_speed_mps,
                    r->cycles[static_cast<size_t>(d.cycle)].static_threshold_mps);
      csv += line;
    }
    if (const Status s = WriteFile(o.detections_csv, csv); !s.ok()) return Fail("eval doppler", s);
  }
  if (g.json) {
    PrintJson(j);
    return 0;
  }
  const auto met = [&](const char* key) { return j["targets_met"][key].get<bool>() ? "" : "  (target missed)"; };
  std::printf("%s, %s: %d of %d cycles valid (%.3f)%s\n", r->scene_name.c_str(), DopplerCycleModeName(r->cycle_mode),
              r->num_valid_cycles, r->num_cycles, r->valid_cycle_fraction,
              scene->ground_truth.sweeps_without_pose > 0
                  ? (", " + std::to_string(scene->ground_truth.sweeps_without_pose) +
                     " scans outside the reference left out").c_str()
                  : "");
  std::printf("  speed RMSE     %.3f m/s (longitudinal %.3f, lateral %.3f, max %.3f)   target < %.2f%s\n",
              r->speed_rmse_mps, r->longitudinal_rmse_mps, r->lateral_rmse_mps, r->speed_max_abs_error_mps,
              kSpeedRmseTargetMps, met("speed_rmse_mps"));
  std::printf("  yaw-rate RMSE  %.3f deg/s (max %.3f, mean %+.3f)   target < %.1f%s\n", r->yaw_rate_rmse_dps,
              r->yaw_rate_max_abs_error_dps, r->yaw_rate_mean_error_dps, kYawRateRmseTargetDps,
              met("yaw_rate_rmse_dps"));
  std::printf("  mean velocity error  longitudinal %+.3f m/s, lateral %+.3f m/s\n", r->longitudinal_mean_error_mps,
              r->lateral_mean_error_mps);
  std::printf("  distance       radar %.2f m, truth %.2f m\n", r->distance_radar_m, r->distance_truth_m);
  if (scene->ground_truth.boxes.empty() && scene->ground_truth.sweep_detection_labels.empty()) {
    std::printf("  dynamic labels: not scored (the log has neither annotated boxes nor detection labels)\n");
  } else {
  std::printf("  dynamic (clustered, within %.0f m)  precision %.3f, recall %.3f   targets > %.1f%s%s\n",
              options.eval_range_m, r->clustered_labels.precision(), r->clustered_labels.recall(), kLabelTarget,
              met("dynamic_precision"), met("dynamic_recall"));
  std::printf("  moving by Doppler (clustered or isolated): precision %.3f, recall %.3f; all ranges %.3f / %.3f\n",
              r->doppler_labels.precision(), r->doppler_labels.recall(), r->doppler_labels_all_ranges.precision(),
              r->doppler_labels_all_ranges.recall());
  }
  std::printf("  detections: %d in, %d kept; %d in boxes without a velocity (not scored), %d unlabelled\n",
              r->filter_counts.input, r->filter_counts.kept(), r->detections_unknown_truth, r->detections_unlabelled);
  return 0;
}

}  // namespace fleetslam::cli
