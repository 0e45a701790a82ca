#include "core/engine/fleet_engine.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <atomic>
#include <sstream>
#include <thread>

#include "core/common/time.h"
#include "core/engine/engine_state.h"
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
  // Localisation needs a map with finished submaps to localise in; it never creates a map.
  auto localization = testing::TestVehicle("car-2");
  localization.mode = SessionMode::kLocalization;
  const auto no_submaps = engine_.RegisterVehicle(localization, std::nullopt);
  EXPECT_EQ(no_submaps.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(no_submaps.status().message().find("no finished submaps"), std::string::npos);
  localization.map_id = "nowhere";
  EXPECT_EQ(engine_.RegisterVehicle(localization, std::nullopt).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(engine_.ListVehicles("").size(), 1u);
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

TEST_F(FleetEngineTest, MergedViewErrorsSayWhatIsWrong) {
  const auto unknown = engine_.GetMergedView("nobody", 50.0);
  EXPECT_EQ(unknown.status().code(), StatusCode::kNotFound);
  EXPECT_NE(unknown.status().message().find("\"nobody\""), std::string::npos);
  EXPECT_EQ(engine_.GetMergedView("car-1", 0.0).status().code(), StatusCode::kInvalidArgument);
  const auto too_far = engine_.GetMergedView("car-1", 1000.0);
  EXPECT_EQ(too_far.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(too_far.status().message().find("engine.merged_view.max_radius_m"), std::string::npos);
  // Before its world alignment is decided the vehicle is nowhere in its map.
  const auto pending = engine_.GetMergedView("car-1", 50.0);
  EXPECT_EQ(pending.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(pending.status().message().find("not in its map's frame"), std::string::npos) << pending.status().message();
}

// One worker and a 4-message queue that is never waited for.
class FleetEngineQueueTest : public ::testing::Test {
 protected:
  static EngineOptions SmallQueue() {
    EngineOptions options;
    options.worker_threads = 1;
    options.queue_capacity_per_vehicle = 4;
    options.enqueue_timeout_ms = 0;
    return options;
  }
  void SetUp() override { ASSERT_TRUE(engine.RegisterVehicle(testing::TestVehicle(), std::nullopt).ok()); }
  FleetEngine engine{SmallQueue()};
};

TEST_F(FleetEngineQueueTest, FullQueueTimesOutWithResourceExhaustedAndLosesNothingAccepted) {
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

TEST_F(FleetEngineQueueTest, AnOfflineReaderWaitsForThePipelineInsteadOfFailing) {
  for (uint64_t seq = 1; seq <= 500; ++seq) {
    const auto r = engine.Accept("car-1", Msg(seq, 1.0 + static_cast<double>(seq) * 1e-3, OneDetection(50.0)),
                                 Backpressure::kWait);
    ASSERT_EQ(r.kind, Kind::kAccepted) << "seq " << seq << ": " << r.status.ToString();
  }
  const auto counters = engine.WaitProcessed("car-1", 30s);
  ASSERT_TRUE(counters.ok());
  EXPECT_EQ(counters->messages_processed, 500u);
}

// Listeners are called outside the engine's locks: one may query the engine, and remove itself.
class QueryingListener : public EngineListener {
 public:
  explicit QueryingListener(FleetEngine* engine) : engine_(engine) {}
  void OnPose(const PoseEvent& e) override {
    uint64_t seq = 0;
    if (engine_->GetPose(e.vehicle_id, &seq).ok() && !engine_->GetVehicleStatus().empty()) ++answered;
    if (answered == 3) engine_->RemoveListener(this);
  }
  void OnMap(const MapEvent&) override {}
  std::atomic<int> answered{0};

 private:
  FleetEngine* engine_;
};

TEST(FleetEngineListenerTest, AListenerMayQueryTheEngineAndRemoveItself) {
  FleetEngine engine{EngineOptions{}};
  ASSERT_TRUE(engine.RegisterVehicle(testing::TestVehicle(), std::nullopt).ok());
  QueryingListener listener(&engine);
  engine.AddListener(&listener);
  for (uint64_t seq = 1; seq <= 10; ++seq) {
    ASSERT_EQ(engine.Accept("car-1", Msg(seq, 1.0 + 0.1 * static_cast<double>(seq), WheelSpeed{3.0})).kind, Kind::kAccepted);
  }
  ASSERT_TRUE(engine.WaitProcessed("car-1", 10s).ok());
  EXPECT_EQ(listener.answered, 3) << "removed after its third event";
  uint64_t seq = 0;
  const auto pose = engine.GetPose("car-1", &seq);
  ASSERT_TRUE(pose.ok());
  EXPECT_EQ(seq, 10u) << "the pose and the seq it reflects are read together";
  EXPECT_EQ(pose->stamp_ns, SecondsToNanos(2.0));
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
  // Workers only record; the main thread asserts after every join (a fatal assertion that returned early here
  // would destroy a joinable thread: std::terminate, the whole binary lost instead of one failed test).
  std::vector<std::string> refused(kVehicles);  // per writer: its first message not accepted
  std::vector<std::thread> writers;
  for (int v = 0; v < kVehicles; ++v) {
    writers.emplace_back([&, v] {
      const std::string id = "car-" + std::to_string(v);
      for (int i = 1; i <= kMessages; ++i) {
        SensorPayload p = (i % 2) ? SensorPayload(WheelSpeed{2.0}) : SensorPayload(OneDetection(30.0));
        const AcceptOutcome outcome = engine.Accept(id, Msg(static_cast<uint64_t>(i), i * 0.01, p));
        if (outcome.kind != Kind::kAccepted) {
          refused[v] = id + " message " + std::to_string(i) + " (kind " +
                       std::to_string(static_cast<int>(outcome.kind)) + "): " + outcome.status.ToString();
          return;
        }
      }
    });
  }
  for (auto& w : writers) w.join();
  std::vector<StatusOr<SessionCounters>> processed;
  for (int v = 0; v < kVehicles; ++v) processed.push_back(engine.WaitProcessed("car-" + std::to_string(v), 10s));
  done = true;
  reader.join();
  for (int v = 0; v < kVehicles; ++v) {
    EXPECT_EQ(refused[v], "");
    ASSERT_TRUE(processed[v].ok()) << processed[v].status().ToString();
    EXPECT_EQ(processed[v]->messages_processed, static_cast<uint64_t>(kMessages));
  }
}

// A lidar on the roof looking left (yaw +90 deg, 2 m up, 1 m ahead of the rear axle) sees a wall 6.1 m away.
VehicleDescription LidarVehicle() {
  VehicleDescription v = testing::TestVehicle("lidar-car");
  v.map_id = "lidar-map";
  PointCloudMount lidar;
  lidar.sensor_id = "roof";
  lidar.T_vehicle_sensor.translation() = Eigen::Vector3d(1.0, 0.0, 2.0);
  lidar.T_vehicle_sensor.linear() = Eigen::AngleAxisd(kPi / 2.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  lidar.max_range_m = 50.0;
  v.rig.point_clouds.push_back(lidar);
  return v;
}

PointCloud WallCloud() {
  PointCloud c{"roof", {}, {}};
  for (int i = -10; i <= 10; ++i) {
    for (int j = -10; j <= 10; ++j) c.points_m.emplace_back(6.1f, 0.1f * static_cast<float>(i), 0.1f * static_cast<float>(j));
  }
  return c;
}

TEST(FleetEngineOctoMapTest, PointCloudsAreCastFromTheMountAtTheVehiclePoseAndExported) {
  EngineOptions options;
  options.trajectory.alignment.enabled = false;  // no GNSS: the odometry frame is the world frame at once
  FleetEngine engine(options);
  ASSERT_TRUE(engine.RegisterVehicle(LidarVehicle(), std::nullopt).ok());
  EXPECT_EQ(engine.ExportOctoMap("nowhere").status().code(), StatusCode::kNotFound);
  const auto empty = engine.ExportOctoMap("lidar-map");
  EXPECT_EQ(empty.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(empty.status().message().find("has no 3D data yet (point clouds)"), std::string::npos);

  // 5 m/s along x for 1 s: at t = 2 s the vehicle is at x = 5 m, the lidar at (6, 0, 2) looking along +y.
  ASSERT_EQ(engine.Accept("lidar-car", Msg(1, 1.0, WheelSpeed{5.0})).kind, Kind::kAccepted);
  ASSERT_EQ(engine.Accept("lidar-car", Msg(2, 1.5, WheelSpeed{5.0})).kind, Kind::kAccepted);
  ASSERT_EQ(engine.Accept("lidar-car", Msg(3, 2.0, WheelSpeed{5.0})).kind, Kind::kAccepted);
  ASSERT_EQ(engine.Accept("lidar-car", Msg(4, 2.0, WallCloud())).kind, Kind::kAccepted);
  ASSERT_TRUE(engine.WaitProcessed("lidar-car", 5s).ok());

  const auto bt = engine.ExportOctoMap("lidar-map");
  ASSERT_TRUE(bt.ok()) << bt.status().ToString();
  octomap::OcTree tree(1.0);
  std::istringstream in(*bt);
  ASSERT_TRUE(tree.readBinary(in));
  const auto occupied = [&](double x, double y, double z) {
    const octomap::OcTreeNode* n = tree.search(x, y, z);
    return n != nullptr && tree.isNodeOccupied(n);
  };
  const auto known = [&](double x, double y, double z) { return tree.search(x, y, z) != nullptr; };
  for (const double x : {5.3, 6.1, 6.9}) {
    for (const double z : {1.3, 2.1, 2.9}) EXPECT_TRUE(occupied(x, 6.1, z)) << x << " " << z;
  }
  EXPECT_TRUE(known(6.1, 3.1, 2.1));      // in front of the wall: free
  EXPECT_FALSE(occupied(6.1, 3.1, 2.1));
  EXPECT_FALSE(known(6.1, 8.1, 2.1));     // behind it
  EXPECT_FALSE(known(6.1, -6.1, 2.1));    // on the right: the mount's yaw is applied
  EXPECT_FALSE(known(12.1, 0.1, 2.1));    // ahead: likewise
  EXPECT_FALSE(known(6.1, 6.1, 0.1));     // on the ground: the mount's height is applied

  const auto status = engine.GetVehicleStatus();
  ASSERT_EQ(status.size(), 1u);
  EXPECT_EQ(status[0].point_cloud_map.clouds_inserted, 1u);
  EXPECT_EQ(status[0].point_cloud_map.points_inserted, 441u);
  EXPECT_EQ(status[0].point_cloud_map.clouds_waiting_for_alignment, 0u);
  const auto maps = engine.GetMapStatus();
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_GT(maps[0].octomap_nodes, 441u);
  EXPECT_GT(maps[0].octomap_memory_bytes, 0u);
}

TEST(FleetEngineOctoMapTest, CloudsWhileWaitingForTheWorldAlignmentAreCountedNotMapped) {
  FleetEngine engine{EngineOptions{}};  // alignment on: without fixes it waits max_first_fix_wait_s (10 s)
  ASSERT_TRUE(engine.RegisterVehicle(LidarVehicle(), std::nullopt).ok());
  ASSERT_EQ(engine.Accept("lidar-car", Msg(1, 1.0, WheelSpeed{0.0})).kind, Kind::kAccepted);
  ASSERT_EQ(engine.Accept("lidar-car", Msg(2, 2.0, WallCloud())).kind, Kind::kAccepted);
  ASSERT_TRUE(engine.WaitProcessed("lidar-car", 5s).ok());
  EXPECT_EQ(engine.ExportOctoMap("lidar-map").status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(engine.GetVehicleStatus()[0].point_cloud_map.clouds_waiting_for_alignment, 1u);
  // After 10 s without a fix the vehicle maps in its odometry frame.
  ASSERT_EQ(engine.Accept("lidar-car", Msg(3, 12.0, WheelSpeed{0.0})).kind, Kind::kAccepted);
  ASSERT_EQ(engine.Accept("lidar-car", Msg(4, 12.0, WallCloud())).kind, Kind::kAccepted);
  ASSERT_TRUE(engine.WaitProcessed("lidar-car", 5s).ok());
  EXPECT_TRUE(engine.ExportOctoMap("lidar-map").ok());
  EXPECT_EQ(engine.GetVehicleStatus()[0].point_cloud_map.clouds_inserted, 1u);
}

TEST(FleetEngineOctoMapTest, DisabledOctoMapIsFailedPreconditionNamingTheKey) {
  EngineOptions options;
  options.octomap_enabled = false;
  options.trajectory.alignment.enabled = false;
  FleetEngine engine(options);
  ASSERT_TRUE(engine.RegisterVehicle(LidarVehicle(), std::nullopt).ok());
  ASSERT_EQ(engine.Accept("lidar-car", Msg(1, 1.0, WallCloud())).kind, Kind::kAccepted);
  ASSERT_TRUE(engine.WaitProcessed("lidar-car", 5s).ok());
  const auto bt = engine.ExportOctoMap("lidar-map");
  EXPECT_EQ(bt.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(bt.status().message().find("engine.octomap.enabled"), std::string::npos);
  EXPECT_EQ(engine.GetVehicleStatus()[0].point_cloud_map.clouds_inserted, 0u);
  EXPECT_EQ(engine.GetMapStatus()[0].octomap_nodes, 0u);
}

}  // namespace
}  // namespace fleetslam

namespace fleetslam {
namespace {

// 4 s of car-1 at 5 m/s with one detection per 0.1 s radar cycle (enough cycles for local SLAM's scans and
// graph nodes), then FinishTrajectory.
void DriveAndFinish(FleetEngine* engine) {
  uint64_t seq = 0;
  for (int k = 0; k < 40; ++k) {
    const double t = 1.0 + 0.1 * k;
    ASSERT_EQ(engine->Accept("car-1", SensorMessage{++seq, SecondsToNanos(t), WheelSpeed{5.0}}).kind,
              AcceptOutcome::Kind::kAccepted);
    RadarDetection d;
    d.range_m = 10.0;
    ASSERT_EQ(engine->Accept("car-1", SensorMessage{++seq, SecondsToNanos(t), RadarScan{"front", {d}}}).kind,
              AcceptOutcome::Kind::kAccepted);
  }
  ASSERT_TRUE(engine->FinishTrajectory("car-1", std::chrono::seconds(5)).ok());
}

TEST(FleetEnginePoseGraphTest, DisabledGraphAnswersFailedPreconditionAndPosesStayTheEkfs) {
  EngineOptions options;
  options.pose_graph.enabled = false;
  FleetEngine engine(options);
  ASSERT_TRUE(engine.RegisterVehicle(testing::TestVehicle(), std::nullopt).ok());
  DriveAndFinish(&engine);  // with the graph off, local SLAM's nodes have no taker
  const Status final_solve = engine.RunFinalOptimization("default", std::chrono::seconds(5));
  EXPECT_EQ(final_solve.code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(final_solve.message().find("engine.pose_graph.enabled"), std::string::npos);
  EXPECT_EQ(engine.ExportPoseGraph("default").status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(engine.RunFinalOptimization("nowhere", std::chrono::seconds(1)).code(), StatusCode::kNotFound);
  bool optimized = true;
  const auto trajectory = engine.GetTrajectory("car-1", &optimized);
  ASSERT_TRUE(trajectory.ok());
  EXPECT_FALSE(optimized);
  EXPECT_FALSE(trajectory->empty());
  for (const auto& v : engine.GetVehicleStatus()) EXPECT_FALSE(v.pose_graph.has_value());
}

TEST(FleetEnginePoseGraphTest, EnabledGraphOptimisesAndExportsG2o) {
  FleetEngine engine{EngineOptions{}};
  ASSERT_TRUE(engine.RegisterVehicle(testing::TestVehicle(), std::nullopt).ok());
  DriveAndFinish(&engine);
  ASSERT_TRUE(engine.RunFinalOptimization("default", std::chrono::seconds(5)).ok());
  bool optimized = false;
  ASSERT_TRUE(engine.GetTrajectory("car-1", &optimized).ok());
  EXPECT_TRUE(optimized);
  const auto g2o = engine.ExportPoseGraph("default");
  ASSERT_TRUE(g2o.ok());
  EXPECT_NE(g2o->find("# vehicle car-1: trajectory nodes 0.."), std::string::npos);
  EXPECT_NE(g2o->find("VERTEX_SE2 "), std::string::npos);
  EXPECT_NE(g2o->find("EDGE_SE2 "), std::string::npos);
}

void ExpectSameMap(const FleetEngine& a, const FleetEngine& b) {
  const auto ma = a.GetMap("default", std::nullopt, 0.0);
  const auto mb = b.GetMap("default", std::nullopt, 0.0);
  ASSERT_TRUE(ma.ok() && mb.ok()) << mb.status().ToString();
  EXPECT_EQ(ma->width, mb->width);
  EXPECT_EQ(ma->height, mb->height);
  EXPECT_EQ(ma->origin_x_m, mb->origin_x_m);
  EXPECT_TRUE(ma->cells == mb->cells) << "the restored map differs";
}

TEST(FleetEngineStateTest, ARestoredMapAndTrajectoryAnswerAsBeforeAndTakeNoData) {
  FleetEngine a{EngineOptions{}};
  ASSERT_TRUE(a.RegisterVehicle(testing::TestVehicle(), std::nullopt).ok());
  DriveAndFinish(&a);
  ASSERT_TRUE(a.RunFinalOptimization("default", std::chrono::seconds(5)).ok());
  const EngineState state = a.CaptureState();
  ASSERT_EQ(state.vehicles.size(), 1u);
  EXPECT_FALSE(state.vehicles[0].submaps.empty());
  EXPECT_FALSE(state.maps[0].grid.has_value());  // reassembled from the submaps instead

  FleetEngine b{EngineOptions{}};
  ASSERT_TRUE(b.RestoreState(a.CaptureState()).ok());
  ExpectSameMap(a, b);
  bool optimized_a = false, optimized_b = false;
  const auto ta = a.GetTrajectory("car-1", &optimized_a);
  const auto tb = b.GetTrajectory("car-1", &optimized_b);
  ASSERT_TRUE(ta.ok() && tb.ok());
  EXPECT_TRUE(optimized_b);
  ASSERT_EQ(ta->size(), tb->size());
  for (std::size_t k = 0; k < ta->size(); ++k) {
    EXPECT_EQ((*ta)[k].stamp_ns, (*tb)[k].stamp_ns);
    EXPECT_EQ((*ta)[k].T_world_vehicle.translation(), (*tb)[k].T_world_vehicle.translation());
  }
  EXPECT_EQ(*a.ExportPoseGraph("default"), *b.ExportPoseGraph("default"));
  uint64_t seq = 0;
  ASSERT_TRUE(b.GetPose("car-1", &seq).ok());
  EXPECT_EQ(seq, 80u);
  const auto status = b.GetVehicleStatus();
  ASSERT_EQ(status.size(), 1u);
  EXPECT_TRUE(status[0].restored && status[0].finished);
  EXPECT_EQ(status[0].counters.last_accepted_seq, 80u);
  const auto before = a.GetVehicleStatus();
  EXPECT_EQ(status[0].scans_processed, before[0].scans_processed);
  EXPECT_GT(status[0].scans_processed, 0u);
  EXPECT_DOUBLE_EQ(status[0].distance_travelled_m, before[0].distance_travelled_m);
  // A restored trajectory is finished: new data goes in under a new vehicle id.
  EXPECT_EQ(b.OpenStream("car-1").status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(b.Accept("car-1", SensorMessage{81, SecondsToNanos(6.0), WheelSpeed{5.0}}).kind, Kind::kStreamError);
  // Loading the same state again changes nothing and says why.
  const Status again = b.RestoreState(a.CaptureState());
  EXPECT_EQ(again.code(), StatusCode::kAlreadyExists);
  EXPECT_NE(again.message().find("map \"default\" already exists"), std::string::npos);
  EXPECT_EQ(b.ListVehicles("").size(), 1u);
  // The restored map's finished submaps are there to localise in.
  auto localizing = testing::TestVehicle("car-1-again");
  localizing.mode = SessionMode::kLocalization;
  EXPECT_TRUE(b.RegisterVehicle(localizing, std::nullopt).ok());
}

TEST(FleetEngineStateTest, CaptureMapStateHoldsOnlyThatMapAndItsVehicles) {
  FleetEngine a{EngineOptions{}};
  ASSERT_TRUE(a.RegisterVehicle(testing::TestVehicle(), std::nullopt).ok());
  auto other = testing::TestVehicle("car-2");
  other.map_id = "depot";
  ASSERT_TRUE(a.RegisterVehicle(other, std::nullopt).ok());
  DriveAndFinish(&a);
  const auto depot = a.CaptureMapState("depot");
  ASSERT_TRUE(depot.ok()) << depot.status().ToString();
  ASSERT_EQ(depot->maps.size(), 1u);
  EXPECT_EQ(depot->maps[0].map_id, "depot");
  ASSERT_EQ(depot->vehicles.size(), 1u);
  EXPECT_EQ(depot->vehicles[0].vehicle.vehicle_id, "car-2");
  const auto main_map = a.CaptureMapState("default");
  ASSERT_TRUE(main_map.ok());
  ASSERT_EQ(main_map->vehicles.size(), 1u);
  EXPECT_EQ(main_map->vehicles[0].vehicle.vehicle_id, "car-1");
  EXPECT_FALSE(main_map->vehicles[0].submaps.empty());
  EXPECT_EQ(a.CaptureMapState("nowhere").status().code(), StatusCode::kNotFound);
}

TEST(FleetEngineStateTest, AMapWithoutSubmapsKeepsItsGridAndAMismatchedConfigIsRefused) {
  EngineOptions options;
  options.pose_graph.enabled = false;
  FleetEngine a(options);
  ASSERT_TRUE(a.RegisterVehicle(testing::TestVehicle(), std::nullopt).ok());
  DriveAndFinish(&a);
  EngineState state = a.CaptureState();
  ASSERT_TRUE(state.maps[0].grid.has_value());
  EXPECT_TRUE(state.vehicles[0].submaps.empty());
  FleetEngine b(options);
  ASSERT_TRUE(b.RestoreState(a.CaptureState()).ok());
  ExpectSameMap(a, b);

  EngineOptions coarser = options;
  coarser.grid.resolution_m = 0.5;
  FleetEngine c(coarser);
  const Status refused = c.RestoreState(a.CaptureState());
  EXPECT_EQ(refused.code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(refused.message().find("grid.resolution_m"), std::string::npos);
  EXPECT_TRUE(c.ListVehicles("").empty());
  EXPECT_TRUE(c.GetMapStatus().empty());

  // A vehicle whose map is not in the state is refused, and nothing is added.
  state = a.CaptureState();
  state.vehicles[0].vehicle.map_id = "elsewhere";
  FleetEngine d(options);
  EXPECT_EQ(d.RestoreState(std::move(state)).code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(d.GetMapStatus().empty());
}

}  // namespace
}  // namespace fleetslam
