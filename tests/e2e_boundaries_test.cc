// GetRoadBoundaries, GetMap with MAP_LAYER_LIVE and the boundary counters of GetStatus against the real server:
// the documented error codes, then real answers after a short simulated highway drive (guardrails on both
// sides), through the raw API and through `fleetslam boundaries`.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "api/translate.h"
#include "client/fleet_client.h"
#include "client/log_file.h"
#include "tests/server_process.h"
#include "tools/sim/default_rig.h"

namespace fleetslam {
namespace {

using testing::RunCli;

constexpr const char* kCar = "highway-car-1";

class BoundariesE2eTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(testing::MakeTempDir());
    const std::string log = *dir_ + "/highway.log";
    const auto sim = RunCli({"sim", "--scenario", "highway:only=1", "--seed", "1", "--duration", "20", "-o", log});
    ASSERT_EQ(sim.exit_code, 0) << sim.out;
    auto reader = LogReader::Open(log);
    ASSERT_TRUE(reader.ok());
    origin_ = new GeodeticOrigin(FromProto((*reader)->header().geodetic_origin()));
    server_ = new testing::ServerProcess();
    ASSERT_TRUE(server_->ready()) << "fleetslam-server did not start";
    auto c = FleetClient::Connect(server_->address(), std::chrono::seconds(5));
    ASSERT_TRUE(c.ok());
    client_ = c->release();
    // A vehicle that never sends data: FAILED_PRECONDITION for its boundaries and live grid, whatever order
    // the tests run in.
    v1::RegisterVehicleRequest idle;
    *idle.mutable_vehicle() = ToProto(sim::DefaultCarRig("idle-car"));
    idle.mutable_vehicle()->set_map_id("idle-map");
    ASSERT_TRUE(client_->RegisterVehicle(idle).ok());
    const auto replay = RunCli({"--server", server_->address(), "replay", log, "--no-progress", "--json"});
    ASSERT_EQ(replay.exit_code, 0) << replay.out;
  }
  static void TearDownTestSuite() {
    delete client_;
    delete server_;
    delete origin_;
    delete dir_;
  }

  static StatusOr<v1::GetRoadBoundariesResponse> Boundaries(const std::string& vehicle, const std::string& map) {
    v1::GetRoadBoundariesRequest r;
    r.set_vehicle_id(vehicle);
    r.set_map_id(map);
    return client_->GetRoadBoundaries(r);
  }
  static StatusOr<v1::GetMapResponse> LiveMap(const std::string& vehicle) {
    v1::GetMapRequest r;
    r.set_layer(v1::MAP_LAYER_LIVE);
    r.set_vehicle_id(vehicle);
    return client_->GetMap(r);
  }

  static std::string* dir_;
  static GeodeticOrigin* origin_;
  static testing::ServerProcess* server_;
  static FleetClient* client_;
};
std::string* BoundariesE2eTest::dir_ = nullptr;
GeodeticOrigin* BoundariesE2eTest::origin_ = nullptr;
testing::ServerProcess* BoundariesE2eTest::server_ = nullptr;
FleetClient* BoundariesE2eTest::client_ = nullptr;

