// `fleetslam save-state PATH` and `fleetslam load-state PATH`: the server's SaveState / LoadState (PATH is on
// the server, relative to its server.state_dir).
#include <chrono>
#include <cstdio>

#include "client/commands/cli_util.h"
#include "client/commands/commands.h"

namespace fleetslam::cli {
namespace {

template <typename Response>
nlohmann::json Ids(const Response& r) {
  return {{"map_ids", std::vector<std::string>(r.map_ids().begin(), r.map_ids().end())},
          {"vehicle_ids", std::vector<std::string>(r.vehicle_ids().begin(), r.vehicle_ids().end())}};
}

}  // namespace

int SaveState(const Global& g, const std::string& path) {
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  const auto start = std::chrono::steady_clock::now();
  const auto r = client->SaveState(path);
  if (!r.ok()) return Fail("save-state " + path, r.status());
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (g.json) {
    nlohmann::json j = Ids(*r);
    j["path"] = r->path();
    j["bytes"] = r->bytes();
    j["wall_s"] = wall_s;
    PrintJson(j);
  } else {
    std::printf("saved %d maps and %d vehicles to %s on the server (%.1f MB, %.2f s)\n", r->map_ids_size(),
                r->vehicle_ids_size(), r->path().c_str(), static_cast<double>(r->bytes()) / 1e6, wall_s);
  }
  return 0;
}

int LoadState(const Global& g, const std::string& path) {
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  const auto start = std::chrono::steady_clock::now();
  const auto r = client->LoadState(path);
  if (!r.ok()) return Fail("load-state " + path, r.status());
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (g.json) {
    nlohmann::json j = Ids(*r);
    j["wall_s"] = wall_s;
    PrintJson(j);
  } else {
    std::printf("loaded %d maps and %d vehicles (finished) from %s (%.2f s)\n", r->map_ids_size(),
                r->vehicle_ids_size(), path.c_str(), wall_s);
  }
  return 0;
}

}  // namespace fleetslam::cli
