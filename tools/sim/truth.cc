#include "tools/sim/truth.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/eval/map_metrics.h"

namespace fleetslam::sim {

std::vector<Eigen::Vector2d> Truth::SurfacePoints(double step_m) const {
  std::vector<Eigen::Vector2d> pts;
  for (const auto& w : world.walls) SampleSegment(w.a_m, w.b_m, step_m, &pts);
  for (const auto& p : world.poles) SampleCircle(p.center_m, p.radius_m, step_m, &pts);
  return pts;
}

Status WriteTruth(const std::string& path, const Truth& t) {
  nlohmann::json j = {{"scenario", t.scenario}, {"seed", t.seed}, {"vehicles", nlohmann::json::object()},
                      {"walls", nlohmann::json::array()}, {"poles", nlohmann::json::array()},
                      {"road_boundaries", nlohmann::json::array()}};
  for (const auto& [id, poses] : t.poses) {
    auto& arr = j["vehicles"][id]["poses"];
    arr = nlohmann::json::array();
    for (const auto& p : poses) arr.push_back({p.stamp_ns, p.T_world_vehicle.x_m(), p.T_world_vehicle.y_m(), p.T_world_vehicle.yaw_rad()});
  }
  for (const auto& w : t.world.walls) j["walls"].push_back({w.a_m.x(), w.a_m.y(), w.b_m.x(), w.b_m.y()});
  for (const auto& p : t.world.poles) j["poles"].push_back({p.center_m.x(), p.center_m.y(), p.radius_m});
  for (const auto& line : t.road_boundaries) {
    nlohmann::json l = nlohmann::json::array();
    for (const auto& p : line) l.push_back({p.x(), p.y()});
    j["road_boundaries"].push_back(l);
  }
  std::ofstream f(path);
  if (!f) return Unavailable("cannot write " + path);
  f << j.dump() << "\n";
  return f ? Status::Ok() : Unavailable("writing " + path + " failed");
}

bool IsTruthFile(const std::string& path) {
  std::ifstream f(path);
  char c = 0;
  while (f.get(c) && std::isspace(static_cast<unsigned char>(c))) {}
  return c == '{';
}

StatusOr<Truth> ReadTruth(const std::string& path) {
  std::ifstream f(path);
  if (!f) return NotFound("cannot read truth file " + path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(f);
    Truth t;
    t.scenario = j.value("scenario", "");
    t.seed = j.value("seed", uint64_t{0});
    for (const auto& [id, v] : j.at("vehicles").items()) {
      auto& poses = t.poses[id];
      for (const auto& p : v.at("poses")) {
        poses.push_back({p.at(0).get<int64_t>(), Rigid2d({p.at(1).get<double>(), p.at(2).get<double>()}, p.at(3).get<double>())});
      }
    }
    for (const auto& w : j.value("walls", nlohmann::json::array())) {
      t.world.walls.push_back({{w.at(0).get<double>(), w.at(1).get<double>()}, {w.at(2).get<double>(), w.at(3).get<double>()}, 0.0});
    }
    for (const auto& p : j.value("poles", nlohmann::json::array())) {
      t.world.poles.push_back({{p.at(0).get<double>(), p.at(1).get<double>()}, p.at(2).get<double>(), 0.0});
    }
    for (const auto& l : j.value("road_boundaries", nlohmann::json::array())) {
      Polyline line;
      for (const auto& p : l) line.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
      t.road_boundaries.push_back(std::move(line));
    }
    return t;
  } catch (const nlohmann::json::exception& e) {
    return InvalidArgument(path + " is not a fleetslam truth file: " + e.what());
  }
}

}  // namespace fleetslam::sim
