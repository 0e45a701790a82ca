// ExportOctoMap end to end: a log of a vehicle with a forward-looking roof lidar driving towards a wall
// (wheel speed + point clouds), replayed into the real server by `fleetslam replay`, exported by
// `fleetslam export-octomap`, and read back with OctoMap itself: occupied voxels on the wall, free ones in
// front of it, unknown behind it. Also the documented errors and the status counters.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "api/translate.h"
#include "client/fleet_client.h"
#include "client/log_file.h"
#include "core/common/time.h"
#include "tests/message_json.h"
#include "tests/server_process.h"

namespace fleetslam {
namespace {

using testing::RunCli;

constexpr const char* kCar = "lidar-car";
constexpr const char* kMap = "wall-map";
constexpr double kSpeedMps = 1.0;
constexpr double kWallXm = 40.1;          // mid-voxel at 0.2 m, so a few cm of odometry error stay in one voxel
const Eigen::Vector3d kLidarVehicleM(1.5, 0.0, 1.8);
constexpr int64_t kStartNs = 1700000000LL * 1000000000LL;

VehicleDescription LidarCar() {
  VehicleDescription v;
  v.vehicle_id = kCar;
  v.map_id = kMap;
  PointCloudMount lidar;
  lidar.sensor_id = "roof";
  lidar.T_vehicle_sensor.translation() = kLidarVehicleM;
  lidar.max_range_m = 100.0;
  v.rig.point_clouds.push_back(lidar);
  return v;
}

// The wall x = kWallXm, |y| <= 5 m, 0 <= z <= 3 m (world), as the lidar sees it from the vehicle at `x_m`
// (heading +x): points in the sensor frame.
v1::SensorMessage WallCloud(uint64_t seq, int64_t stamp_ns, double x_m) {
  PointCloud c{"roof", {}, {}};
  const Eigen::Vector3d sensor_world_m = Eigen::Vector3d(x_m, 0.0, 0.0) + kLidarVehicleM;
  for (int iy = -50; iy <= 50; ++iy) {
    for (int iz = 0; iz <= 30; ++iz) {
      const Eigen::Vector3d p_world_m(kWallXm, 0.1 * iy, 0.1 * iz);
      c.points_m.push_back((p_world_m - sensor_world_m).cast<float>());
    }
  }
  return ToProto(SensorMessage{seq, stamp_ns, std::move(c)});
}

class OctoMapE2eTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(testing::MakeTempDir());
    const std::string log = *dir_ + "/wall.log";
    {
      v1::LogHeader header;
      header.set_description("e2e_octomap_test: a roof lidar driving towards a wall");
      *header.add_vehicles() = ToProto(LidarCar());
      *header.mutable_geodetic_origin() = ToProto(GeodeticOrigin{57.7089, 11.9746, 0.0});
      auto writer = LogWriter::Create(log, header);
      ASSERT_TRUE(writer.ok()) << writer.status().ToString();
      // 15 s at 1 m/s, wheel speed at 10 Hz. Without GNSS the vehicle waits max_first_fix_wait_s (10 s) for a
      // world alignment, then maps in its odometry frame (first pose at the origin): the cloud at 1 s is
      // counted, not mapped; those at 11-14 s are mapped from four positions.
      uint64_t seq = 0;
      for (int i = 0; i <= 150; ++i) {
        const int64_t stamp_ns = kStartNs + SecondsToNanos(0.1 * i);
        v1::LogRecord r;
        r.set_vehicle_id(kCar);
        *r.mutable_message() = ToProto(SensorMessage{++seq, stamp_ns, WheelSpeed{kSpeedMps}});
        ASSERT_TRUE((*writer)->Append(r).ok());
        if (i == 10 || i == 110 || i == 120 || i == 130 || i == 140) {
          *r.mutable_message() = WallCloud(++seq, stamp_ns, kSpeedMps * 0.1 * i);
          ASSERT_TRUE((*writer)->Append(r).ok());
        }
      }
      ASSERT_TRUE((*writer)->Close().ok());
    }
    server_ = new testing::ServerProcess();
    ASSERT_TRUE(server_->ready()) << "fleetslam-server did not start";
    auto c = FleetClient::Connect(server_->address(), std::chrono::seconds(5));
    ASSERT_TRUE(c.ok());
    client_ = c->release();
    // A map without point clouds: FAILED_PRECONDITION.
    v1::RegisterVehicleRequest idle;
    VehicleDescription idle_car = LidarCar();
    idle_car.vehicle_id = "idle-car";
    idle_car.map_id = "no-3d-map";
    *idle.mutable_vehicle() = ToProto(idle_car);
    ASSERT_TRUE(client_->RegisterVehicle(idle).ok());
    const auto replay = RunCli({"--server", server_->address(), "replay", log, "--no-progress", "--json"});
    ASSERT_EQ(replay.exit_code, 0) << replay.out;
  }
  static void TearDownTestSuite() {
    delete client_;
    delete server_;
    delete dir_;
  }

  static std::string* dir_;
  static testing::ServerProcess* server_;
  static FleetClient* client_;
};
std::string* OctoMapE2eTest::dir_ = nullptr;
testing::ServerProcess* OctoMapE2eTest::server_ = nullptr;
FleetClient* OctoMapE2eTest::client_ = nullptr;

