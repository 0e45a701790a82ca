// Saved state and localization through the service (issue "SLAM core": the state can be saved and loaded,
// and a loaded map can be used for localization-only sessions that do not modify it): a server maps a drive
// and saves; a second server process loads the file and answers the same map, trajectories and pose graph;
// a second drive of the same route localizes in the loaded map and leaves it unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "client/fleet_client.h"
#include "core/sensor/rig.h"
#include "tests/message_json.h"
#include "tests/server_process.h"

namespace fleetslam {
namespace {

using testing::ReadFile;
using testing::RunCli;

// The default configuration with the state directory in `dir`. Without the durable store: these tests are
// about state files, which a server with its store would not need to load (e2e_crash_test.cc covers that).
std::string ConfigWithStateDir(const std::string& dir) {
  const std::string path = dir + "/server.yaml";
  std::ofstream(path) << "server:\n  state_dir: " << dir << "/state\n  durability: none\n";
  return path;
}

double WorldRmse(const std::string& truth, const std::string& vehicle, const std::string& tum) {
  const auto eval = RunCli({"eval", "trajectory", "--reference", truth, "--vehicle", vehicle, "--estimate", tum, "--json"});
  EXPECT_EQ(eval.exit_code, 0) << eval.out;
  return nlohmann::json::parse(eval.out)["world_rmse_m"].get<double>();
}

TEST(StateE2eTest, SavedMapLoadsIntoANewServerAndALocalizingDriveLeavesItUnchanged) {
  const std::string dir = testing::MakeTempDir();
  const std::string config = ConfigWithStateDir(dir);
  const std::string mapping_log = dir + "/mapping.log", again_log = dir + "/again.log";
  ASSERT_EQ(RunCli({"sim", "--scenario", "demo-loop", "--seed", "4", "--duration", "30", "-o", mapping_log}).exit_code, 0);
  ASSERT_EQ(RunCli({"sim", "--scenario", "demo-loop", "--seed", "5", "--duration", "30", "-o", again_log, "--truth",
                    dir + "/again.json"}).exit_code, 0);

  // Server 1 maps and saves.
  std::string saved_g2o;
  {
    testing::ServerProcess server(config);
    ASSERT_TRUE(server.ready());
    ASSERT_EQ(RunCli({"--server", server.address(), "replay", mapping_log, "--finish", "--no-progress", "--json"}).exit_code, 0);
    ASSERT_EQ(RunCli({"--server", server.address(), "optimize"}).exit_code, 0);
    const auto save = RunCli({"--server", server.address(), "save-state", "city/demo.fsstate", "--json"});
    ASSERT_EQ(save.exit_code, 0) << save.out;
    const auto s = testing::ParseMessageJson<v1::SaveStateResponse>(nlohmann::json::parse(save.out), {"wall_s"});
    EXPECT_EQ(s.path(), dir + "/state/city/demo.fsstate");
    EXPECT_GT(s.bytes(), 100000u);
    EXPECT_EQ(s.vehicle_ids_size(), 2);
    ASSERT_EQ(RunCli({"--server", server.address(), "map", "--format", "png", "-o", dir + "/saved.png"}).exit_code, 0);
    ASSERT_EQ(RunCli({"--server", server.address(), "trajectory", "demo-car", "-o", dir + "/saved.tum"}).exit_code, 0);
    ASSERT_EQ(RunCli({"--server", server.address(), "export-pose-graph", "-o", dir + "/saved.g2o"}).exit_code, 0);
    saved_g2o = ReadFile(dir + "/saved.g2o");
  }

  // Server 2 loads it: the same answers, and the restored vehicles are finished.
  testing::ServerProcess server(config);
  ASSERT_TRUE(server.ready());
  const auto load = RunCli({"--server", server.address(), "load-state", "city/demo.fsstate", "--json"});
  ASSERT_EQ(load.exit_code, 0) << load.out;
  EXPECT_EQ(nlohmann::json::parse(load.out)["map_ids"], nlohmann::json::array({kDefaultMapId}));
  ASSERT_EQ(RunCli({"--server", server.address(), "map", "--format", "png", "-o", dir + "/loaded.png"}).exit_code, 0);
  EXPECT_EQ(ReadFile(dir + "/loaded.png"), ReadFile(dir + "/saved.png")) << "the loaded map differs";
  ASSERT_EQ(RunCli({"--server", server.address(), "trajectory", "demo-car", "-o", dir + "/loaded.tum"}).exit_code, 0);
  EXPECT_EQ(ReadFile(dir + "/loaded.tum"), ReadFile(dir + "/saved.tum"));
  ASSERT_EQ(RunCli({"--server", server.address(), "export-pose-graph", "-o", dir + "/loaded.g2o"}).exit_code, 0);
  EXPECT_EQ(ReadFile(dir + "/loaded.g2o"), saved_g2o);
  auto client = FleetClient::Connect(server.address(), std::chrono::seconds(5));
  ASSERT_TRUE(client.ok());
  const auto status = (*client)->GetStatus();
  ASSERT_TRUE(status.ok());
  ASSERT_EQ(status->vehicles_size(), 2);
  EXPECT_TRUE(status->vehicles(0).restored());
  EXPECT_TRUE(status->vehicles(0).finished());
  // Loading it twice is refused without changing anything; the same ids cannot stream again.
  EXPECT_EQ(RunCli({"--server", server.address(), "load-state", "city/demo.fsstate"}).exit_code, 1);
  EXPECT_NE(RunCli({"--server", server.address(), "replay", mapping_log, "--no-progress"}).exit_code, 0);

  // The route driven again (other noise, other seed), localizing: the map does not change, and the drive is
  // placed in it at least as well as mapping it afresh would place it.
  const auto localize = RunCli({"--server", server.address(), "replay", again_log, "--localize", "--id-suffix", "-loc",
                                "--finish", "--no-progress", "--json"});
  ASSERT_EQ(localize.exit_code, 0) << localize.out;
  ASSERT_EQ(RunCli({"--server", server.address(), "optimize"}).exit_code, 0);
  ASSERT_EQ(RunCli({"--server", server.address(), "map", "--format", "png", "-o", dir + "/after.png"}).exit_code, 0);
  EXPECT_EQ(ReadFile(dir + "/after.png"), ReadFile(dir + "/saved.png")) << "localization changed the map";
  const auto after = (*client)->GetStatus();
  ASSERT_TRUE(after.ok());
  for (const auto& v : after->vehicles()) {
    if (v.vehicle_id() != "demo-car-loc") continue;
    EXPECT_EQ(v.mode(), v1::SESSION_MODE_LOCALIZATION);
    EXPECT_GT(v.pose_graph().map_matches_added(), 5u);
    EXPECT_EQ(v.point_clouds().clouds_inserted(), 0u);
  }
  ASSERT_EQ(RunCli({"--server", server.address(), "trajectory", "demo-car-loc", "-o", dir + "/loc.tum"}).exit_code, 0);
  const auto fresh = RunCli({"run", again_log, "--out", dir + "/fresh", "--threads", "2"});
  ASSERT_EQ(fresh.exit_code, 0) << fresh.out;
  const double localized_m = WorldRmse(dir + "/again.json", "demo-car", dir + "/loc.tum");
  const double fresh_m = WorldRmse(dir + "/again.json", "demo-car", dir + "/fresh/trajectory_demo-car.tum");
  EXPECT_LT(localized_m, 0.5);
  EXPECT_LT(localized_m, fresh_m + 0.05) << "localized " << localized_m << " m, mapped afresh " << fresh_m << " m";
}

// server.save_state_on_shutdown: SIGTERM processes what was accepted, saves, and exits 0; the next server
// starts from the file (--load-state) with the same trajectory.
TEST(StateE2eTest, ServerSavesItsStateOnShutdownAndTheNextOneStartsFromIt) {
  const std::string dir = testing::MakeTempDir();
  const std::string config = dir + "/server.yaml";
  std::ofstream(config) << "server:\n  state_dir: " << dir << "/state\n  durability: none\n"
                         << "  save_state_on_shutdown: last/shutdown.fsstate\n";
  const std::string log = dir + "/drive.log";
  ASSERT_EQ(RunCli({"sim", "--scenario", "demo-loop", "--seed", "3", "--duration", "20", "-o", log}).exit_code, 0);
  std::string before;
  {
    testing::ServerProcess server(config);
    ASSERT_TRUE(server.ready());
    ASSERT_EQ(RunCli({"--server", server.address(), "replay", log, "--no-progress"}).exit_code, 0);
    ASSERT_EQ(RunCli({"--server", server.address(), "trajectory", "demo-car", "-o", dir + "/before.tum"}).exit_code, 0);
    before = ReadFile(dir + "/before.tum");
    ASSERT_GT(std::count(before.begin(), before.end(), '\n'), 100) << "the drive left no trajectory";
    EXPECT_EQ(server.Terminate(), 0);
  }
  const std::string saved = dir + "/state/last/shutdown.fsstate";
  ASSERT_FALSE(ReadFile(saved).empty()) << "nothing saved on shutdown";
  std::ofstream(dir + "/plain.yaml") << "server:\n  state_dir: " << dir << "/state\n  durability: none\n";
  testing::ServerProcess next(dir + "/plain.yaml", {"--load-state", saved});
  ASSERT_TRUE(next.ready());
  ASSERT_EQ(RunCli({"--server", next.address(), "trajectory", "demo-car", "-o", dir + "/after.tum"}).exit_code, 0);
  EXPECT_EQ(ReadFile(dir + "/after.tum"), before);
}

}  // namespace
}  // namespace fleetslam
