#include "api/state_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/engine/fleet_engine.h"
#include "core/sensor/test_rigs.h"

namespace fleetslam {
namespace {

// A state with one map and one vehicle holding every kind of item.
EngineState ExampleState() {
  EngineState state;
  SavedMap m;
  m.map_id = "city";
  m.origin = {48.1, 11.5, 520.0};
  FusedBoundary b;
  b.id = 3;
  b.points_world = {{1.0, 2.0}, {3.0, 4.5}};
  b.weight = {0.9, 1.7};
  b.observations = {1, 2};
  b.mass = {0.7, 0.2, 0.1};
  b.vehicles = {"car-1"};
  m.boundaries = {b};
  m.next_boundary_id = 4;
  m.octomap_tree_data = std::string("\x01\x02\x00\x03", 4);
  m.octomap_resolution_m = 0.2;
  state.maps.push_back(std::move(m));

  SavedVehicle v;
  v.vehicle = testing::TestVehicle("car-1");
  v.vehicle.map_id = "city";
  v.counters = {10, 1, 9, 11, 11};
  v.finished = true;
  v.optimized = true;
  v.trajectory = {{1000, Rigid2d({1.0, 2.0}, 0.3)}, {2000, Rigid2d({1.5, 2.1}, 0.31)}};
  ProbabilityGridOptions grid_options;
  grid_options.tile_size_cells = 8;
  ProbabilityGrid grid(grid_options);
  grid.AddLogOdds({3, 4}, 1.5f);
  grid.AddLogOdds({-9, 2}, -0.5f);
  v.submaps.push_back({std::make_shared<const Submap2d>(0, Rigid2d({5.0, 6.0}, 1.0), std::move(grid), 40),
                       Rigid2d({5.0, 6.0}, 1.0)});
  auto rays = std::make_shared<std::vector<Ray>>(std::vector<Ray>{{{0.0, 0.0}, {10.0, 1.0}, 0.25}});
  v.recent_nodes.push_back({41, Rigid2d({7.0, 8.0}, -0.5), rays});
  v.pose_graph.poses_2d = {{0, Rigid2d({1.0, 2.0}, 0.3)}, {1000000000, Rigid2d({5.0, 6.0}, 1.0)}};
  v.pose_graph.fixed_ids = {0};
  PoseGraphEdge2d e;
  e.from_id = 1000000000;
  e.to_id = 0;
  e.T_from_to = Rigid2d({0.5, -0.5}, 0.1);
  e.information << 100, 1, 2, 1, 200, 3, 2, 3, 400;
  v.pose_graph.edges_2d = {e};
  v.scans_processed = 123;
  v.distance_travelled_m = 45.5;
  state.vehicles.push_back(std::move(v));
  return state;
}

TEST(StateFileTest, EveryItemRoundTripsThroughTheProto) {
  v1::StateFile file = ToProto(ExampleState(), "9.9.9");
  EXPECT_EQ(file.format_version(), kStateFormatVersion);
  EXPECT_EQ(file.server_version(), "9.9.9");
  std::string bytes;
  ASSERT_TRUE(file.SerializeToString(&bytes));
  v1::StateFile parsed;
  ASSERT_TRUE(parsed.ParseFromString(bytes));
  const auto back = FromProto(parsed);
  ASSERT_TRUE(back.ok()) << back.status().ToString();

  ASSERT_EQ(back->maps.size(), 1u);
  const SavedMap& m = back->maps[0];
  EXPECT_EQ(m.map_id, "city");
  EXPECT_DOUBLE_EQ(m.origin.latitude_deg, 48.1);
  EXPECT_EQ(m.octomap_tree_data, std::string("\x01\x02\x00\x03", 4));
  EXPECT_EQ(m.next_boundary_id, 4u);
  ASSERT_EQ(m.boundaries.size(), 1u);
  EXPECT_EQ(m.boundaries[0].id, 3u);
  EXPECT_EQ(m.boundaries[0].points_world[1], Eigen::Vector2d(3.0, 4.5));
  EXPECT_EQ(m.boundaries[0].observations[1], 2u);
  EXPECT_DOUBLE_EQ(m.boundaries[0].mass.not_boundary, 0.2);
  EXPECT_EQ(m.boundaries[0].vehicles.count("car-1"), 1u);
  EXPECT_FALSE(m.grid.has_value());

  ASSERT_EQ(back->vehicles.size(), 1u);
  const SavedVehicle& v = back->vehicles[0];
  EXPECT_EQ(v.vehicle.vehicle_id, "car-1");
  EXPECT_EQ(v.vehicle.map_id, "city");
  EXPECT_EQ(v.counters.last_accepted_seq, 11u);
  EXPECT_EQ(v.counters.messages_rejected, 1u);
  EXPECT_TRUE(v.finished && v.optimized);
  ASSERT_EQ(v.trajectory.size(), 2u);
  EXPECT_EQ(v.trajectory[1].stamp_ns, 2000);
  EXPECT_DOUBLE_EQ(v.trajectory[1].T_world_vehicle.yaw_rad(), 0.31);
  ASSERT_EQ(v.submaps.size(), 1u);
  const Submap2d& submap = *v.submaps[0].submap;
  EXPECT_EQ(submap.num_scans(), 40);
  EXPECT_TRUE(submap.finished());
  EXPECT_DOUBLE_EQ(v.submaps[0].T_world_submap.x_m(), 5.0);
  EXPECT_EQ(submap.grid().tile_size_cells(), 8);
  EXPECT_FLOAT_EQ(*submap.grid().LogOdds({3, 4}), 1.5f);
  EXPECT_FLOAT_EQ(*submap.grid().LogOdds({-9, 2}), -0.5f);
  EXPECT_FALSE(submap.grid().LogOdds({0, 0}).has_value());  // unknown stays unknown
  ASSERT_EQ(v.recent_nodes.size(), 1u);
  EXPECT_EQ(v.recent_nodes[0].index, 41);
  ASSERT_EQ(v.recent_nodes[0].rays_node->size(), 1u);
  EXPECT_DOUBLE_EQ((*v.recent_nodes[0].rays_node)[0].hit_m.x(), 10.0);
  EXPECT_DOUBLE_EQ((*v.recent_nodes[0].rays_node)[0].range_sigma_m, 0.25);
  EXPECT_EQ(v.pose_graph.poses_2d.size(), 2u);
  EXPECT_EQ(v.pose_graph.fixed_ids.count(0), 1u);
  EXPECT_EQ(v.scans_processed, 123u);
  EXPECT_DOUBLE_EQ(v.distance_travelled_m, 45.5);
  ASSERT_EQ(v.pose_graph.edges_2d.size(), 1u);
  EXPECT_EQ(v.pose_graph.edges_2d[0].information, ExampleState().vehicles[0].pose_graph.edges_2d[0].information);
}

TEST(StateFileTest, MalformedFilesAreRefusedNamingTheItem) {
  v1::StateFile file = ToProto(ExampleState(), "x");
  file.set_format_version(kStateFormatVersion + 1);
  EXPECT_NE(FromProto(file).status().message().find("format_version"), std::string::npos);

  file = ToProto(ExampleState(), "x");
  file.mutable_vehicles(0)->mutable_submaps(0)->mutable_grid()->mutable_tiles(0)->mutable_log_odds()->resize(7);
  auto bad = FromProto(file);
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("vehicles[0] (\"car-1\").submaps[0].grid.tiles[0].log_odds"), std::string::npos)
      << bad.status().message();
  file = ToProto(ExampleState(), "x");
  file.mutable_vehicles(0)->mutable_submaps(0)->mutable_grid()->mutable_tiles(0)->mutable_known()->resize(3);
  EXPECT_NE(FromProto(file).status().message().find("tiles[0].known"), std::string::npos);

