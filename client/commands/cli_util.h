// Helpers shared by the CLI commands.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include <google/protobuf/message.h>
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
// An API message as JSON, by protobuf's JSON printer (the proto3 JSON mapping, docs/api.md "JSON output"): the
// proto's field names, every field printed (zeros and empty lists too, so every counter is always there), in
// the proto's order; 64-bit integers are strings and enums their names, as the mapping says.
nlohmann::ordered_json MessageJson(const google::protobuf::Message& message);
// Prints `cli_keys` (what the CLI adds: the vehicle asked about, wall time), then MessageJson(message).
void PrintMessageJson(const google::protobuf::Message& message,
                      const nlohmann::ordered_json& cli_keys = nlohmann::ordered_json::object());
// A log's vehicle as replay and run register it (commands.h, LogVehicleOptions).
v1::Vehicle ApplyLogVehicleOptions(v1::Vehicle vehicle, const LogVehicleOptions& options);

}  // namespace fleetslam::cli
