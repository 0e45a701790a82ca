// `fleetslam warnings EGO --follow` against the real server: the warnings of a drive streamed by `fleetslam
// replay` arrive through Subscribe as they arise, and `fleetslam warnings EGO` answers the ones of now.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "api/translate.h"
#include "client/fleet_client.h"
#include "client/log_file.h"
#include "tests/server_process.h"
#include "tools/sim/testing/warning_scenarios.h"

namespace fleetslam {
namespace {

// The simulated drive as a log, as `fleetslam sim` writes one.
void WriteLog(const sim::Scenario& scenario, const std::string& path) {
  const sim::SimOutput drive = sim::Simulate(scenario, 1);
  v1::LogHeader header;
  header.set_description("e2e_warnings_test: " + scenario.name);
  for (const auto& v : scenario.vehicles) *header.add_vehicles() = ToProto(v.vehicle);
  *header.mutable_geodetic_origin() = ToProto(scenario.origin);
  auto writer = LogWriter::Create(path, header);
  ASSERT_TRUE(writer.ok()) << writer.status().ToString();
  v1::LogRecord record;
  for (const auto& r : drive.records) {
    record.set_vehicle_id(r.vehicle_id);
    *record.mutable_message() = ToProto(r.message);
    ASSERT_TRUE((*writer)->Append(record).ok());
  }
  ASSERT_TRUE((*writer)->Close().ok());
}

TEST(WarningsE2eTest, FollowPrintsTheWarningsOfAStreamedDriveAsTheyArise) {
  const std::string dir = testing::MakeTempDir(), log = dir + "/slow-car.log", err = dir + "/follow.err";
  WriteLog(testing::SlowCarAhead(), log);
  testing::ServerProcess server;
  ASSERT_TRUE(server.ready());

  // Registered first: following an unknown vehicle is an error, not an endless wait.
  const auto unknown = testing::RunCli({"--server", server.address(), "warnings", "nobody", "--follow"});
  EXPECT_EQ(unknown.exit_code, 1);
  auto client = FleetClient::Connect(server.address(), std::chrono::seconds(5));
  ASSERT_TRUE(client.ok()) << client.status().ToString();
  v1::RegisterVehicleRequest registration;
  *registration.mutable_vehicle() = ToProto(testing::SlowCarAhead().vehicles.at(0).vehicle);
  ASSERT_TRUE((*client)->RegisterVehicle(registration).ok());

  testing::CommandResult follow;
  std::thread follower([&] {
    // Two changes: the warning arising (CAUTION, then WARNING, or WARNING at once) and the next one.
    follow = testing::RunShell("timeout 120 " + std::string(FLEETSLAM_CLI_BIN) + " --server " + server.address() +
                               " warnings a --follow --max-updates 2 2>" + err);
  });
  // The CLI says so on stderr once the subscription is live.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (testing::ReadFile(err).find("following the warnings of a") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_NE(testing::ReadFile(err).find("following the warnings of a"), std::string::npos) << testing::ReadFile(err);
  const auto replay = testing::RunCli({"--server", server.address(), "replay", log, "--no-progress"});
  EXPECT_EQ(replay.exit_code, 0) << replay.out;
  follower.join();
  EXPECT_EQ(follow.exit_code, 0) << follow.out << testing::ReadFile(err);
  // "4.2 s  a: WARNING a #3  gap ...": the slow car, tracked by the ego's own radars.
  EXPECT_NE(follow.out.find(" a: WARNING a #"), std::string::npos) << follow.out;
  EXPECT_EQ(follow.out.find("all clear"), std::string::npos) << "the first two changes are the warning arising";

  // Without --follow: the warnings of the ego's merged view now (the car is behind it at the end: none ahead).
  const auto now = testing::RunCli({"--server", server.address(), "warnings", "a", "--json"});
  ASSERT_EQ(now.exit_code, 0) << now.out;
  EXPECT_NE(now.out.find("\"ego_vehicle_id\": \"a\""), std::string::npos) << now.out;
}

}  // namespace
}  // namespace fleetslam
