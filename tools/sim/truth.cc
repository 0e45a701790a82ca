#include "tools/sim/truth.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "core/eval/map_metrics.h"
#include "tools/sim/road_network.h"

namespace fleetslam::sim {
namespace {

using nlohmann::json;

json PoseRow(const StampedPose2d& p) {
  return {p.stamp_ns, p.T_world_vehicle.x_m(), p.T_world_vehicle.y_m(), p.T_world_vehicle.yaw_rad()};
}

StampedPose2d ReadPoseRow(const json& p) {
  return {p.at(0).get<int64_t>(), Rigid2d({p.at(1).get<double>(), p.at(2).get<double>()}, p.at(3).get<double>())};
}

json Points(const std::vector<Eigen::Vector2d>& line) {
  json l = json::array();
  for (const auto& p : line) l.push_back({p.x(), p.y()});
  return l;
}

// The cells of a grid at `resolution_m` that hold a static surface (walls, poles, vegetation discs).
json StaticOccupancy(const Truth& t) {
  std::vector<Eigen::Vector2d> pts = t.SurfacePoints(0.25 * t.occupancy_resolution_m);
  for (const auto& v : t.world.vegetation) {
    for (double r = 0.0; r < v.radius_m; r += 0.25 * t.occupancy_resolution_m) SampleCircle(v.center_m, r, 0.25 * t.occupancy_resolution_m, &pts);
  }
  const double res = t.occupancy_resolution_m;
  json out = {{"resolution_m", res}, {"origin_m", {0.0, 0.0}}, {"width", 0}, {"height", 0}, {"cells", json::array()}};
  if (pts.empty()) return out;
  Eigen::Vector2d lo = pts[0], hi = pts[0];
  for (const auto& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo = (lo / res).array().floor().matrix() * res;
  std::set<std::pair<int64_t, int64_t>> cells;
  for (const auto& p : pts) {
    cells.insert({static_cast<int64_t>(std::floor((p.x() - lo.x()) / res)), static_cast<int64_t>(std::floor((p.y() - lo.y()) / res))});
  }
  out["origin_m"] = {lo.x(), lo.y()};
  out["width"] = static_cast<int64_t>(std::floor((hi.x() - lo.x()) / res)) + 1;
  out["height"] = static_cast<int64_t>(std::floor((hi.y() - lo.y()) / res)) + 1;
  for (const auto& [x, y] : cells) out["cells"].push_back({x, y});
  return out;
}

}  // namespace

std::vector<Eigen::Vector2d> Truth::SurfacePoints(double step_m) const {
  std::vector<Eigen::Vector2d> pts;
  for (const auto& w : world.walls) SampleSegment(w.a_m, w.b_m, step_m, &pts);
  for (const auto& p : world.poles) SampleCircle(p.center_m, p.radius_m, step_m, &pts);
  return pts;
}

Truth MakeTruth(const Scenario& scenario, const SimOutput& output, uint64_t seed) {
  Truth t;
  t.scenario = scenario.name;
  t.seed = seed;
  t.duration_s = scenario.duration_s;
  t.poses = output.truth;
  t.world = scenario.world;
  t.roads = scenario.roads;
  for (auto& line : RoadBoundaryLines(scenario.roads, 2.0)) {
    t.road_boundaries.push_back(std::move(line.physical));
    t.carriageway_edges.push_back(std::move(line.edge));
    t.road_boundary_roads.push_back(line.road);
  }
  for (const Road& r : scenario.roads) {
    RoadCentreline c{r.name, {}, r.width_m, r.closed};
    const double len = r.centreline.length_m();
    const int n = std::max(1, static_cast<int>(std::ceil(len / 2.0)));
    for (int k = 0; k <= n; ++k) c.centreline.push_back(r.centreline.At(k == n && !r.closed ? len - 1e-9 : len * k / n).T_world_vehicle.translation());
    t.road_centrelines.push_back(std::move(c));
  }
  t.movers = output.movers;
  for (const SimVehicle& v : scenario.vehicles) {
    t.gnss[v.vehicle.vehicle_id] = scenario.gnss && v.gnss;
    t.bodies[v.vehicle.vehicle_id] = {v.length_m, v.width_m, v.center_offset_m};
  }
  // T_a_b at 10 Hz: every vehicle's truth has the same 100 Hz stamps.
  for (auto a = output.truth.begin(); a != output.truth.end(); ++a) {
    for (auto b = std::next(a); b != output.truth.end(); ++b) {
      RelativePoseTrack track{a->first, b->first, {}};
      const std::size_t n = std::min(a->second.size(), b->second.size());
      for (std::size_t i = 0; i < n; i += 10) {
        if (a->second[i].stamp_ns != b->second[i].stamp_ns) continue;
        track.T_a_b.push_back({a->second[i].stamp_ns, a->second[i].T_world_vehicle.inverse() * b->second[i].T_world_vehicle});
      }
      t.relative_poses.push_back(std::move(track));
    }
  }
  return t;
}

Status WriteTruth(const std::string& path, const Truth& t) {
  json j = {{"scenario", t.scenario}, {"seed", t.seed}, {"duration_s", t.duration_s}, {"vehicles", json::object()},
            {"walls", json::array()}, {"wall_kinds", json::array()}, {"poles", json::array()},
            {"pole_kinds", json::array()}, {"vegetation", json::array()}, {"road_boundaries", json::array()},
            {"roads", json::array()}, {"movers", json::array()}, {"relative_poses", json::array()}};
  for (const auto& [id, poses] : t.poses) {
    auto& v = j["vehicles"][id];
    v["poses"] = json::array();
    for (const auto& p : poses) v["poses"].push_back(PoseRow(p));
    if (const auto g = t.gnss.find(id); g != t.gnss.end()) v["gnss"] = g->second;
    if (const auto b = t.bodies.find(id); b != t.bodies.end()) {
      v["length_m"] = b->second.length_m;
      v["width_m"] = b->second.width_m;
      v["center_offset_m"] = b->second.center_offset_m;
    }
  }
  for (const auto& w : t.world.walls) {
    j["walls"].push_back({w.a_m.x(), w.a_m.y(), w.b_m.x(), w.b_m.y()});
    j["wall_kinds"].push_back(ObjectKindName(w.kind));
  }
  for (const auto& p : t.world.poles) {
    j["poles"].push_back({p.center_m.x(), p.center_m.y(), p.radius_m});
    j["pole_kinds"].push_back(ObjectKindName(p.kind));
  }
  for (const auto& v : t.world.vegetation) j["vegetation"].push_back({v.center_m.x(), v.center_m.y(), v.radius_m});
  j["static_occupancy"] = StaticOccupancy(t);
  for (const auto& line : t.road_boundaries) j["road_boundaries"].push_back(Points(line));
  j["road_boundary_roads"] = t.road_boundary_roads;
  j["carriageway_edges"] = json::array();
  for (const auto& line : t.carriageway_edges) j["carriageway_edges"].push_back(Points(line));
  for (const auto& r : t.road_centrelines) {
    j["roads"].push_back({{"name", r.name}, {"width_m", r.width_m}, {"closed", r.closed}, {"centreline", Points(r.centreline)}});
  }
  for (const auto& m : t.movers) {
    json poses = json::array();
    for (std::size_t i = 0; i < m.poses.size(); ++i) {
      json row = PoseRow(m.poses[i]);
      row.push_back(i < m.speeds_mps.size() ? m.speeds_mps[i] : 0.0);
      poses.push_back(std::move(row));
    }
    j["movers"].push_back({{"kind", m.kind}, {"length_m", m.length_m}, {"width_m", m.width_m},
                           {"center_offset_m", m.center_offset_m}, {"poses", std::move(poses)}});
  }
  for (const auto& r : t.relative_poses) {
    json poses = json::array();
    for (const auto& p : r.T_a_b) poses.push_back(PoseRow(p));
    j["relative_poses"].push_back({{"vehicle_a", r.vehicle_a}, {"vehicle_b", r.vehicle_b}, {"poses", std::move(poses)}});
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
  json j;
  try {
    j = json::parse(f);
    Truth t;
    t.scenario = j.value("scenario", "");
    t.seed = j.value("seed", uint64_t{0});
    t.duration_s = j.value("duration_s", 0.0);
    for (const auto& [id, v] : j.at("vehicles").items()) {
      auto& poses = t.poses[id];
      for (const auto& p : v.at("poses")) poses.push_back(ReadPoseRow(p));
      if (v.contains("gnss")) t.gnss[id] = v.at("gnss").get<bool>();
    }
    for (const auto& w : j.value("walls", json::array())) {
      t.world.walls.push_back({{w.at(0).get<double>(), w.at(1).get<double>()}, {w.at(2).get<double>(), w.at(3).get<double>()}, 0.0});
    }
    for (const auto& p : j.value("poles", json::array())) {
      t.world.poles.push_back({{p.at(0).get<double>(), p.at(1).get<double>()}, p.at(2).get<double>(), 0.0});
    }
    for (const auto& v : j.value("vegetation", json::array())) {
      t.world.vegetation.push_back({{v.at(0).get<double>(), v.at(1).get<double>()}, v.at(2).get<double>()});
    }
    const auto lines = [&](const char* key) {
      std::vector<Polyline> out;
      for (const auto& l : j.value(key, json::array())) {
        Polyline line;
        for (const auto& p : l) line.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
        out.push_back(std::move(line));
      }
      return out;
    };
    t.road_boundaries = lines("road_boundaries");
    t.carriageway_edges = lines("carriageway_edges");
    for (const auto& r : j.value("road_boundary_roads", json::array())) t.road_boundary_roads.push_back(r.get<std::size_t>());
    for (const auto& r : j.value("roads", json::array())) {
      RoadCentreline c{r.value("name", ""), {}, r.value("width_m", 0.0), r.value("closed", false)};
      for (const auto& p : r.value("centreline", json::array())) c.centreline.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
      t.road_centrelines.push_back(std::move(c));
    }
    for (const auto& m : j.value("movers", json::array())) {
      MoverTrack track;
      track.kind = m.value("kind", "");
      track.length_m = m.value("length_m", 0.0);
      track.width_m = m.value("width_m", 0.0);
      track.center_offset_m = m.value("center_offset_m", 0.0);
      for (const auto& p : m.at("poses")) {
        track.poses.push_back(ReadPoseRow(p));
        track.speeds_mps.push_back(p.size() > 4 ? p.at(4).get<double>() : 0.0);
      }
      t.movers.push_back(std::move(track));
    }
    for (const auto& r : j.value("relative_poses", json::array())) {
      RelativePoseTrack track{r.at("vehicle_a").get<std::string>(), r.at("vehicle_b").get<std::string>(), {}};
      for (const auto& p : r.at("poses")) track.T_a_b.push_back(ReadPoseRow(p));
      t.relative_poses.push_back(std::move(track));
    }
    return t;
  } catch (const json::exception& e) {
    return InvalidArgument(path + " is not a fleetslam truth file: " + e.what());
  }
}

}  // namespace fleetslam::sim
