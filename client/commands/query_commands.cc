// Query commands: status, vehicles, pose, trajectory, map, boundaries, finish, export, export-octomap.
#include <cmath>
#include <cstdio>
#include <chrono>
#include <fstream>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "api/translate.h"
#include "client/boundary_proto.h"
#include "client/commands/cli_util.h"
#include "client/commands/commands.h"
#include "client/products.h"
#include "core/io/map_image.h"

namespace fleetslam::cli {
namespace {

nlohmann::json PoseJson(const v1::Pose2D& p) { return {{"x_m", p.x_m()}, {"y_m", p.y_m()}, {"yaw_rad", p.yaw_rad()}}; }

std::vector<StampedPose2d> ToPoses(const v1::GetTrajectoryResponse& t) {
  std::vector<StampedPose2d> poses;
  poses.reserve(static_cast<std::size_t>(t.nodes_size()));
  for (const auto& n : t.nodes()) poses.push_back({n.stamp_ns(), FromProto(n.t_world_vehicle())});
  return poses;
}

StatusOr<v1::Region2D> ParseRegion(const std::string& text) {
  std::istringstream in(text);
  double v[4];
  char comma;
  if (!(in >> v[0] >> comma >> v[1] >> comma >> v[2] >> comma >> v[3])) {
    return InvalidArgument("--region: expected min_x,min_y,max_x,max_y in metres, got \"" + text + "\"");
  }
  return ToProto(WorldRegion{v[0], v[1], v[2], v[3]});
}

nlohmann::json BoundaryJson(const v1::RoadBoundary& b, bool by_vehicle) {
  nlohmann::json points = nlohmann::json::array();
  for (const auto& p : b.points()) points.push_back(PoseJson(p));
  nlohmann::json j = {{"track_id", b.track_id()},
                      {"points", points},
                      {"segment_confidence", std::vector<double>(b.segment_confidence().begin(), b.segment_confidence().end())},
                      {"mass", {{"boundary", b.mass_boundary()}, {"not_boundary", b.mass_not_boundary()}, {"unknown", b.mass_unknown()}}}};
  if (by_vehicle) {
    j["side"] = b.side() == v1::BOUNDARY_SIDE_LEFT ? "left" : "right";
    j["lateral_distance_m"] = b.lateral_distance_m();
    j["measured"] = b.measured();
  } else {
    j["vertex_observations"] = std::vector<uint32_t>(b.vertex_observations().begin(), b.vertex_observations().end());
    j["vehicle_ids"] = std::vector<std::string>(b.vehicle_ids().begin(), b.vehicle_ids().end());
  }
  return j;
}

double PolylineLength(const v1::RoadBoundary& b) {
  double length = 0.0;
  for (int i = 1; i < b.points_size(); ++i) {
    length += std::hypot(b.points(i).x_m() - b.points(i - 1).x_m(), b.points(i).y_m() - b.points(i - 1).y_m());
  }
  return length;
}

std::string BoundaryTable(const std::string& what, const v1::GetRoadBoundariesResponse& r, bool by_vehicle) {
  std::ostringstream t;
  char line[256];
  if (by_vehicle) {
    std::snprintf(line, sizeof line, "%s at %.3f s (x %.2f m, y %.2f m, yaw %.3f rad): %d road boundaries\n",
                  what.c_str(), static_cast<double>(r.stamp_ns()) * 1e-9, r.t_world_vehicle().x_m(),
                  r.t_world_vehicle().y_m(), r.t_world_vehicle().yaw_rad(), r.boundaries_size());
    t << line;
    if (r.boundaries_size() == 0) return t.str();
    t << "  side   track  lateral_m  vertices  length_m  m(boundary)  m(not)  m(unknown)  measured\n";
    for (const auto& b : r.boundaries()) {
      std::snprintf(line, sizeof line, "  %-5s  %5llu  %9.2f  %8d  %8.1f  %11.3f  %6.3f  %10.3f  %s\n",
                    b.side() == v1::BOUNDARY_SIDE_LEFT ? "left" : "right", static_cast<unsigned long long>(b.track_id()),
                    b.lateral_distance_m(), b.points_size(), PolylineLength(b), b.mass_boundary(),
                    b.mass_not_boundary(), b.mass_unknown(), b.measured() ? "yes" : "predicted");
      t << line;
    }
    return t.str();
  }
  std::snprintf(line, sizeof line, "map %s: %d fused road boundaries\n", what.c_str(), r.boundaries_size());
  t << line;
  if (r.boundaries_size() == 0) return t.str();
  t << "  line   vertices  length_m  observations  mean_conf  m(boundary)  m(not)  m(unknown)  vehicles\n";
  for (const auto& b : r.boundaries()) {
    uint64_t observations = 0;
    for (uint32_t n : b.vertex_observations()) observations += n;
    double conf = 0.0;
    for (double c : b.segment_confidence()) conf += c;
    if (b.segment_confidence_size() > 0) conf /= b.segment_confidence_size();
    std::string vehicles;
    for (const auto& v : b.vehicle_ids()) vehicles += (vehicles.empty() ? "" : ",") + v;
    std::snprintf(line, sizeof line, "  %5llu  %8d  %8.1f  %12llu  %9.3f  %11.3f  %6.3f  %10.3f  %s\n",
                  static_cast<unsigned long long>(b.track_id()), b.points_size(), PolylineLength(b),
                  static_cast<unsigned long long>(observations), conf, b.mass_boundary(), b.mass_not_boundary(),
                  b.mass_unknown(), vehicles.c_str());
    t << line;
  }
  return t.str();
}

}  // namespace

int ShowStatus(const Global& g) {
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  const auto s = client->GetStatus();
  if (!s.ok()) return Fail("status", s.status());
  if (g.json) {
    PrintMessageJson(*s);
    return 0;
  }
  std::printf("fleetslam-server %s at %s: %s, up %.1f s, %u worker threads\n", s->version().c_str(), g.server.c_str(),
              s->serving() ? "serving" : "shutting down", s->uptime_s(), s->worker_threads());
  const v1::DurabilityStatus& d = s->durability();
  if (d.mode() == "log") {
    std::printf("  durability log, %s: %s; %llu log records (%.1f MB), %llu map checkpoints, %.1f MB on disk; "
                "recovered %llu vehicles in %.2f s (%llu messages replayed, %d problems)\n",
                d.store().c_str(), d.healthy() ? "healthy" : d.error().c_str(),
                static_cast<unsigned long long>(d.log_records()), static_cast<double>(d.log_bytes()) / 1e6,
                static_cast<unsigned long long>(d.checkpoints()), static_cast<double>(d.file_bytes()) / 1e6,
                static_cast<unsigned long long>(d.recovery().vehicles_recovered()), d.recovery().duration_s(),
                static_cast<unsigned long long>(d.recovery().messages_replayed()), d.recovery().problems_size());
    for (const auto& p : d.recovery().problems()) std::printf("    recovery problem: %s\n", p.c_str());
  } else {
    std::printf("  durability %s: acknowledged data lives in memory only\n", d.mode().c_str());
  }
  for (const auto& v : s->vehicles()) {
    std::printf("  vehicle %-16s map %-10s %s%s%s%s accepted %llu rejected %llu processed %llu scans %llu queue %u "
                "distance %.1f m\n",
                v.vehicle_id().c_str(), v.map_id().c_str(), v.restored() ? "restored " : "",
                v.mode() == v1::SESSION_MODE_LOCALIZATION ? "localizing " : "", v.finished() ? "finished " : "",
                v.streaming() ? "streaming " : "", static_cast<unsigned long long>(v.messages_accepted()),
                static_cast<unsigned long long>(v.messages_rejected()),
                static_cast<unsigned long long>(v.messages_processed()),
                static_cast<unsigned long long>(v.scans_processed()), v.queue_depth(), v.distance_travelled_m());
  }
  for (const auto& m : s->maps()) {
    std::printf("  map %-10s %.2f m cells, %llu tiles, OctoMap %llu nodes\n", m.map_id().c_str(), m.resolution_m(),
                static_cast<unsigned long long>(m.tiles()), static_cast<unsigned long long>(m.octomap_nodes()));
  }
  return 0;
}

int Health(const Global& g) {
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  const auto serving = client->CheckHealth();
  if (!serving.ok()) return Fail("health", serving.status());
  if (g.json) PrintJson({{"serving", *serving}});
  else std::printf("%s\n", *serving ? "SERVING" : "NOT_SERVING");
  return *serving ? 0 : 1;
}

int Vehicles(const Global& g, const std::string& map_id) {
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  const auto r = client->ListVehicles(map_id);
  if (!r.ok()) return Fail("vehicles", r.status());
  if (g.json) {
    PrintMessageJson(*r);
    return 0;
  }
  for (const auto& v : r->vehicles()) {
    std::printf("%s  map %s  fleet %s  %d radars\n", v.vehicle_id().c_str(), v.map_id().c_str(), v.fleet_id().c_str(),
                v.rig().radars_size());
  }
  return 0;
}

int Pose(const Global& g, const std::string& vehicle_id) {
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  const auto p = client->GetPose(vehicle_id);
  if (!p.ok()) return Fail("pose " + vehicle_id, p.status());
  if (g.json) {
    PrintMessageJson(*p, {{"vehicle_id", vehicle_id}});
  } else {
    std::printf("%s at %.3f s: x %.3f m, y %.3f m, yaw %.4f rad (%s)\n", vehicle_id.c_str(), static_cast<double>(p->stamp_ns()) * 1e-9,
                p->t_world_vehicle().x_m(), p->t_world_vehicle().y_m(), p->t_world_vehicle().yaw_rad(),
                v1::PoseSource_Name(p->source()).c_str());
  }
  return 0;
}

int Objects(const Global& g, const std::string& vehicle_id) {
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  const auto r = client->GetDynamicObjects(vehicle_id);
  if (!r.ok()) return Fail("objects " + vehicle_id, r.status());
  if (g.json) {
    PrintMessageJson(*r, {{"vehicle_id", vehicle_id}});
    return 0;
  }
  std::printf("%s: %d moving objects\n", vehicle_id.c_str(), r->objects_size());
  for (const auto& o : r->objects()) {
    std::printf("  object %llu at x %.1f m, y %.1f m, %.1f x %.1f m, velocity (%.1f, %.1f) m/s, %u detections\n",
                static_cast<unsigned long long>(o.object_id()), o.t_world_object().x_m(), o.t_world_object().y_m(),
                o.length_m(), o.width_m(), o.velocity_x_mps(), o.velocity_y_mps(), o.detections());
  }
  return 0;
}

int Optimize(const Global& g, const std::string& map_id) {
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  const auto start = std::chrono::steady_clock::now();
  const auto r = client->RunFinalOptimization(map_id);
  if (!r.ok()) return Fail("optimize " + map_id, r.status());
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (g.json) {
    PrintJson({{"map_id", map_id}, {"wall_s", wall_s}});
  } else {
    std::printf("map %s: final optimisation done in %.2f s\n", map_id.c_str(), wall_s);
  }
  return 0;
}

int ExportPoseGraph(const Global& g, const std::string& map_id, const std::string& out) {
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  const auto r = client->ExportPoseGraph(map_id);
  if (!r.ok()) return Fail("export-pose-graph " + map_id, r.status());
  std::ofstream file(out, std::ios::binary);
  file << r->g2o();
  if (!file.good()) return Fail("export-pose-graph", Status(StatusCode::kUnavailable, "cannot write " + out));
  std::size_t vertices = 0, edges = 0;
  std::istringstream lines(r->g2o());
  for (std::string line; std::getline(lines, line);) {
    vertices += line.rfind("VERTEX_SE2", 0) == 0 ? 1 : 0;
    edges += line.rfind("EDGE_SE2", 0) == 0 ? 1 : 0;
  }
  if (g.json) {
    PrintJson({{"map_id", map_id}, {"file", out}, {"vertices", vertices}, {"edges", edges}});
  } else {
    std::printf("map %s: %zu vertices, %zu edges written to %s\n", map_id.c_str(), vertices, edges, out.c_str());
  }
  return 0;
}

int Trajectory(const Global& g, const std::string& vehicle_id, const std::string& format, const std::string& out) {
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  const auto t = client->GetTrajectory(vehicle_id);
  if (!t.ok()) return Fail("trajectory " + vehicle_id, t.status());
  std::string text;
  if (format == "tum") {
    text = FormatTum(ToPoses(*t));
  } else {
    nlohmann::json j = {{"vehicle_id", vehicle_id}, {"source", v1::PoseSource_Name(t->source())}, {"nodes", nlohmann::json::array()}};
    for (const auto& n : t->nodes()) j["nodes"].push_back({{"stamp_ns", n.stamp_ns()}, {"T_world_vehicle", PoseJson(n.t_world_vehicle())}});
    text = j.dump(2) + "\n";
  }
  if (out.empty() || out == "-") {
    std::cout << text;
    return 0;
  }
  const fleetslam::Status w = WriteFile(out, text);
  if (!w.ok()) return Fail("trajectory", w);
  std::fprintf(stderr, "wrote %d poses of %s to %s\n", t->nodes_size(), vehicle_id.c_str(), out.c_str());
  return 0;
}

int Map(const Global& g, const MapOptions& o) {
  v1::GetMapRequest request;
  request.set_map_id(o.map_id);
  request.set_resolution_m(o.resolution_m);
  if (!o.live_vehicle_id.empty()) {
    request.set_layer(v1::MAP_LAYER_LIVE);
    request.set_vehicle_id(o.live_vehicle_id);
  }
  if (!o.region.empty()) {
    const auto region = ParseRegion(o.region);
    if (!region.ok()) return Fail("map", region.status()) + 1;
    *request.mutable_region() = *region;
  }
  if (o.out.empty()) return Fail("map", InvalidArgument("-o/--out is required")) + 1;
  request.set_format(o.format == "png" ? v1::MAP_FORMAT_PNG : (o.format == "pgm" ? v1::MAP_FORMAT_PGM : v1::MAP_FORMAT_CELLS));
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  const auto r = client->GetMap(request);
  if (!r.ok()) return Fail("map", r.status());
  const GridRaster raster = FromProto(r->grid());
  fleetslam::Status w;
  if (o.format == "png" || o.format == "pgm") {
    w = WriteFile(o.out, std::vector<uint8_t>(r->image().begin(), r->image().end()));
    if (w.ok() && o.format == "pgm") {
      // The server's YAML names "map.pgm"; point it at the file actually written.
      std::filesystem::path yaml(o.out);
      yaml.replace_extension(".yaml");
      w = WriteFile(yaml.string(), MapServerYaml(raster, std::filesystem::path(o.out).filename().string()));
    }
  } else {
    nlohmann::json j = {{"resolution_m", raster.resolution_m}, {"origin_x_m", raster.origin_x_m},
                        {"origin_y_m", raster.origin_y_m}, {"width", raster.width}, {"height", raster.height},
                        {"cells", raster.cells}};
    w = WriteFile(o.out, j.dump() + "\n");
  }
  if (!w.ok()) return Fail("map", w);
  if (g.json) {
    PrintJson({{"file", o.out}, {"format", o.format}, {"width", raster.width}, {"height", raster.height},
               {"resolution_m", raster.resolution_m}, {"origin_x_m", raster.origin_x_m}, {"origin_y_m", raster.origin_y_m}});
  } else {
    std::fprintf(stderr, "wrote %ux%u map (%.2f m cells, origin %.1f, %.1f) to %s\n", raster.width, raster.height,
                 raster.resolution_m, raster.origin_x_m, raster.origin_y_m, o.out.c_str());
  }
  return 0;
}

int Boundaries(const Global& g, const BoundariesOptions& o) {
  const bool by_vehicle = !o.vehicle_id.empty();
  if (by_vehicle == !o.map_id.empty()) {
    return Fail("boundaries", InvalidArgument("give either a VEHICLE or --map MAP (not both)")) + 1;
  }
  v1::GetRoadBoundariesRequest request;
  if (by_vehicle) {
    if (!o.region.empty()) return Fail("boundaries", InvalidArgument("--region: only with --map")) + 1;
    request.set_vehicle_id(o.vehicle_id);
  } else {
    request.set_map_id(o.map_id);
    if (!o.region.empty()) {
      const auto region = ParseRegion(o.region);
      if (!region.ok()) return Fail("boundaries", region.status()) + 1;
      *request.mutable_region() = *region;
    }
  }
  const std::string what = by_vehicle ? o.vehicle_id : o.map_id;
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  const auto r = client->GetRoadBoundaries(request);
  if (!r.ok()) return Fail("boundaries " + what, r.status());
  std::string text;
  if (o.format == "json") {
    nlohmann::json j = {{by_vehicle ? "vehicle_id" : "map_id", what}, {"boundaries", nlohmann::json::array()}};
    if (by_vehicle) {
      j["stamp_ns"] = r->stamp_ns();
      j["T_world_vehicle"] = PoseJson(r->t_world_vehicle());
    }
    for (const auto& b : r->boundaries()) j["boundaries"].push_back(BoundaryJson(b, by_vehicle));
    text = j.dump(2) + "\n";
  } else if (o.format == "geojson") {
    // WGS84 through the map's geodetic origin (GetStatus); a vehicle's map from its status entry.
    const auto status = client->GetStatus();
    if (!status.ok()) return Fail("boundaries: status", status.status());
    std::string map_id = o.map_id;
    for (const auto& v : status->vehicles()) {
      if (by_vehicle && v.vehicle_id() == o.vehicle_id) map_id = v.map_id();
    }
    const v1::MapStatus* map = nullptr;
    for (const auto& m : status->maps()) {
      if (m.map_id() == map_id) map = &m;
    }
    if (!map) return Fail("boundaries", NotFound("map \"" + map_id + "\" is not in the server's status"));
    std::vector<BoundaryLine> lines;
    for (const auto& b : r->boundaries()) lines.push_back(ToBoundaryLine(b));
    const auto geojson = BoundariesGeoJson(lines, FromProto(map->geodetic_origin()));
    if (!geojson.ok()) return Fail("boundaries: geojson", geojson.status());
    text = geojson->dump(2) + "\n";
  } else {
    text = BoundaryTable(what, *r, by_vehicle);
  }
  if (o.out.empty() || o.out == "-") {
    std::cout << text;
    return 0;
  }
  const fleetslam::Status w = WriteFile(o.out, text);
  if (!w.ok()) return Fail("boundaries", w);
  std::fprintf(stderr, "wrote %d road boundaries of %s to %s\n", r->boundaries_size(), what.c_str(), o.out.c_str());
  return 0;
}

int Finish(const Global& g, const std::string& vehicle_id) {
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  const auto r = client->FinishTrajectory(vehicle_id);
  if (!r.ok()) return Fail("finish " + vehicle_id, r.status());
  if (g.json) PrintMessageJson(*r, {{"vehicle_id", vehicle_id}});
  else std::printf("%s finished (last processed seq %llu)\n", vehicle_id.c_str(), static_cast<unsigned long long>(r->last_processed_seq()));
  return 0;
}

int ExportOctoMap(const Global& g, const std::string& map_id_in, const std::string& out) {
  const std::string map_id = MapIdOrDefault(map_id_in);
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  const auto r = client->ExportOctoMap(map_id);
  if (!r.ok()) return Fail("export-octomap " + map_id, r.status());
  const fleetslam::Status w = WriteFile(out, r->octomap_bt());
  if (!w.ok()) return Fail("export-octomap", w);
  if (g.json) PrintJson({{"map_id", map_id}, {"file", out}, {"bytes", r->octomap_bt().size()}});
  else std::fprintf(stderr, "wrote the OctoMap of map %s (%zu bytes) to %s\n", map_id.c_str(), r->octomap_bt().size(), out.c_str());
  return 0;
}

int Export(const Global& g, const std::string& map_id_in, const std::string& out_dir) {
  const std::string map_id = MapIdOrDefault(map_id_in);
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  v1::GetMapRequest request;
  request.set_map_id(map_id);
  const auto map = client->GetMap(request);
  if (!map.ok()) return Fail("export: map " + map_id, map.status());
  const GridRaster raster = FromProto(map->grid());
  fleetslam::Status w = WriteMapProducts(out_dir, raster);
  if (!w.ok()) return Fail("export", w);
  const auto vehicles = client->ListVehicles(map_id);
  if (!vehicles.ok()) return Fail("export: vehicles", vehicles.status());
  const auto status = client->GetStatus();
  if (!status.ok()) return Fail("export: status", status.status());
  Trajectories trajectories;
  bool all_optimized = vehicles->vehicles_size() > 0;
  for (const auto& v : vehicles->vehicles()) {
    const auto t = client->GetTrajectory(v.vehicle_id());
    if (!t.ok()) return Fail("export: trajectory " + v.vehicle_id(), t.status());
    trajectories[v.vehicle_id()] = ToPoses(*t);
    all_optimized = all_optimized && t->source() == v1::POSE_SOURCE_OPTIMIZED;
  }
  w = WriteTrajectoryProducts(out_dir, trajectories);
  if (!w.ok()) return Fail("export", w);
  uint64_t scans = 0, poses = 0, detections = 0;
  double distance_m = 0.0;
  nlohmann::json per_vehicle = nlohmann::json::object();
  for (const auto& v : status->vehicles()) {
    if (v.map_id() != map_id) continue;
    scans += v.scans_processed();
    detections += v.detections_inserted();
    distance_m += v.distance_travelled_m();
    const uint64_t n = trajectories[v.vehicle_id()].size();
    poses += n;
    per_vehicle[v.vehicle_id()] = {{"scans_ingested", v.scans_processed()}, {"poses", n},
                                   {"messages_accepted", v.messages_accepted()},
                                   {"messages_rejected", v.messages_rejected()},
                                   {"distance_travelled_m", v.distance_travelled_m()}};
  }
  const nlohmann::json summary = {
      {"map_id", map_id}, {"vehicles", trajectories.size()}, {"scans_ingested", scans}, {"poses", poses},
      {"detections_inserted", detections}, {"distance_travelled_m", distance_m},
      {"map", {{"width", raster.width}, {"height", raster.height}, {"resolution_m", raster.resolution_m},
               {"origin_x_m", raster.origin_x_m}, {"origin_y_m", raster.origin_y_m}}},
      {"per_vehicle", per_vehicle}, {"server_version", status->version()},
      {"pose_source", all_optimized ? "OPTIMIZED" : "EKF"}};
  w = WriteJson(out_dir + "/summary.json", summary);
  if (!w.ok()) return Fail("export", w);
  w = WriteJson(out_dir + "/merges.json",
                MergesJson(map_id, std::vector<v1::VehicleStatus>(status->vehicles().begin(), status->vehicles().end())));
  if (!w.ok()) return Fail("export", w);
  if (g.json) PrintJson(summary);
  else std::printf("exported map %s (%ux%u cells) and %zu trajectories to %s/\n", map_id.c_str(), raster.width,
                   raster.height, trajectories.size(), out_dir.c_str());
  return 0;
}

}  // namespace fleetslam::cli
