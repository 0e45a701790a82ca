// `fleetslam merges`: how every vehicle of a map is placed in the map's frame (GetStatus's MergeStatus,
// docs/fleet.md), and merges.json, which `run` and `export` write with the same content.
#include <cstdio>
#include <string>
#include <vector>

#include "client/commands/cli_util.h"
#include "client/commands/commands.h"
#include "client/products.h"

namespace fleetslam::cli {
namespace {

nlohmann::json PoseJson(const v1::Pose2D& p) { return {{"x_m", p.x_m()}, {"y_m", p.y_m()}, {"yaw_rad", p.yaw_rad()}}; }

}  // namespace

nlohmann::json MergesJson(const std::string& map_id, const std::vector<v1::VehicleStatus>& vehicles) {
  nlohmann::json list = nlohmann::json::array();
  for (const v1::VehicleStatus& v : vehicles) {
    if (v.map_id() != map_id) continue;
    const v1::MergeStatus& m = v.merge();
    const bool merged = m.frame() == "map";
    nlohmann::json covariance = nlohmann::json::array();
    for (double c : m.covariance()) covariance.push_back(c);
    while (covariance.size() < 9) covariance.push_back(0.0);  // not merged by a match: no uncertainty recorded
    list.push_back({{"vehicle_id", v.vehicle_id()},
                    {"merged", merged},
                    {"frame", m.frame()},
                    {"method", merged ? m.method() : "none"},
                    {"merged_at_data_s", merged && m.has_merged_at() ? nlohmann::json(m.merged_at_data_s()) : nlohmann::json()},
                    {"attempts", m.attempts()},
                    {"candidates", m.candidates()},
                    {"mean_attempt_ms", m.mean_attempt_ms()},
                    {"max_attempt_ms", m.max_attempt_ms()},
                    {"T_map_vehicle_frame", PoseJson(m.t_map_frame())},
                    {"covariance", covariance},
                    {"matched_vehicle_id", m.matched_vehicle_id()},
                    {"search_score", m.search_score()},
                    {"icp_inlier_fraction", m.icp_inlier_fraction()},
                    {"T_map_frame_search", PoseJson(m.t_map_frame_search())},
                    {"T_map_frame_icp", PoseJson(m.t_map_frame_icp())},
                    {"agreeing_matches", m.agreeing_matches()},
                    {"last_rejection", m.last_rejection()}});
  }
  return {{"map_id", map_id}, {"vehicles", list}};
}

int Merges(const Global& g, const std::string& map_id) {
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  const auto status = client->GetStatus();
  if (!status.ok()) return Fail("merges", status.status());
  const std::vector<v1::VehicleStatus> vehicles(status->vehicles().begin(), status->vehicles().end());
  const nlohmann::json j = MergesJson(map_id, vehicles);
  if (j["vehicles"].empty()) return Fail("merges", NotFound("map \"" + map_id + "\" has no vehicles"));
  if (g.json) {
    PrintJson(j);
    return 0;
  }
  for (const auto& v : j["vehicles"]) {
    const std::string id = v["vehicle_id"];
    const std::string frame = v["frame"];
    if (v["merged"].get<bool>()) {
      const auto& T = v["T_map_vehicle_frame"];
      std::printf("%s: in the map frame (%s) after %.1f s of data", id.c_str(), v["method"].get<std::string>().c_str(),
                  v["merged_at_data_s"].is_null() ? 0.0 : v["merged_at_data_s"].get<double>());
      if (v["method"] == "place_recognition") {
        std::printf("; T_map_frame (%.3f m, %.3f m, %.2f deg) matched to %s, %zu agreeing matches, %llu attempts "
                    "(mean %.0f ms)",
                    T["x_m"].get<double>(), T["y_m"].get<double>(), T["yaw_rad"].get<double>() * 57.29577951308232,
                    v["matched_vehicle_id"].get<std::string>().c_str(), v["agreeing_matches"].get<std::size_t>(),
                    static_cast<unsigned long long>(v["attempts"].get<uint64_t>()), v["mean_attempt_ms"].get<double>());
      }
      std::printf("\n");
    } else {
      std::printf("%s: %s (not merged; its data is not in the map); %llu attempts%s%s\n", id.c_str(),
                  frame == "own" ? "in its own frame" : "pending (alignment undecided)",
                  static_cast<unsigned long long>(v["attempts"].get<uint64_t>()),
                  v["last_rejection"].get<std::string>().empty() ? "" : ", last: ",
                  v["last_rejection"].get<std::string>().c_str());
    }
  }
  return 0;
}

}  // namespace fleetslam::cli
