// The access guard against real ServerContexts (metadata set through gRPC's test spouse) and the service with a
// strict fake engine: a refused call never reaches the engine, and each refusal is counted.
#include "server/access_guard.h"

#include <gmock/gmock.h>
#include <grpcpp/test/server_context_test_spouse.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "server/fleetslam_service.h"
#include "server/testing/mock_engine.h"

namespace fleetslam {
namespace {

using ::testing::Return;
using ::testing::StrictMock;

class AccessGuardTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/fleetslam_guard_XXXXXX";
    dir_ = mkdtemp(tmpl);
    path_ = dir_ + "/tokens.yaml";
    TokenStore store;
    car_token_ = *store.Add("car-a", Role::kVehicle, {"car-a"}, "");
    viewer_token_ = *store.Add("city-viewer", Role::kViewer, {"city"}, "");
    operator_token_ = *store.Add("ops", Role::kOperator, {}, "");
    ASSERT_TRUE(store.Save(path_).ok());
    AccessGuard::Options options;
    options.tokens_file = path_;
    auto guard = AccessGuard::Create(options);
    ASSERT_TRUE(guard.ok()) << guard.status().ToString();
    guard_ = std::move(*guard);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // A fresh server context carrying `authorization: <value>` (none when empty); the spouse owns the metadata.
  struct Call {
    grpc::ServerContext context;
    grpc::testing::ServerContextTestSpouse spouse{&context};
  };
  static std::unique_ptr<Call> Context(const std::string& authorization) {
    auto call = std::make_unique<Call>();
    if (!authorization.empty()) call->spouse.AddClientMetadata("authorization", authorization);
    return call;
  }

  std::string dir_, path_, car_token_, viewer_token_, operator_token_;
  std::unique_ptr<AccessGuard> guard_;
};

TEST_F(AccessGuardTest, ATokenNamesItsPrincipalAndAMissingOrWrongOneIsUnauthenticated) {
  const auto car = guard_->Authenticate(Context("Bearer " + car_token_)->context);
  ASSERT_TRUE(car.ok()) << car.status().ToString();
  EXPECT_EQ(car->name, "car-a");
  EXPECT_EQ(car->role, Role::kVehicle);
  EXPECT_EQ(guard_->Authenticate(Context("bearer " + operator_token_)->context)->name,
            "ops");  // the scheme is case-blind

  const auto none = guard_->Authenticate(Context("")->context);
  EXPECT_EQ(none.status().code(), StatusCode::kUnauthenticated);
  EXPECT_NE(none.status().message().find("no credential"), std::string::npos) << none.status().message();
  const auto wrong = guard_->Authenticate(Context("Bearer fst_0000")->context);
  EXPECT_EQ(wrong.status().code(), StatusCode::kUnauthenticated);
  EXPECT_NE(wrong.status().message().find("not in the server's tokens file"), std::string::npos);
  const auto basic = guard_->Authenticate(Context("Basic " + car_token_)->context);
  EXPECT_NE(basic.status().message().find("expected \"Bearer <token>\""), std::string::npos)
      << basic.status().message();
  EXPECT_EQ(guard_->ToStatusProto().unauthenticated(), 3u);
  EXPECT_EQ(guard_->ToStatusProto().principals(), 3u);
}

TEST_F(AccessGuardTest, WithoutATokensFileEveryCallerIsTheOperator) {
  auto open = AccessGuard::Create(AccessGuard::Options{});
  ASSERT_TRUE(open.ok());
  const auto p = (*open)->Authenticate(Context("")->context);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->role, Role::kOperator);
  EXPECT_EQ(p->authenticated_by, "insecure");
}

