#include "client/commands/cli_util.h"

#include <iostream>

#include "client/commands/commands.h"

namespace fleetslam::cli {

std::unique_ptr<FleetClient> ConnectOrReport(const Global& g) {
  auto client = FleetClient::Connect(g.server, std::chrono::milliseconds(g.connect_timeout_ms));
  if (!client.ok()) {
    Fail("connect", client.status());
    return nullptr;
  }
  return std::move(*client);
}

int Fail(const std::string& what, const fleetslam::Status& status) {
  std::fprintf(stderr, "fleetslam: %s: %s\n", what.c_str(), status.ToString().c_str());
  return 1;
}

void PrintJson(const nlohmann::json& j) { std::cout << j.dump(2) << std::endl; }

}  // namespace fleetslam::cli
