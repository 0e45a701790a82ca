// The service's translation and refusals against a fake engine: status codes, what reaches the engine, and
// what does not. (tests/e2e_*.cc run the real server with the real engine.)
#include "server/fleetslam_service.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "api/translate.h"
#include "core/sensor/test_rigs.h"
#include "server/testing/mock_engine.h"

namespace fleetslam {
namespace {

using ::testing::_;
using ::testing::DoAll;
using ::testing::Eq;
using ::testing::Return;
using ::testing::SetArgPointee;
using ::testing::StrictMock;

class FleetSlamServiceTest : public ::testing::Test {
 protected:
  StrictMock<testing::MockEngine> engine_;
  FleetSlamService service_{&engine_, ServerOptions{}};
  grpc::ServerContext context_;
};

TEST_F(FleetSlamServiceTest, RegisterVehicleRefusesAMissingVehicleOrABadOriginWithoutAskingTheEngine) {
  v1::RegisterVehicleRequest request;
  v1::RegisterVehicleResponse response;
  grpc::Status s = service_.RegisterVehicle(&context_, &request, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message(), "vehicle: not set");

  *request.mutable_vehicle() = ToProto(fleetslam::testing::TestVehicle());
  request.mutable_map_origin()->set_latitude_deg(91.0);
  s = service_.RegisterVehicle(&context_, &request, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("map_origin: latitude_deg"), std::string::npos) << s.error_message();
}

TEST_F(FleetSlamServiceTest, RegisterVehicleForwardsAndMapsTheEnginesAnswer) {
  v1::RegisterVehicleRequest request;
  *request.mutable_vehicle() = ToProto(fleetslam::testing::TestVehicle());
  v1::RegisterVehicleResponse response;
  EXPECT_CALL(engine_, RegisterVehicle(_, Eq(std::nullopt))).WillOnce(Return(RegisterOutcome{false, 41}));
  ASSERT_TRUE(service_.RegisterVehicle(&context_, &request, &response).ok());
  EXPECT_FALSE(response.created());
  EXPECT_EQ(response.last_accepted_seq(), 41u);

  EXPECT_CALL(engine_, RegisterVehicle(_, _)).WillOnce(Return(AlreadyExists("vehicle \"car-1\" is already registered")));
  const grpc::Status s = service_.RegisterVehicle(&context_, &request, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::ALREADY_EXISTS);
  EXPECT_EQ(s.error_message(), "vehicle \"car-1\" is already registered");
}

TEST_F(FleetSlamServiceTest, GetPoseTranslatesThePoseItsSourceAndItsSeq) {
  StampedPose2d pose{123, Rigid2d({1.0, 2.0}, 0.5)};
  EXPECT_CALL(engine_, GetPose("car-1", _, _))
      .WillOnce(DoAll(SetArgPointee<1>(uint64_t{77}), SetArgPointee<2>(true), Return(pose)));
  v1::GetPoseRequest request;
  request.set_vehicle_id("car-1");
  v1::GetPoseResponse response;
  ASSERT_TRUE(service_.GetPose(&context_, &request, &response).ok());
  EXPECT_EQ(response.stamp_ns(), 123);
  EXPECT_EQ(response.last_processed_seq(), 77u);
  EXPECT_EQ(response.source(), v1::POSE_SOURCE_OPTIMIZED);
  EXPECT_DOUBLE_EQ(response.t_world_vehicle().x_m(), 1.0);

  EXPECT_CALL(engine_, GetPose("ghost", _, _)).WillOnce(Return(NotFound("vehicle \"ghost\" is not registered")));
  request.set_vehicle_id("ghost");
  EXPECT_EQ(service_.GetPose(&context_, &request, &response).error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST_F(FleetSlamServiceTest, GetMapChecksTheLayersArgumentsBeforeTheEngine) {
  v1::GetMapRequest request;
  v1::GetMapResponse response;
  request.set_layer(v1::MAP_LAYER_LIVE);
  EXPECT_EQ(service_.GetMap(&context_, &request, &response).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  request.set_vehicle_id("car-1");
  request.mutable_region()->set_max_x_m(1.0);
  EXPECT_EQ(service_.GetMap(&context_, &request, &response).error_code(), grpc::StatusCode::INVALID_ARGUMENT);

  // The global layer of an unnamed map is the default map's.
  v1::GetMapRequest global;
  GridRaster raster;
  raster.resolution_m = 0.5;
  raster.width = raster.height = 1;
  raster.cells = {100};
  EXPECT_CALL(engine_, GetMap("default", Eq(std::nullopt), 0.0)).WillOnce(Return(raster));
  ASSERT_TRUE(service_.GetMap(&context_, &global, &response).ok());
  EXPECT_EQ(response.grid().width(), 1u);
}

TEST_F(FleetSlamServiceTest, GetRoadBoundariesNeedsExactlyOneOfVehicleAndMap) {
  v1::GetRoadBoundariesRequest request;
  v1::GetRoadBoundariesResponse response;
  grpc::Status s = service_.GetRoadBoundaries(&context_, &request, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("neither is set"), std::string::npos);
  request.set_vehicle_id("car-1");
  request.set_map_id("default");
  s = service_.GetRoadBoundaries(&context_, &request, &response);
  EXPECT_NE(s.error_message().find("both are set"), std::string::npos);
}

TEST_F(FleetSlamServiceTest, GetMergedViewAsksTheEngineForTheEgoAndRadiusAndTranslatesTheView) {
  MergedView view;
  view.ego_vehicle_id = "car-1";
  view.map_id = "default";
  view.stamp_ns = 77;
  view.radius_m = 30.0;
  view.grid.resolution_m = 0.2;
  view.grid.origin_x_m = view.grid.origin_y_m = -0.2;
  view.grid.width = view.grid.height = 2;
  view.grid.cells = {0, 100, kUnknownCell, 50};
  MergedObject hidden;
  hidden.source_vehicle_id = "car-2";
  hidden.object_id = 4;
  hidden.T_ego_object = Rigid2d({25.0, 0.5}, 0.0);
  view.objects = {hidden};
  CollisionWarning warning;
  warning.source_vehicle_id = "car-2";
  warning.object_id = 4;
  warning.time_to_collision_s = 1.5;
  warning.level = WarningLevel::kWarning;
  warning.occluded_from_ego = true;
  view.warnings = {warning};
  view.left_out = {{"car-3", LeftOutReason::kNotInMapFrame, "not in the map frame: in its own frame, not merged yet"}};
  EXPECT_CALL(engine_, GetMergedView("car-1", 30.0)).WillOnce(Return(view));
  v1::GetMergedViewRequest request;
  request.set_ego_vehicle_id("car-1");
  request.set_radius_m(30.0);
  v1::GetMergedViewResponse response;
  ASSERT_TRUE(service_.GetMergedView(&context_, &request, &response).ok());
  EXPECT_EQ(response.stamp_ns(), 77);
  EXPECT_EQ(response.grid().cells().size(), 4u);
  ASSERT_EQ(response.merged_objects_size(), 1);
  EXPECT_EQ(response.merged_objects(0).source_vehicle_id(), "car-2");
  EXPECT_DOUBLE_EQ(response.merged_objects(0).t_ego_object().x_m(), 25.0);
  ASSERT_EQ(response.warnings_size(), 1);
  EXPECT_EQ(response.warnings(0).level(), v1::WARNING_LEVEL_WARNING);
  EXPECT_DOUBLE_EQ(response.warnings(0).time_to_collision_s(), 1.5);
  EXPECT_TRUE(response.warnings(0).occluded_from_ego());
  ASSERT_EQ(response.left_out_size(), 1);
  EXPECT_EQ(response.left_out(0).reason(), v1::LEFT_OUT_REASON_NOT_IN_MAP_FRAME);
}

TEST_F(FleetSlamServiceTest, GetMergedViewNeedsAnEgoAndKeepsTheEnginesErrors) {
  v1::GetMergedViewRequest request;
  v1::GetMergedViewResponse response;
  grpc::Status s = service_.GetMergedView(&context_, &request, &response);  // the strict mock: no engine call
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message(), "ego_vehicle_id: required");
  request.set_ego_vehicle_id("car-1");
  request.set_radius_m(-1.0);
  EXPECT_CALL(engine_, GetMergedView("car-1", -1.0)).WillOnce(Return(InvalidArgument("radius_m: must be > 0, got -1")));
  s = service_.GetMergedView(&context_, &request, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message(), "radius_m: must be > 0, got -1");
  request.set_radius_m(50.0);
  EXPECT_CALL(engine_, GetMergedView("car-1", 50.0))
      .WillOnce(Return(FailedPrecondition("vehicle \"car-1\" has no pose yet (nothing processed)")));
  s = service_.GetMergedView(&context_, &request, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(s.error_message().find("no pose yet"), std::string::npos);
}

// A view larger than the server's message limit is refused with what to do about it.
TEST(FleetSlamServiceLimitTest, AMergedViewAboveTheMessageLimitIsResourceExhausted) {
  StrictMock<testing::MockEngine> engine;
  ServerOptions options;
  options.max_message_bytes = 4096;
  FleetSlamService service{&engine, options};
  MergedView view;
  view.grid.resolution_m = 0.2;
  view.grid.width = view.grid.height = 100;
  view.grid.cells.assign(100 * 100, kUnknownCell);
  EXPECT_CALL(engine, GetMergedView("car-1", 10.0)).WillOnce(Return(view));
  v1::GetMergedViewRequest request;
  request.set_ego_vehicle_id("car-1");
  request.set_radius_m(10.0);
  v1::GetMergedViewResponse response;
  grpc::ServerContext context;
  const grpc::Status s = service.GetMergedView(&context, &request, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(s.error_message().find("ask for a smaller radius"), std::string::npos) << s.error_message();
}

TEST_F(FleetSlamServiceTest, EngineErrorsKeepTheirCodeAndMessage) {
  EXPECT_CALL(engine_, RunFinalOptimization("default", _))
      .WillOnce(Return(FailedPrecondition("the pose graph is disabled (engine.pose_graph.enabled)")));
  v1::RunFinalOptimizationRequest request;
  v1::RunFinalOptimizationResponse response;
  const grpc::Status s = service_.RunFinalOptimization(&context_, &request, &response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(s.error_message(), "the pose graph is disabled (engine.pose_graph.enabled)");
}

TEST_F(FleetSlamServiceTest, StatusReportsEveryVehicleAndMapTheEngineKnows) {
  VehicleStatusInfo vehicle;
  vehicle.vehicle = fleetslam::testing::TestVehicle();
  vehicle.counters.messages_accepted = 5;
  vehicle.pose_graph = TrajectoryGraphCounters{};
  vehicle.pose_graph->nodes = 9;
  vehicle.pose_graph->loop_closures_added = 2;
  MapStatusInfo map;
  map.map_id = "default";
  map.tiles = 3;
  EXPECT_CALL(engine_, worker_threads()).WillOnce(Return(2));
  EXPECT_CALL(engine_, GetVehicleStatus()).WillOnce(Return(std::vector<VehicleStatusInfo>{vehicle}));
  EXPECT_CALL(engine_, GetMapStatus()).WillOnce(Return(std::vector<MapStatusInfo>{map}));
  v1::GetStatusRequest request;
  v1::GetStatusResponse response;
  ASSERT_TRUE(service_.GetStatus(&context_, &request, &response).ok());
  EXPECT_TRUE(response.serving());
  EXPECT_EQ(response.worker_threads(), 2u);
  ASSERT_EQ(response.vehicles_size(), 1);
  EXPECT_EQ(response.vehicles(0).vehicle_id(), "car-1");
  EXPECT_EQ(response.vehicles(0).messages_accepted(), 5u);
  EXPECT_EQ(response.vehicles(0).pose_graph().nodes(), 9u);
  EXPECT_EQ(response.vehicles(0).pose_graph().loop_closures_added(), 2u);
  ASSERT_EQ(response.maps_size(), 1);
  EXPECT_EQ(response.maps(0).tiles(), 3u);
}

}  // namespace
}  // namespace fleetslam
