// `fleetslam run`: the server's pipeline in one process, without the network, from a log to the products.
#include <chrono>
#include <cstdio>

#include "client/commands/cli_util.h"
#include "client/commands/commands.h"
#include "client/log_file.h"
#include "client/products.h"
#include "core/config/server_config.h"
#include "core/engine/fleet_engine.h"
#include "server/translate.h"

namespace fleetslam::cli {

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
  std::optional<GeodeticOrigin> origin;
  if (header.has_geodetic_origin()) origin = FromProto(header.geodetic_origin());
  std::vector<std::string> vehicle_ids;
  for (const auto& v : header.vehicles()) {
    auto vehicle = FromProto(v);
    if (!vehicle.ok()) return Fail("run: " + o.log + ": vehicle " + v.vehicle_id(), vehicle.status());
    const auto r = engine.RegisterVehicle(*vehicle, origin);
    if (!r.ok()) return Fail("run: register " + v.vehicle_id(), r.status());
    vehicle_ids.push_back(v.vehicle_id());
  }
  v1::LogRecord record;
  uint64_t records = 0, rejected = 0;
  int64_t first_ns = 0, last_ns = 0;
  while ((*reader)->Next(&record)) {
    ++records;
    auto message = FromProto(record.message());
    AcceptOutcome outcome;
    if (message.ok()) {
      if (first_ns == 0) first_ns = message->stamp_ns;
      last_ns = std::max(last_ns, message->stamp_ns);
      outcome = engine.Accept(record.vehicle_id(), std::move(*message));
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
  for (const auto& id : vehicle_ids) {
    // The end of the log ends each trajectory (as `replay --finish` does): the open radar cycle is processed.
    const auto c = engine.FinishTrajectory(id, std::chrono::hours(1));
    if (!c.ok()) return Fail("run", c.status());
    trajectories[id] = *engine.GetTrajectory(id);
  }
  for (const auto& v : engine.GetVehicleStatus()) scans += v.scans_processed;
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const auto raster = engine.GetMap(vehicle_ids.empty() ? "default" : engine.ListVehicles("")[0].map_id, std::nullopt, 0.0);
  if (!raster.ok()) return Fail("run: map", raster.status());
  if (auto s = WriteMapProducts(o.out, *raster); !s.ok()) return Fail("run", s);
  if (auto s = WriteTrajectoryProducts(o.out, trajectories); !s.ok()) return Fail("run", s);
  uint64_t poses = 0;
  for (const auto& [id, t] : trajectories) poses += t.size();
  const double data_duration_s = static_cast<double>(last_ns - first_ns) * 1e-9;
  const nlohmann::json summary = {{"log", o.log}, {"vehicles", vehicle_ids.size()}, {"records", records},
                                  {"rejected", rejected}, {"scans", scans}, {"scans_ingested", scans}, {"poses", poses},
                                  {"wall_s", wall_s}, {"data_duration_s", data_duration_s},
                                  {"realtime_factor", wall_s > 0 ? data_duration_s / wall_s : 0.0},
                                  {"worker_threads", config.engine.worker_threads}, {"pose_source", "EKF"}};
  if (auto s = WriteJson(o.out + "/summary.json", summary); !s.ok()) return Fail("run", s);
  if (g.json) PrintJson(summary);
  else std::printf("processed %llu messages (%llu scans) of %.1f s of data in %.2f s; products in %s/\n",
                   static_cast<unsigned long long>(records), static_cast<unsigned long long>(scans), data_duration_s,
                   wall_s, o.out.c_str());
  return rejected > 0 ? 3 : 0;
}

}  // namespace fleetslam::cli
