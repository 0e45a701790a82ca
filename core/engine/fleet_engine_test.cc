#include "core/engine/fleet_engine.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "core/common/time.h"
#include "core/sensor/test_rigs.h"

namespace fleetslam {
namespace {

using namespace std::chrono_literals;
using Kind = AcceptOutcome::Kind;

SensorMessage Msg(uint64_t seq, double t_s, SensorPayload payload) {
  return SensorMessage{seq, SecondsToNanos(t_s), std::move(payload)};
}

RadarScan OneDetection(double range_m) {
  RadarDetection d;
  d.range_m = range_m;
  return RadarScan{"front", {d}};
}

class FleetEngineTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(engine_.RegisterVehicle(testing::TestVehicle(), std::nullopt).ok()); }
  FleetEngine engine_{EngineOptions{}};
};

TEST_F(FleetEngineTest, RegistrationIsIdempotentAndConflictsAreAlreadyExists) {
  const auto again = engine_.RegisterVehicle(testing::TestVehicle(), std::nullopt);
  ASSERT_TRUE(again.ok());
  EXPECT_FALSE(again->created);
  auto changed = testing::TestVehicle();
  changed.rig.radars[0].max_range_m = 100.0;
  EXPECT_EQ(engine_.RegisterVehicle(changed, std::nullopt).status().code(), StatusCode::kAlreadyExists);
  auto localization = testing::TestVehicle("car-2");
  localization.mode = SessionMode::kLocalization;
  EXPECT_EQ(engine_.RegisterVehicle(localization, std::nullopt).status().code(), StatusCode::kUnimplemented);
}

