// `fleetslam eval ...`: scores results against ground truth (simulator truth files) or a reference trajectory.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "client/commands/cli_util.h"
#include "client/commands/commands.h"
#include "core/eval/boundary_metrics.h"
#include "core/eval/map_metrics.h"
#include "core/eval/merge_metrics.h"
#include "core/eval/trajectory_metrics.h"
#include "core/io/map_image.h"
#include "tools/sim/truth.h"

namespace fleetslam::cli {
namespace {

StatusOr<std::vector<StampedPose2d>> ReadTumFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) return NotFound("cannot read " + path);
  std::stringstream buffer;
  buffer << f.rdbuf();
  auto poses = ParseTum(buffer.str());
  if (!poses.ok()) return poses.status().WithContext(path);
  return poses;
}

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
  const nlohmann::json j = {{"matched_poses", m->matched_poses}, {"ate_rmse_m", m->ate_rmse_m}, {"ate_max_m", m->ate_max_m},
                            {"rpe_delta_s", options.rpe_delta_s}, {"rpe_trans_m", m->rpe_trans_m},
                            {"rpe_rot_deg", m->rpe_rot_deg}, {"rpe_pairs", m->rpe_pairs},
                            {"segment_m", options.segment_m}, {"drift_pct", m->drift_pct},
                            {"drift_rot_deg_per_100m", m->drift_rot_deg_per_100m},
                            {"drift_segments", m->drift_segments}, {"reference_length_m", m->reference_length_m}};
  if (g.json) PrintJson(j);
  else std::printf("ATE %.3f m (max %.3f), RPE over %.1f s: %.3f m / %.3f deg, drift %.2f %% over %.0f m segments "
                   "(%zu poses matched)\n", m->ate_rmse_m, m->ate_max_m, options.rpe_delta_s, m->rpe_trans_m,
                   m->rpe_rot_deg, m->drift_pct, options.segment_m, m->matched_poses);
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

int EvalMerge(const Global& g, const EvalOptions& o) {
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

int EvalBoundaries(const Global& g, const EvalOptions& o) {
  auto truth = sim::ReadTruth(o.reference);
  if (!truth.ok()) return Fail("eval boundaries", truth.status());
  const std::string frames_path = o.run_dir + "/boundary_frames.json";
  std::ifstream f(frames_path);
  if (!f) {
    return Fail("eval boundaries", FailedPrecondition(frames_path + " does not exist: this build has no road-boundary "
                                                      "detection yet, so runs write no boundary frames"));
  }
  if (truth->road_boundaries.empty()) {
    return Fail("eval boundaries", FailedPrecondition(o.reference + " has no road_boundaries (scenario " + truth->scenario + ")"));
  }
  std::vector<BoundaryFrame> frames;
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
      frame.reference = truth->road_boundaries;
      ms_total += fr.value("ms", 0.0);
      frames.push_back(std::move(frame));
    }
    BoundaryMetricsOptions options;
    options.tolerance_m = o.tolerance_m;
    const auto m = EvaluateBoundaries(frames, options);
    if (!m.ok()) return Fail("eval boundaries", m.status());
    const nlohmann::json out = {{"precision", m->precision}, {"recall", m->recall}, {"f_score", m->f_score},
                                {"detection_rate", m->detection_rate}, {"tpr", m->tpr}, {"fpr", m->fpr},
                                {"frames", m->frames}, {"ms_per_frame", ms_total / static_cast<double>(frames.size())}};
    if (g.json) PrintJson(out);
    else std::printf("boundaries: P %.3f R %.3f F %.3f, detection rate %.3f\n", m->precision, m->recall, m->f_score, m->detection_rate);
    return 0;
  } catch (const nlohmann::json::exception& ex) {
    return Fail("eval boundaries", InvalidArgument(frames_path + ": " + ex.what()));
  }
}

}  // namespace fleetslam::cli
