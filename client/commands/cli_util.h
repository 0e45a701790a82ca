// Helpers shared by the CLI commands.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "client/fleet_client.h"
#include "core/common/status.h"

namespace fleetslam::cli {

struct Global;
struct LogVehicleOptions;

// Connects or prints why not (returns nullptr).
std::unique_ptr<FleetClient> ConnectOrReport(const Global& g);
// Prints "fleetslam: <what>: CODE: message" to stderr and returns 1.
int Fail(const std::string& what, const fleetslam::Status& status);
void PrintJson(const nlohmann::json& j);
// A log's vehicle as replay and run register it (commands.h, LogVehicleOptions).
v1::Vehicle ApplyLogVehicleOptions(v1::Vehicle vehicle, const LogVehicleOptions& options);

}  // namespace fleetslam::cli
