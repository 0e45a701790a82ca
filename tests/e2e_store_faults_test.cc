// The durable store's faults as a client meets them (issue "durable ingest"): a full store and a state
// directory that cannot be written. Each gives the client a clear status naming the reason, the server keeps
// serving queries, and nothing acknowledged is lost.
#include <gtest/gtest.h>

#include <fstream>

#include "client/fleet_client.h"
#include "client/log_source.h"
#include "tests/server_process.h"

namespace fleetslam {
namespace {

using testing::RunCli;
using testing::ServerProcess;

std::string WriteConfig(const std::string& dir, const std::string& server_keys) {
  const std::string path = dir + "/server.yaml";
  std::ofstream(path) << "server:\n" << server_keys;
  return path;
}

v1::RegisterVehicleRequest FirstVehicle(const std::string& log) {
  auto reader = LogReader::Open(log);
  EXPECT_TRUE(reader.ok());
  return reader.ok() ? LogRegistration((*reader)->header(), 0) : v1::RegisterVehicleRequest{};
}

TEST(StoreFaultsE2eTest, AFullStoreRefusesDataWithResourceExhaustedAndKeepsWhatItAcknowledged) {
  const std::string dir = testing::MakeTempDir();
  const std::string log = dir + "/drive.log";
  ASSERT_EQ(RunCli({"sim", "--scenario", "demo-loop", "--seed", "2", "--duration", "60", "-o", log}).exit_code, 0);
  const v1::RegisterVehicleRequest vehicle = FirstVehicle(log);
  const std::string id = vehicle.vehicle().vehicle_id();
  // 1 MB holds a part of the drive only.
  const std::string small = WriteConfig(dir, "  state_dir: " + dir + "/state\n  store_max_mb: 1\n");

  uint64_t acknowledged = 0;
  std::string address;
  {
    ServerProcess server(small);
    ASSERT_TRUE(server.ready());
    address = server.address();
    auto client = FleetClient::Connect(server.address(), std::chrono::seconds(10));
    ASSERT_TRUE(client.ok());
    ASSERT_TRUE((*client)->RegisterVehicle(vehicle).ok());
    StreamOptions options;
    options.max_attempts = 1;
    StreamProgress progress;
    LogVehicleSource source(log, id);
    const StreamReport report = (*client)->StreamVehicle(id, &source, options, &progress);
    EXPECT_EQ(report.status.code(), StatusCode::kResourceExhausted) << report.status.ToString();
    EXPECT_NE(report.status.message().find("full"), std::string::npos) << report.status.message();
    EXPECT_TRUE(report.durable);
    acknowledged = report.acknowledged_seq();
    EXPECT_GT(acknowledged, 0u);
    // The server still answers queries, and says why it takes no data.
    const auto status = (*client)->GetStatus();
    ASSERT_TRUE(status.ok());
    EXPECT_EQ(status->durability().mode(), "log");
    EXPECT_FALSE(status->durability().healthy());
    EXPECT_NE(status->durability().error().find("full"), std::string::npos) << status->durability().error();
    EXPECT_TRUE((*client)->GetTrajectory(id).ok());
    server.Kill();
  }
  // Restarted with room: what was acknowledged is there, and the drive completes from where it stopped.
  const std::string roomy = WriteConfig(dir, "  state_dir: " + dir + "/state\n");
  ServerProcess server(roomy, {"--listen", address});
  ASSERT_TRUE(server.ready());
  auto client = FleetClient::Connect(server.address(), std::chrono::seconds(10));
  ASSERT_TRUE(client.ok());
  const auto status = (*client)->GetStatus();
  ASSERT_TRUE(status.ok());
  ASSERT_EQ(status->vehicles_size(), 1);
  EXPECT_GE(status->vehicles(0).last_accepted_seq(), acknowledged);
  EXPECT_EQ(status->durability().recovery().problems_size(), 0);
  StreamProgress progress;
  LogVehicleSource source(log, id);
  const StreamReport report = (*client)->StreamVehicle(id, &source, StreamOptions{}, &progress);
  EXPECT_TRUE(report.status.ok()) << report.status.ToString();
  EXPECT_GT(report.skipped_already_accepted, 0u);
}

TEST(StoreFaultsE2eTest, AStateDirectoryThatCannotBeWrittenRefusesDataWithUnavailableAndServesQueries) {
  const std::string dir = testing::MakeTempDir();
  // /proc takes no new directories, even for root (chmod would not stop root).
  const std::string config = WriteConfig(dir, "  state_dir: /proc/fleetslam-no-such-dir\n");
  ServerProcess server(config);
  ASSERT_TRUE(server.ready()) << "the server must start without its store";
  auto client = FleetClient::Connect(server.address(), std::chrono::seconds(10));
  ASSERT_TRUE(client.ok());
  ASSERT_EQ(RunCli({"sim", "--scenario", "demo-loop", "--seed", "2", "--duration", "2", "-o", dir + "/d.log"}).exit_code, 0);
  const v1::RegisterVehicleRequest vehicle = FirstVehicle(dir + "/d.log");
  const auto registered = (*client)->RegisterVehicle(vehicle);
  EXPECT_EQ(registered.status().code(), StatusCode::kUnavailable) << registered.status().ToString();
  EXPECT_NE(registered.status().message().find("/proc/fleetslam-no-such-dir"), std::string::npos)
      << registered.status().message();
  const auto status = (*client)->GetStatus();
  ASSERT_TRUE(status.ok());
  EXPECT_FALSE(status->durability().healthy());
  EXPECT_EQ(status->vehicles_size(), 0);
}

}  // namespace
}  // namespace fleetslam