TEST_F(AccessGuardTest, ReloadTakesANewFileAndKeepsTheOldOneWhenTheNewOneIsBad) {
  auto store = TokenStore::Load(path_);
  ASSERT_TRUE(store.ok());
  ASSERT_TRUE(store->Revoke("car-a").ok());
  const std::string late = *store->Add("late", Role::kOperator, {}, "");
  ASSERT_TRUE(store->Save(path_).ok());
  ASSERT_TRUE(guard_->Reload().ok());
  EXPECT_EQ(guard_->Authenticate(Context("Bearer " + car_token_)->context).status().code(),
            StatusCode::kUnauthenticated);
  EXPECT_EQ(guard_->Authenticate(Context("Bearer " + late)->context)->name, "late");

  std::ofstream(path_) << "tokens:\n  - name: x\n    role: admin\n";
  const Status bad = guard_->Reload();
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("the previous one stays in use"), std::string::npos) << bad.message();
  EXPECT_EQ(guard_->Authenticate(Context("Bearer " + late)->context)->name, "late");
  const v1::SecurityStatus s = guard_->ToStatusProto();
  EXPECT_EQ(s.token_reloads(), 1u);
  EXPECT_EQ(s.token_reload_failures(), 1u);
  EXPECT_NE(s.last_reload_error().find("tokens[0]"), std::string::npos) << s.last_reload_error();
}

TEST_F(AccessGuardTest, TheServiceRefusesBeforeAnythingReachesTheEngine) {
  StrictMock<testing::MockEngine> engine;  // any engine call not expected below fails the test
  FleetSlamService service(&engine, ServerOptions{}, nullptr, {}, guard_.get());

  v1::SaveStateRequest save;
  save.set_path("x.fsstate");
  v1::SaveStateResponse saved;
  grpc::Status s = service.SaveState(&Context("Bearer " + viewer_token_)->context, &save, &saved);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_NE(s.error_message().find("viewer \"city-viewer\" (role viewer, scope city) may not call SaveState"),
            std::string::npos)
      << s.error_message();

  v1::GetPoseRequest pose;
  pose.set_vehicle_id("car-b");
  v1::GetPoseResponse pose_response;
  s = service.GetPose(&Context("Bearer " + car_token_)->context, &pose, &pose_response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_NE(s.error_message().find("vehicle \"car-b\" is outside its scope"), std::string::npos) << s.error_message();
  s = service.GetPose(&Context("")->context, &pose, &pose_response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAUTHENTICATED);

  v1::FinishTrajectoryRequest finish;
  finish.set_vehicle_id("car-a");
  v1::FinishTrajectoryResponse finished;
  s = service.FinishTrajectory(&Context("Bearer " + car_token_)->context, &finish, &finished);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  v1::RunFinalOptimizationRequest optimize;
  v1::RunFinalOptimizationResponse optimized;
  s = service.RunFinalOptimization(&Context("Bearer " + viewer_token_)->context, &optimize, &optimized);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  v1::GetStatusRequest status_request;
  v1::GetStatusResponse status;
  s = service.GetStatus(&Context("Bearer " + viewer_token_)->context, &status_request, &status);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::PERMISSION_DENIED) << "GetStatus spans every map: scope * only";

  // A map-scoped viewer's vehicle query asks the engine only which map the vehicle is in.
  EXPECT_CALL(engine, ListVehicles("")).WillOnce(Return(std::vector<VehicleDescription>{}));
  s = service.GetPose(&Context("Bearer " + viewer_token_)->context, &pose, &pose_response);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::PERMISSION_DENIED);

  // Allowed calls do reach it; the status counts the refusals above.
  EXPECT_CALL(engine, GetPose("car-a", ::testing::_, ::testing::_)).WillOnce(Return(NotFound("vehicle \"car-a\"")));
  pose.set_vehicle_id("car-a");
  EXPECT_EQ(service.GetPose(&Context("Bearer " + car_token_)->context, &pose, &pose_response).error_code(),
            grpc::StatusCode::NOT_FOUND);
  EXPECT_CALL(engine, worker_threads()).WillOnce(Return(2));
  EXPECT_CALL(engine, GetVehicleStatus()).WillOnce(Return(std::vector<VehicleStatusInfo>{}));
  EXPECT_CALL(engine, GetMapStatus()).WillOnce(Return(std::vector<MapStatusInfo>{}));
  ASSERT_TRUE(service.GetStatus(&Context("Bearer " + operator_token_)->context, &status_request, &status).ok());
  EXPECT_EQ(status.security().unauthenticated(), 1u);
  EXPECT_EQ(status.security().permission_denied(), 6u);
  EXPECT_EQ(status.security().principals(), 3u);
  EXPECT_EQ(status.security().tokens_file(), path_);
}

}  // namespace
}  // namespace fleetslam