TEST_F(BoundariesE2eTest, BadRequestsAreInvalidArgumentNamingTheFields) {
  auto r = Boundaries("", "");
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("vehicle_id, map_id"), std::string::npos) << r.status().message();
  r = Boundaries(kCar, kDefaultMapId);
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("both"), std::string::npos) << r.status().message();
  v1::GetRoadBoundariesRequest with_region;
  with_region.set_vehicle_id(kCar);
  with_region.mutable_region()->set_max_x_m(10.0);
  EXPECT_NE(client_->GetRoadBoundaries(with_region).status().message().find("region"), std::string::npos);
  v1::GetRoadBoundariesRequest bad_region;
  bad_region.set_map_id(kDefaultMapId);
  bad_region.mutable_region()->set_min_x_m(10.0);
  bad_region.mutable_region()->set_max_x_m(0.0);
  const auto b = client_->GetRoadBoundaries(bad_region);
  EXPECT_EQ(b.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(b.status().message().find("region"), std::string::npos);

  v1::GetMapRequest live;
  live.set_layer(v1::MAP_LAYER_LIVE);
  const auto m = client_->GetMap(live);
  EXPECT_EQ(m.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(m.status().message().find("vehicle_id"), std::string::npos) << m.status().message();
  live.set_vehicle_id(kCar);
  live.set_resolution_m(1.0);
  EXPECT_NE(client_->GetMap(live).status().message().find("resolution_m"), std::string::npos);
}

TEST_F(BoundariesE2eTest, UnknownVehicleOrMapIsNotFound) {
  auto r = Boundaries("ghost", "");
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_NE(r.status().message().find("ghost"), std::string::npos);
  EXPECT_EQ(Boundaries("", "nowhere").status().code(), StatusCode::kNotFound);
  EXPECT_EQ(LiveMap("ghost").status().code(), StatusCode::kNotFound);
}

TEST_F(BoundariesE2eTest, BeforeAnyDataTheVehicleIsFailedPreconditionAndItsMapHasNoLines) {
  EXPECT_EQ(Boundaries("idle-car", "").status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(LiveMap("idle-car").status().code(), StatusCode::kFailedPrecondition);
  const auto map = Boundaries("", "idle-map");
  ASSERT_TRUE(map.ok()) << map.status().ToString();
  EXPECT_EQ(map->boundaries_size(), 0);
}

TEST_F(BoundariesE2eTest, AfterTheDriveTheVehicleHasBoundariesOnBothSides) {
  const auto r = Boundaries(kCar, "");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_GT(r->stamp_ns(), 0);
  bool left = false, right = false;
  for (const auto& b : r->boundaries()) {
    left |= b.side() == v1::BOUNDARY_SIDE_LEFT;
    right |= b.side() == v1::BOUNDARY_SIDE_RIGHT;
    ASSERT_GE(b.points_size(), 2);
    EXPECT_EQ(b.segment_confidence_size(), b.points_size() - 1);
    for (double c : b.segment_confidence()) EXPECT_TRUE(c >= 0.0 && c <= 1.0) << c;
    EXPECT_NEAR(b.mass_boundary() + b.mass_not_boundary() + b.mass_unknown(), 1.0, 1e-9);
    // Guardrails of a dual carriageway: within a few lanes of the car.
    EXPECT_LT(b.lateral_distance_m(), 20.0);
    // The vertices run along the road (roughly the car's heading, either way).
    const double dyaw = b.points(0).yaw_rad() - r->t_world_vehicle().yaw_rad();
    EXPECT_GT(std::abs(std::cos(dyaw)), 0.9) << dyaw;
  }
  EXPECT_TRUE(left && right) << r->DebugString();
}

TEST_F(BoundariesE2eTest, TheMapHasFusedLinesSeenByTheVehicle) {
  const auto all = Boundaries("", kDefaultMapId);
  ASSERT_TRUE(all.ok()) << all.status().ToString();
  ASSERT_GT(all->boundaries_size(), 0);
  for (const auto& b : all->boundaries()) {
    EXPECT_EQ(b.side(), v1::BOUNDARY_SIDE_UNSPECIFIED);
    EXPECT_EQ(b.vertex_observations_size(), b.points_size());
    EXPECT_EQ(b.segment_confidence_size(), b.points_size() - 1);
    ASSERT_EQ(b.vehicle_ids_size(), 1);
    EXPECT_EQ(b.vehicle_ids(0), kCar);
  }
  // A region far from the road holds none; one around the first line's first vertex holds it.
  v1::GetRoadBoundariesRequest far;
  far.set_map_id(kDefaultMapId);
  far.mutable_region()->set_min_x_m(1e5);
  far.mutable_region()->set_min_y_m(1e5);
  far.mutable_region()->set_max_x_m(1e5 + 10);
  far.mutable_region()->set_max_y_m(1e5 + 10);
  EXPECT_EQ(client_->GetRoadBoundaries(far)->boundaries_size(), 0);
  const auto& p = all->boundaries(0).points(0);
  v1::GetRoadBoundariesRequest near = far;
  *near.mutable_region() = ToProto(WorldRegion{p.x_m() - 1, p.y_m() - 1, p.x_m() + 1, p.y_m() + 1});
  const auto n = client_->GetRoadBoundaries(near);
  ASSERT_TRUE(n.ok());
  EXPECT_GE(n->boundaries_size(), 1);
}

TEST_F(BoundariesE2eTest, LiveLayerAndStatusCounters) {
  const auto live = LiveMap(kCar);
  ASSERT_TRUE(live.ok()) << live.status().ToString();
  const auto& g = live->grid();
  EXPECT_DOUBLE_EQ(g.resolution_m(), 0.2);  // engine.live_grid defaults: 100 m at 0.2 m
  EXPECT_EQ(g.width(), 500u);
  EXPECT_EQ(g.height(), 500u);
  ASSERT_EQ(g.cells().size(), static_cast<std::size_t>(g.width()) * g.height());
  std::size_t occupied = 0;
  for (unsigned char c : g.cells()) occupied += (c != 255 && c > 65) ? 1 : 0;
  EXPECT_GT(occupied, 50u) << "guardrails beside the car";
  const auto status = client_->GetStatus();
  ASSERT_TRUE(status.ok());
  bool seen = false;
  for (const auto& v : status->vehicles()) {
    if (v.vehicle_id() != kCar) continue;
    seen = true;
    EXPECT_GT(v.boundaries().frames(), 10u);
    EXPECT_GT(v.boundaries().segments_accepted(), 0u);
    EXPECT_GE(v.boundaries().tracks_started(), 2u);
  }
  EXPECT_TRUE(seen);
}

TEST_F(BoundariesE2eTest, CliPrintsATableJsonAndGeoJsonNearTheMapOrigin) {
  const auto table = RunCli({"--server", server_->address(), "boundaries", kCar});
  ASSERT_EQ(table.exit_code, 0) << table.out;
  EXPECT_NE(table.out.find("road boundaries"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("left"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("lateral_m"), std::string::npos) << table.out;

  const auto json = RunCli({"--server", server_->address(), "boundaries", "--map", kDefaultMapId, "--format", "json"});
  ASSERT_EQ(json.exit_code, 0) << json.out;
  const auto j = nlohmann::json::parse(json.out);
  EXPECT_EQ(j["map_id"], kDefaultMapId);
  EXPECT_GT(j["boundaries"].size(), 0u);

  const std::string file = *dir_ + "/b.geojson";
  ASSERT_EQ(RunCli({"--server", server_->address(), "boundaries", kCar, "--format", "geojson", "-o", file}).exit_code, 0);
  std::ifstream in(file);
  const auto geo = nlohmann::json::parse(in);
  EXPECT_EQ(geo["type"], "FeatureCollection");
  ASSERT_GT(geo["features"].size(), 0u);
  for (const auto& f : geo["features"]) {
    EXPECT_EQ(f["geometry"]["type"], "LineString");
    for (const auto& c : f["geometry"]["coordinates"]) {
      // Within ~1 km of the map's origin (the drive is ~600 m).
      EXPECT_NEAR(c[0].get<double>(), origin_->longitude_deg, 0.015);
      EXPECT_NEAR(c[1].get<double>(), origin_->latitude_deg, 0.01);
    }
  }
  // Usage errors exit 2 (neither a vehicle nor a map; a region without --map); a server error exits 1.
  EXPECT_EQ(RunCli({"--server", server_->address(), "boundaries"}).exit_code, 2);
  EXPECT_EQ(RunCli({"--server", server_->address(), "boundaries", kCar, "--region", "0,0,1,1"}).exit_code, 2);
  EXPECT_EQ(RunCli({"--server", server_->address(), "boundaries", "--map", "nowhere"}).exit_code, 1);
}

}  // namespace
}  // namespace fleetslam
