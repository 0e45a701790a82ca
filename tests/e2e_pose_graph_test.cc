// The pose graph through the service (issue "SLAM core", offline runner): `fleetslam run` and the same log
// streamed through fleetslam-server (fixed worker count, the shipped config) give the same optimised
// trajectories and the same map after the final optimisation; RunFinalOptimization, GetTrajectory's pose
// source and ExportPoseGraph answer as documented.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "client/fleet_client.h"
#include "core/io/tum_trajectory.h"
#include "core/sensor/rig.h"
#include "tests/message_json.h"
#include "tests/server_process.h"

namespace fleetslam {
namespace {

using testing::ReadFile;
using testing::RunCli;

TEST(PoseGraphE2eTest, RunAndServerGiveTheSameOptimisedResult) {
  const std::string dir = testing::MakeTempDir();
  const std::string log = dir + "/demo.log";
  const auto sim = RunCli({"sim", "--scenario", "demo-loop", "--seed", "4", "--duration", "30", "-o", log});
  ASSERT_EQ(sim.exit_code, 0) << sim.out;

  // Offline (the shipped defaults: fleet closures in the final optimisation only, engine.merge.fleet_closures;
  // live ones depend on how far each vehicle has got when another solves, which a server's timing decides).
  const auto run = RunCli({"run", log, "--out", dir + "/run", "--threads", "2", "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const auto summary = nlohmann::json::parse(run.out);
  EXPECT_EQ(summary["pose_source"], "OPTIMIZED");
  ASSERT_TRUE(summary.contains("pose_graph"));
  const auto graph = testing::ParseMessageJson<v1::PoseGraphCounters>(summary["pose_graph"]["demo-car"]);
  EXPECT_GT(graph.nodes(), 50u);
  EXPECT_GT(graph.gnss_priors(), 10u);
  EXPECT_EQ(graph.nodes_rejected(), 0u);
  // Both cars are placed by GNSS, so neither takes fleet closures (docs/fleet.md: they would override its GNSS
  // priors by the other car's GNSS error).
  for (const std::string vehicle : {"demo-car", "demo-car-2"}) {
    const auto g = testing::ParseMessageJson<v1::PoseGraphCounters>(summary["pose_graph"][vehicle]);
    EXPECT_EQ(g.peer_submaps(), 0u) << vehicle;
    EXPECT_EQ(g.fleet_closures_added(), 0u) << vehicle;
  }
  const auto map_status = testing::ParseMessageJson<v1::MapStatus>(summary["maps"][kDefaultMapId]);
  EXPECT_GT(map_status.rebuilds(), 0u);

  // Through the server (config/server.yaml: 2 worker threads).
  testing::ServerProcess server;
  ASSERT_TRUE(server.ready());
  const auto replay = RunCli({"--server", server.address(), "replay", log, "--finish", "--no-progress", "--json"});
  ASSERT_EQ(replay.exit_code, 0) << replay.out;
  const auto optimize = RunCli({"--server", server.address(), "optimize", "--json"});
  ASSERT_EQ(optimize.exit_code, 0) << optimize.out;

  for (const std::string vehicle : {"demo-car", "demo-car-2"}) {
    const std::string served = dir + "/served_" + vehicle + ".tum";
    const auto traj = RunCli({"--server", server.address(), "trajectory", vehicle, "--format", "tum", "-o", served});
    ASSERT_EQ(traj.exit_code, 0) << traj.out;
    const auto a = ParseTum(ReadFile(dir + "/run/trajectory_" + vehicle + ".tum"));
    const auto b = ParseTum(ReadFile(served));
    ASSERT_TRUE(a.ok() && b.ok());
    ASSERT_EQ(a->size(), b->size()) << vehicle;
    ASSERT_GT(a->size(), 100u);
    double worst_m = 0.0;
    for (std::size_t i = 0; i < a->size(); ++i) {
      EXPECT_EQ((*a)[i].stamp_ns, (*b)[i].stamp_ns);
      worst_m = std::max(worst_m, ((*a)[i].T_world_vehicle.translation() - (*b)[i].T_world_vehicle.translation()).norm());
    }
    EXPECT_LT(worst_m, 1e-6) << vehicle;  // TUM text keeps about 1e-9 m
  }
  const std::string served_png = dir + "/served.png";
  const auto map = RunCli({"--server", server.address(), "map", "--format", "png", "-o", served_png});
  ASSERT_EQ(map.exit_code, 0) << map.out;
  EXPECT_EQ(ReadFile(served_png), ReadFile(dir + "/run/map.png")) << "the assembled maps differ";

  auto client = FleetClient::Connect(server.address(), std::chrono::seconds(5));
  ASSERT_TRUE(client.ok());
  const auto trajectory = (*client)->GetTrajectory("demo-car");
  ASSERT_TRUE(trajectory.ok());
  EXPECT_EQ(trajectory->source(), v1::POSE_SOURCE_OPTIMIZED);

  const std::string g2o = dir + "/graph.g2o";
  const auto exported = RunCli({"--server", server.address(), "export-pose-graph", "-o", g2o, "--json"});
  ASSERT_EQ(exported.exit_code, 0) << exported.out;
  const auto e = nlohmann::json::parse(exported.out);
  EXPECT_GT(e["vertices"].get<int>(), 100);
  EXPECT_GT(e["edges"].get<int>(), e["vertices"].get<int>());  // odometry + one or two scan matches per node
  // Each vehicle's graph is one block, named in a comment line. A fleet closure enters a vehicle's graph with a
  // fixed copy of the other car's submap, not the other car's own node (and GNSS priors are not in g2o), so the
  // file's graph has two components, which optimize-g2o reads and refuses as not connected.
  const std::string text = ReadFile(g2o);
  EXPECT_NE(text.find("# vehicle demo-car: trajectory nodes 0.."), std::string::npos);
  EXPECT_NE(text.find("# vehicle demo-car-2: trajectory nodes "), std::string::npos);
  const auto reread = RunCli({"optimize-g2o", g2o, "--json"});
  EXPECT_NE(reread.exit_code, 0);
  const auto missing = RunCli({"--server", server.address(), "optimize", "--map", "nowhere"});
  EXPECT_NE(missing.exit_code, 0);
}

}  // namespace
}  // namespace fleetslam
