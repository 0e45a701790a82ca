// `fleetslam run`: the server's pipeline in one process, without the network, from a log to the products.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <set>

#include "api/state_file.h"
#include "api/translate.h"
#include "client/commands/cli_util.h"
#include "client/commands/commands.h"
#include "client/boundary_geojson.h"
#include "client/debug_products.h"
#include "client/log_file.h"
#include "client/products.h"
#include "client/warnings_file.h"
#include "core/config/server_config.h"
#include "core/engine/fleet_engine.h"

namespace fleetslam::cli {
namespace {

// Keeps every road-boundary frame of the run, for DIR/boundary_frames.json (what `fleetslam eval boundaries`
// scores).
class BoundaryRecorder : public EngineListener {
 public:
  void OnPose(const PoseEvent&) override {}
  void OnMap(const MapEvent&) override {}
  void OnBoundaries(const BoundaryEvent& e) override {
    std::lock_guard<std::mutex> lock(mutex_);
    frames_.push_back(e);
  }
  // [{"vehicle_id", "stamp_ns", "T_world_vehicle": {x_m, y_m, yaw_rad}, "ms", "boundaries": [[[x, y], ...]],
  //   "sides": [...], "masses": [[m_boundary, m_not, m_unknown], ...]}, ...]
  nlohmann::json Frames() const {
    std::lock_guard<std::mutex> lock(mutex_);
    nlohmann::json out = nlohmann::json::array();
    for (const auto& e : frames_) {
      const Rigid2d& T = e.frame.T_world_vehicle;
      nlohmann::json lines = nlohmann::json::array(), sides = nlohmann::json::array(), masses = nlohmann::json::array();
      for (const auto& b : e.frame.boundaries) {
        nlohmann::json line = nlohmann::json::array();
        for (const auto& p : b.points_world) line.push_back({p.x(), p.y()});
        lines.push_back(line);
        sides.push_back(b.side == BoundarySideKind::kLeft ? "left" : "right");
        masses.push_back({b.mass.boundary, b.mass.not_boundary, b.mass.unknown});
      }
      out.push_back({{"vehicle_id", e.vehicle_id}, {"stamp_ns", e.frame.stamp_ns},
                     {"T_world_vehicle", {{"x_m", T.x_m()}, {"y_m", T.y_m()}, {"yaw_rad", T.yaw_rad()}}},
                     {"ms", e.frame.compute_ms}, {"boundaries", lines}, {"sides", sides}, {"masses", masses}});
    }
    return out;
  }
  std::size_t size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return frames_.size();
  }

 private:
  mutable std::mutex mutex_;
  std::vector<BoundaryEvent> frames_;
};

std::vector<BoundaryLine> ToLines(const std::vector<FusedBoundary>& fused) {
  std::vector<BoundaryLine> out;
  for (const auto& f : fused) {
    BoundaryLine l;
    l.id = f.id;
    l.points_world = f.points_world;
    l.mass_boundary = f.mass.boundary;
    l.mass_not_boundary = f.mass.not_boundary;
    l.mass_unknown = f.mass.unknown;
    l.vehicles.assign(f.vehicles.begin(), f.vehicles.end());
    out.push_back(std::move(l));
  }
  return out;
}

}  // namespace