TEST_F(FleetEngineTest, AcceptsProcessesAndAnswersQueries) {
  EXPECT_EQ(engine_.GetPose("car-1", nullptr).status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(engine_.Accept("car-1", Msg(1, 1.0, WheelSpeed{5.0})).kind, Kind::kAccepted);
  EXPECT_EQ(engine_.Accept("car-1", Msg(2, 1.5, WheelSpeed{5.0})).kind, Kind::kAccepted);
  EXPECT_EQ(engine_.Accept("car-1", Msg(3, 2.0, WheelSpeed{5.0})).kind, Kind::kAccepted);
  EXPECT_EQ(engine_.Accept("car-1", Msg(4, 2.0, OneDetection(10.0))).kind, Kind::kAccepted);
  const auto counters = engine_.WaitProcessed("car-1", 5s);
  ASSERT_TRUE(counters.ok());
  EXPECT_EQ(counters->last_processed_seq, 4u);
  uint64_t seq = 0;
  const auto pose = engine_.GetPose("car-1", &seq);
  ASSERT_TRUE(pose.ok());
  EXPECT_NEAR(pose->T_world_vehicle.x_m(), 5.0, 0.05);  // the EKF's fused wheel speed, from the first message
  EXPECT_EQ(seq, 4u);
  // The scan's radar cycle is still open; finishing the trajectory processes it.
  EXPECT_TRUE(engine_.GetTrajectory("car-1")->empty());
  ASSERT_TRUE(engine_.FinishTrajectory("car-1", 5s).ok());
  const auto map = engine_.GetMap("default", std::nullopt, 0.0);
  ASSERT_TRUE(map.ok()) << map.status().ToString();
  EXPECT_GT(map->width, 0u);
  EXPECT_EQ(engine_.GetTrajectory("car-1")->size(), 1u);
  EXPECT_EQ(engine_.GetMap("elsewhere", std::nullopt, 0.0).status().code(), StatusCode::kNotFound);
}

TEST_F(FleetEngineTest, DuplicatesRejectionsAndTimeOrder) {
  EXPECT_EQ(engine_.Accept("car-1", Msg(5, 1.0, WheelSpeed{1.0})).kind, Kind::kAccepted);
  EXPECT_EQ(engine_.Accept("car-1", Msg(5, 1.0, WheelSpeed{1.0})).kind, Kind::kDuplicate);
  EXPECT_EQ(engine_.Accept("car-1", Msg(3, 1.0, WheelSpeed{1.0})).kind, Kind::kDuplicate);
  const auto backwards = engine_.Accept("car-1", Msg(6, 0.5, WheelSpeed{1.0}));
  EXPECT_EQ(backwards.kind, Kind::kRejected);
  EXPECT_NE(backwards.status.message().find("time went backwards"), std::string::npos);
  const auto bad = engine_.Accept("car-1", Msg(7, 2.0, OneDetection(-1.0)));
  EXPECT_EQ(bad.kind, Kind::kRejected);
  EXPECT_NE(bad.status.message().find("seq 7: radar_scan.detections[0].range_m"), std::string::npos);
  // Other sensors have their own clocks: an IMU message older than the wheel speed is fine.
  EXPECT_EQ(engine_.Accept("car-1", Msg(8, 0.9, Imu{})).kind, Kind::kAccepted);
  const auto counters = engine_.WaitProcessed("car-1", 5s);
  EXPECT_EQ(counters->messages_accepted, 2u);
  EXPECT_EQ(counters->messages_rejected, 2u);
  EXPECT_EQ(counters->last_accepted_seq, 8u);
}

TEST_F(FleetEngineTest, StreamsAreExclusiveAndFinishedTrajectoriesClosed) {
  ASSERT_TRUE(engine_.OpenStream("car-1").ok());
  EXPECT_EQ(engine_.OpenStream("car-1").status().code(), StatusCode::kAlreadyExists);
  engine_.CloseStream("car-1");
  EXPECT_TRUE(engine_.OpenStream("car-1").ok());
  EXPECT_EQ(engine_.OpenStream("nobody").status().code(), StatusCode::kNotFound);
  ASSERT_TRUE(engine_.FinishTrajectory("car-1", 5s).ok());
  EXPECT_EQ(engine_.Accept("car-1", Msg(1, 1.0, WheelSpeed{1.0})).kind, Kind::kStreamError);
}

TEST(FleetEngineQueueTest, FullQueueTimesOutWithResourceExhaustedAndLosesNothingAccepted) {
  EngineOptions options;
  options.worker_threads = 1;
  options.queue_capacity_per_vehicle = 4;
  options.enqueue_timeout_ms = 0;
  FleetEngine engine(options);
  ASSERT_TRUE(engine.RegisterVehicle(testing::TestVehicle(), std::nullopt).ok());
  uint64_t accepted = 0;
  bool exhausted = false;
  for (uint64_t seq = 1; seq <= 2000 && !exhausted; ++seq) {
    const auto r = engine.Accept("car-1", Msg(seq, 1.0 + static_cast<double>(seq) * 1e-3, OneDetection(50.0)));
    if (r.kind == Kind::kAccepted) ++accepted;
    if (r.kind == Kind::kStreamError) {
      EXPECT_EQ(r.status.code(), StatusCode::kResourceExhausted);
      exhausted = true;
    }
  }
  EXPECT_TRUE(exhausted) << "a 4-message queue with no wait should overflow";
  const auto counters = engine.WaitProcessed("car-1", 10s);
  ASSERT_TRUE(counters.ok());
  EXPECT_EQ(counters->messages_processed, accepted);
}

TEST(FleetEngineConcurrencyTest, VehiclesIngestInParallelWhileQueriesRun) {
  EngineOptions options;
  options.worker_threads = 2;
  FleetEngine engine(options);
  const int kVehicles = 4, kMessages = 300;
  for (int v = 0; v < kVehicles; ++v) {
    ASSERT_TRUE(engine.RegisterVehicle(testing::TestVehicle("car-" + std::to_string(v)), std::nullopt).ok());
  }
  std::atomic<bool> done{false};
  std::thread reader([&] {
    while (!done) {
      (void)engine.GetMap("default", std::nullopt, 1.0);
      (void)engine.GetVehicleStatus();
    }
  });
  std::vector<std::thread> writers;
  for (int v = 0; v < kVehicles; ++v) {
    writers.emplace_back([&, v] {
      const std::string id = "car-" + std::to_string(v);
      for (int i = 1; i <= kMessages; ++i) {
        SensorPayload p = (i % 2) ? SensorPayload(WheelSpeed{2.0}) : SensorPayload(OneDetection(30.0));
        ASSERT_EQ(engine.Accept(id, Msg(static_cast<uint64_t>(i), i * 0.01, p)).kind, Kind::kAccepted);
      }
    });
  }
  for (auto& w : writers) w.join();
  for (int v = 0; v < kVehicles; ++v) {
    const auto c = engine.WaitProcessed("car-" + std::to_string(v), 10s);
    ASSERT_TRUE(c.ok());
    EXPECT_EQ(c->messages_processed, static_cast<uint64_t>(kMessages));
  }
  done = true;
  reader.join();
}

}  // namespace
}  // namespace fleetslam