  file = ToProto(ExampleState(), "x");
  file.mutable_vehicles(0)->mutable_trajectory(1)->mutable_t_world_vehicle()->set_x_m(std::nan(""));
  EXPECT_NE(FromProto(file).status().message().find("trajectory[1]: not finite"), std::string::npos);

  file = ToProto(ExampleState(), "x");
  file.mutable_maps(0)->mutable_boundaries(0)->add_x_m(1.0);
  EXPECT_NE(FromProto(file).status().message().find("one value per vertex"), std::string::npos);

  file = ToProto(ExampleState(), "x");
  file.mutable_vehicles(0)->mutable_pose_graph()->mutable_edges(0)->clear_information_upper();
  EXPECT_NE(FromProto(file).status().message().find("information_upper"), std::string::npos);
}

TEST(StateFileTest, WritesAtomicallyAndReadsBack) {
  const std::string dir = std::filesystem::temp_directory_path() / ("fleetslam_state_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/a.fsstate";
  const auto bytes = WriteStateFile(path, ExampleState(), "1.0");
  ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
  EXPECT_EQ(*bytes, std::filesystem::file_size(path));
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) files += entry.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 1) << "the temporary file is left behind";
  const auto back = ReadStateFile(path);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->vehicles[0].trajectory.size(), 2u);

  EXPECT_EQ(ReadStateFile(dir + "/missing.fsstate").status().code(), StatusCode::kNotFound);
  std::ofstream(dir + "/junk.fsstate") << "this is not a protobuf message at all \xff\xff\xff";
  EXPECT_EQ(ReadStateFile(dir + "/junk.fsstate").status().code(), StatusCode::kInvalidArgument);
  // The same bytes in memory (ParseStateFile): the same state, errors naming what the caller names.
  std::ifstream file(path, std::ios::binary);
  const std::string bytes_read((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const auto parsed = ParseStateFile(bytes_read, "memory");
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  EXPECT_EQ(parsed->vehicles[0].trajectory.size(), 2u);
  EXPECT_EQ(ParseStateFile("\xff\xff\xff", "memory").status().message(),
            "memory is not a fleetslam state file (it does not parse as fleetslam.v1.StateFile)");
  EXPECT_EQ(WriteStateFile(dir + "/no/such/dir/x.fsstate", ExampleState(), "1.0").status().code(), StatusCode::kInternal);
  std::filesystem::remove_all(dir);
}

TEST(StateFileTest, SaveEngineStateCreatesTheDirectoriesAndAnswersWhatItWrote) {
  FleetEngine engine{EngineOptions{}};
  VehicleDescription vehicle = testing::TestVehicle("car-1");
  vehicle.map_id = "city";
  ASSERT_TRUE(engine.RegisterVehicle(vehicle, std::nullopt).ok());
  const std::string dir = std::filesystem::temp_directory_path() / ("fleetslam_save_" + std::to_string(getpid()));
  const std::string path = dir + "/2026/12/city.fsstate";  // neither directory exists yet
  const auto saved = SaveEngineState(engine.CaptureState(), path, "1.0");
  ASSERT_TRUE(saved.ok()) << saved.status().ToString();
  EXPECT_EQ(saved->path(), path);
  EXPECT_EQ(saved->bytes(), std::filesystem::file_size(path));
  ASSERT_EQ(saved->map_ids_size(), 1);
  EXPECT_EQ(saved->map_ids(0), "city");
  ASSERT_EQ(saved->vehicle_ids_size(), 1);
  EXPECT_EQ(saved->vehicle_ids(0), "car-1");

  auto state = ReadStateFile(path);
  ASSERT_TRUE(state.ok()) << state.status().ToString();
  FleetEngine restored{EngineOptions{}};
  ASSERT_TRUE(restored.RestoreState(std::move(*state)).ok());
  ASSERT_EQ(restored.ListVehicles("city").size(), 1u);

  std::ofstream(dir + "/file") << "a file where a directory should be";
  const auto blocked = SaveEngineState(engine.CaptureState(), dir + "/file/x.fsstate", "1.0");
  EXPECT_EQ(blocked.status().code(), StatusCode::kInternal);
  EXPECT_NE(blocked.status().message().find(dir + "/file/x.fsstate"), std::string::npos) << blocked.status().message();
  std::filesystem::remove_all(dir);
}

TEST(StateFileTest, PathsStayInsideTheStateDirectory) {
  EXPECT_EQ(*ResolveStatePath("/var/lib/fleetslam/state", "city.fsstate"), "/var/lib/fleetslam/state/city.fsstate");
  EXPECT_EQ(*ResolveStatePath("state", "2026/12/city.fsstate"), "state/2026/12/city.fsstate");
  for (const std::string bad : {"", "/etc/passwd", "../x", "a/../../x", "a//b", "./x", "a b", "x\\y", "a/"}) {
    const auto r = ResolveStatePath("state", bad);
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << bad;
    EXPECT_NE(r.status().message().find("path"), std::string::npos) << bad;
  }
}

}  // namespace
}  // namespace fleetslam