int Run(const Global& g, const RunOptions& o) {
  ServerConfig config;
  if (!o.config.empty()) {
    auto loaded = LoadServerConfig(o.config);
    if (!loaded.ok()) return Fail("run", loaded.status());
    config = *loaded;
  }
  if (o.threads > 0) config.engine.worker_threads = o.threads;
  if (o.out.empty()) return Fail("run", InvalidArgument("--out DIR is required")) + 1;
  auto reader = LogReader::Open(o.log);
  if (!reader.ok()) return Fail("run", reader.status());
  const v1::LogHeader& header = (*reader)->header();

  const auto start = std::chrono::steady_clock::now();
  FleetEngine engine(config.engine);
  if (!o.load_state.empty()) {
    auto state = ReadStateFile(o.load_state);
    if (!state.ok()) return Fail("run: --load-state", state.status());
    if (auto st = engine.RestoreState(std::move(*state)); !st.ok()) return Fail("run: --load-state " + o.load_state, st);
  }
  BoundaryRecorder boundary_frames;
  engine.AddListener(&boundary_frames);
  std::optional<GeodeticOrigin> origin;
  if (header.has_geodetic_origin()) origin = FromProto(header.geodetic_origin());
  std::vector<std::string> vehicle_ids;
  for (const auto& v : header.vehicles()) {
    auto vehicle = FromProto(ApplyLogVehicleOptions(v, o.vehicles));
    if (!vehicle.ok()) return Fail("run: " + o.log + ": vehicle " + v.vehicle_id(), vehicle.status());
    const auto r = engine.RegisterVehicle(*vehicle, origin);
    if (!r.ok()) return Fail("run: register " + vehicle->vehicle_id, r.status());
    vehicle_ids.push_back(vehicle->vehicle_id);
  }
  // DIR/warnings.json: every vehicle's warnings every warning_interval_s of the data. Each assessment waits for
  // the engine to process everything before it, so that every vehicle's data reaches the same instant (the
  // workers may otherwise be seconds of data apart, and the merged view would find the others stale).
  WarningsFile warnings_file;
  const int64_t warning_interval_ns = std::llround(config.engine.merged_view.warning_interval_s * 1e9);
  int64_t next_warning_ns = 0;
  const auto assess_warnings = [&] {
    for (const auto& id : vehicle_ids) (void)engine.WaitProcessed(id, std::chrono::hours(1));
    for (const auto& id : vehicle_ids) {
      if (auto e = engine.AssessWarnings(id); e.ok()) warnings_file.Add(*e);  // else not in the map's frame yet
    }
  };
  v1::LogRecord record;
  uint64_t records = 0, rejected = 0;
  int64_t first_ns = 0, last_ns = 0;
  while ((*reader)->Next(&record)) {
    ++records;
    auto message = FromProto(record.message());
    AcceptOutcome outcome;
    if (message.ok()) {
      if (first_ns == 0) first_ns = message->stamp_ns;
      if (warning_interval_ns > 0 && message->stamp_ns >= first_ns + warning_interval_ns &&
          message->stamp_ns >= next_warning_ns) {
        assess_warnings();  // at the instant before this message
        next_warning_ns = first_ns + ((message->stamp_ns - first_ns) / warning_interval_ns + 1) * warning_interval_ns;
      }
      last_ns = std::max(last_ns, message->stamp_ns);
      // Offline there is no client to resume after a RESOURCE_EXHAUSTED: the reader waits for the pipeline.
      outcome = engine.Accept(record.vehicle_id() + o.vehicles.id_suffix, std::move(*message), Backpressure::kWait);
    } else {
      outcome = {AcceptOutcome::Kind::kRejected, message.status()};
    }
    if (outcome.kind == AcceptOutcome::Kind::kRejected) {
      if (++rejected <= 5) std::fprintf(stderr, "fleetslam: run: %s: %s\n", record.vehicle_id().c_str(), outcome.status.ToString().c_str());
    } else if (outcome.kind == AcceptOutcome::Kind::kStreamError) {
      return Fail("run: " + record.vehicle_id(), outcome.status);
    }
  }
  if (!(*reader)->status().ok()) return Fail("run", (*reader)->status());
  Trajectories trajectories;
  uint64_t scans = 0;
  std::set<std::string> map_ids;
  for (const auto& id : vehicle_ids) {
    // The end of the log ends each trajectory (as `replay --finish` does): the open radar cycle is processed.
    const auto c = engine.FinishTrajectory(id, std::chrono::hours(1));
    if (!c.ok()) return Fail("run", c.status());
  }
  for (const auto& v : engine.ListVehicles("")) map_ids.insert(v.map_id);
  const bool pose_graph = config.engine.pose_graph.enabled && config.engine.trajectory.local_slam.enabled;
  if (pose_graph) {  // as RunFinalOptimization does in the server
    for (const auto& m : map_ids) {
      if (auto st = engine.RunFinalOptimization(m, std::chrono::hours(1)); !st.ok()) return Fail("run: final optimisation", st);
    }
  }
  bool all_optimized = !vehicle_ids.empty();
  for (const auto& id : vehicle_ids) {
    bool optimized = false;
    trajectories[id] = *engine.GetTrajectory(id, &optimized);
    all_optimized = all_optimized && optimized;
  }
  for (const auto& v : engine.GetVehicleStatus()) scans += v.scans_processed;
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  engine.RemoveListener(&boundary_frames);

  std::string map_id = kDefaultMapId;
  for (const auto& v : engine.ListVehicles("")) {
    if (!vehicle_ids.empty() && v.vehicle_id == vehicle_ids.front()) map_id = v.map_id;
  }
  // A map larger than engine.raster.max_cells at the native resolution is written at the finest integer
  // multiple of it that fits (a 6 km highway at 0.2 m does not).
  double map_resolution_m = config.engine.grid.resolution_m;
  auto raster = engine.GetMap(map_id, std::nullopt, 0.0);
  if (!raster.ok() && raster.status().code() == StatusCode::kResourceExhausted) {
    for (const auto& m : engine.GetMapStatus()) {
      if (m.map_id != map_id || !m.extent) continue;
      const double cells = (m.extent->max_x_m - m.extent->min_x_m) * (m.extent->max_y_m - m.extent->min_y_m) /
                           (map_resolution_m * map_resolution_m);
      const double factor = std::ceil(std::sqrt(cells / static_cast<double>(config.engine.raster.max_cells)) * 1.01);
      map_resolution_m *= std::max(2.0, factor);
      std::fprintf(stderr, "fleetslam: run: the map exceeds %zu cells at %.2f m; writing it at %.2f m\n",
                   config.engine.raster.max_cells, config.engine.grid.resolution_m, map_resolution_m);
      raster = engine.GetMap(map_id, std::nullopt, map_resolution_m);
    }
  }
  if (!raster.ok()) return Fail("run: map", raster.status());
  if (auto s = WriteMapProducts(o.out, *raster); !s.ok()) return Fail("run", s);
  if (auto s = WriteTrajectoryProducts(o.out, trajectories); !s.ok()) return Fail("run", s);
  if (config.engine.road_boundaries_enabled) {
    if (auto st = WriteJson(o.out + "/boundary_frames.json", boundary_frames.Frames()); !st.ok()) return Fail("run", st);
    const auto fused = engine.GetMapBoundaries(map_id, std::nullopt);
    if (!fused.ok()) return Fail("run: boundaries", fused.status());
    GeodeticOrigin map_origin = origin.value_or(config.engine.default_origin);
    for (const auto& m : engine.GetMapStatus()) {
      if (m.map_id == map_id) map_origin = m.origin;
    }
    auto geojson = BoundariesGeoJson(ToLines(*fused), map_origin);
    if (!geojson.ok()) return Fail("run: boundaries", geojson.status());
    if (auto st = WriteJson(o.out + "/boundaries.geojson", *geojson); !st.ok()) return Fail("run", st);
  }
  if (warning_interval_ns > 0) {
    const std::string path = o.out + "/" + kWarningsFileName;
    if (auto st = WriteJson(path, warnings_file.ToJson(config.engine.merged_view)); !st.ok()) return Fail("run", st);
  }
  uint64_t poses = 0;
  for (const auto& [id, t] : trajectories) poses += t.size();
  const double data_duration_s = static_cast<double>(last_ns - first_ns) * 1e-9;
  const nlohmann::json summary = {{"log", o.log}, {"vehicles", vehicle_ids.size()}, {"records", records},
                                  {"rejected", rejected}, {"scans", scans}, {"scans_ingested", scans}, {"poses", poses},
                                  {"wall_s", wall_s}, {"data_duration_s", data_duration_s},
                                  {"realtime_factor", wall_s > 0 ? data_duration_s / wall_s : 0.0},
                                  {"worker_threads", config.engine.worker_threads}, {"pose_source", all_optimized ? "OPTIMIZED" : "EKF"},
                                  {"boundary_frames", boundary_frames.size()}, {"warning_records", warnings_file.size()},
                                  {"map_resolution_m", map_resolution_m}};
  nlohmann::json with_graph = summary;
  // The engine's counters as GetStatus answers them (the API's messages, printed as `status --json` does).
  for (const auto& v : engine.GetVehicleStatus()) {
    if (v.pose_graph) with_graph["pose_graph"][v.vehicle.vehicle_id] = MessageJson(ToProto(*v.pose_graph));
    with_graph["frontend"][v.vehicle.vehicle_id] = MessageJson(ToProto(v.builder));
    if (config.engine.trajectory.local_slam.enabled) {
      with_graph["local_slam"][v.vehicle.vehicle_id] = MessageJson(ToProto(v.local_slam));
    }
  }
  for (const auto& m : engine.GetMapStatus()) with_graph["maps"][m.map_id] = MessageJson(ToProto(m));
  if (!o.save_state.empty()) {
    const auto saved = SaveEngineState(engine.CaptureState(), o.save_state, FLEETSLAM_VERSION);
    if (!saved.ok()) return Fail("run: --save-state", saved.status());
    with_graph["state_file"] = MessageJson(*saved);  // as `save-state --json` prints it
  }
  if (o.vehicles.localize) with_graph["mode"] = "localization";
  if (!o.debug_dir.empty()) {
    for (const auto& id : vehicle_ids) {
      const auto graph = engine.GetGraphDiagnostics(id);
      if (!graph.ok()) {
        std::fprintf(stderr, "fleetslam: run: --debug-dir: %s: %s\n", id.c_str(), graph.status().ToString().c_str());
        continue;
      }
      if (auto st = WriteGraphDebug(o.debug_dir + "/" + id, *graph, *raster); !st.ok()) return Fail("run: --debug-dir", st);
    }
    with_graph["debug_dir"] = o.debug_dir;
  }
  if (auto s = WriteJson(o.out + "/summary.json", with_graph); !s.ok()) return Fail("run", s);
  {
    std::vector<v1::VehicleStatus> statuses;
    for (const auto& v : engine.GetVehicleStatus()) statuses.push_back(ToProto(v));
    if (auto s = WriteJson(o.out + "/merges.json", MergesJson(map_id, statuses)); !s.ok()) return Fail("run", s);
  }
  if (g.json) PrintJson(with_graph);
  else std::printf("processed %llu messages (%llu scans) of %.1f s of data in %.2f s; products in %s/\n",
                   static_cast<unsigned long long>(records), static_cast<unsigned long long>(scans), data_duration_s,
                   wall_s, o.out.c_str());
  return rejected > 0 ? 3 : 0;
}

}  // namespace fleetslam::cli
