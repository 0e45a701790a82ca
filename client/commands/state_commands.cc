// `fleetslam save-state PATH` and `fleetslam load-state PATH`: the server's SaveState / LoadState (PATH is on
// the server, relative to its server.state_dir).
#include <chrono>
#include <cstdio>

#include "client/commands/cli_util.h"
#include "client/commands/commands.h"

namespace fleetslam::cli {

int SaveState(const Global& g, const std::string& path) {
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  const auto start = std::chrono::steady_clock::now();
  const auto r = client->SaveState(path);
  if (!r.ok()) return Fail("save-state " + path, r.status());
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (g.json) {
    PrintMessageJson(*r, {{"wall_s", wall_s}});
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
    PrintMessageJson(*r, {{"wall_s", wall_s}});
  } else {
    std::printf("loaded %d maps and %d vehicles (finished) from %s (%.2f s)\n", r->map_ids_size(),
                r->vehicle_ids_size(), path.c_str(), wall_s);
  }
  return 0;
}

}  // namespace fleetslam::cli