TEST_F(OctoMapE2eTest, ExportedFileHoldsTheWallAndTheFreeSpaceInFrontOfIt) {
  const std::string bt = *dir_ + "/wall.bt";
  const auto r = RunCli({"--server", server_->address(), "export-octomap", "--map", kMap, "-o", bt, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["map_id"], kMap);
  EXPECT_GT(j["bytes"].get<uint64_t>(), 1000u);

  octomap::OcTree tree(1.0);
  std::ifstream in(bt, std::ios::binary);
  ASSERT_TRUE(tree.readBinary(in)) << bt;
  EXPECT_DOUBLE_EQ(tree.getResolution(), 0.2);
  const auto occupied = [&](double x, double y, double z) {
    const octomap::OcTreeNode* n = tree.search(x, y, z);
    return n != nullptr && tree.isNodeOccupied(n);
  };
  const auto free = [&](double x, double y, double z) {
    const octomap::OcTreeNode* n = tree.search(x, y, z);
    return n != nullptr && !tree.isNodeOccupied(n);
  };
  int wall_voxels = 0, wall_occupied = 0;
  for (double y = -4.9; y < 5.0; y += 0.2) {
    for (double z = 0.1; z < 3.0; z += 0.2) {
      ++wall_voxels;
      wall_occupied += occupied(kWallXm, y, z) ? 1 : 0;
    }
  }
  EXPECT_EQ(wall_occupied, wall_voxels);
  // Along the rays in front of the wall: free; behind it and beside it: never observed.
  // (The rays fan out from 1.8 m at x = 12.5..15.5 m: at x = 20 m they span z = 1.4..2.0 m.)
  for (const double x : {20.1, 30.1, 39.7}) EXPECT_TRUE(free(x, 0.1, 1.9)) << x;
  EXPECT_TRUE(free(20.1, 0.1, 1.5));
  EXPECT_TRUE(free(30.1, 0.1, 0.9));
  EXPECT_TRUE(free(39.7, 0.1, 0.3));
  EXPECT_TRUE(free(39.7, 0.1, 2.9));
  EXPECT_TRUE(free(30.1, 2.9, 1.5));
  EXPECT_EQ(tree.search(42.1, 0.1, 1.9), nullptr);
  EXPECT_EQ(tree.search(30.1, 12.1, 1.9), nullptr);
  // Nothing occupied off the wall: the four clouds from four positions agree on where it is.
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (tree.isNodeOccupied(*it)) {
      EXPECT_NEAR(it.getX(), kWallXm, 0.11) << it.getCoordinate();
    }
  }
}

TEST_F(OctoMapE2eTest, StatusCountsTheCloudsAndTheOctree) {
  const auto r = RunCli({"--server", server_->address(), "status", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto status = testing::ParseMessageJson<v1::GetStatusResponse>(nlohmann::json::parse(r.out));
  bool seen_vehicle = false, seen_map = false;
  for (const auto& v : status.vehicles()) {
    if (v.vehicle_id() != kCar) continue;
    seen_vehicle = true;
    EXPECT_EQ(v.point_clouds().clouds_waiting_for_alignment(), 1u);
    EXPECT_EQ(v.point_clouds().clouds_inserted(), 4u);
    EXPECT_EQ(v.point_clouds().points_inserted(), 4u * 101 * 31);
    EXPECT_EQ(v.point_clouds().points_out_of_bounds(), 0u);
    EXPECT_EQ(v.frontend().point_clouds(), 5u);  // the one held back counts as accepted
  }
  for (const auto& m : status.maps()) {
    if (m.map_id() == kMap) {
      seen_map = true;
      EXPECT_GT(m.octomap_nodes(), 3131u);
      EXPECT_GT(m.octomap_memory_bytes(), 0u);
    } else if (m.map_id() == "no-3d-map") {
      EXPECT_EQ(m.octomap_nodes(), 0u);
    }
  }
  EXPECT_TRUE(seen_vehicle);
  EXPECT_TRUE(seen_map);
}

TEST_F(OctoMapE2eTest, UnknownMapIsNotFoundAndAMapWithoutCloudsIsFailedPrecondition) {
  const auto unknown = client_->ExportOctoMap("nowhere");
  EXPECT_EQ(unknown.status().code(), StatusCode::kNotFound);
  EXPECT_NE(unknown.status().message().find("nowhere"), std::string::npos);
  const auto empty = client_->ExportOctoMap("no-3d-map");
  EXPECT_EQ(empty.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(empty.status().message().find("no 3D data yet (point clouds)"), std::string::npos)
      << empty.status().message();
  const std::string out = *dir_ + "/none.bt";
  EXPECT_EQ(RunCli({"--server", server_->address(), "export-octomap", "--map", "nowhere", "-o", out}).exit_code, 1);
  EXPECT_EQ(RunCli({"--server", server_->address(), "export-octomap", "--map", "no-3d-map", "-o", out}).exit_code, 1);
  EXPECT_FALSE(std::ifstream(out).good());  // nothing written on an error
  EXPECT_EQ(RunCli({"--server", server_->address(), "export-octomap", "--map", kMap}).exit_code, 2);  // -o required
}

}  // namespace
}  // namespace fleetslam
