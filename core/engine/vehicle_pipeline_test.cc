#include "core/engine/vehicle_pipeline.h"

#include <gtest/gtest.h>

#include "core/common/time.h"
#include "core/sensor/test_rigs.h"

namespace fleetslam {
namespace {

SensorMessage Msg(uint64_t seq, double t_s, SensorPayload payload) {
  return SensorMessage{seq, SecondsToNanos(t_s), std::move(payload)};
}

VehiclePipeline MakePipeline(const EngineOptions& options) {
  auto builder = TrajectoryBuilder::Create(testing::TestVehicle(), options.trajectory);
  EXPECT_TRUE(builder.ok()) << builder.status().ToString();
  return VehiclePipeline(testing::TestVehicle(), std::move(*builder), options);
}

TEST(VehiclePipelineTest, TheViewIsAnImmutableSnapshotWithTheSeqOfTheMessageItReflects) {
  const EngineOptions options;
  VehiclePipeline pipeline = MakePipeline(options);
  EXPECT_EQ(pipeline.view(), nullptr) << "nothing processed, nothing published";
  const PipelineStep first = pipeline.Process(Msg(1, 1.0, WheelSpeed{5.0}));
  EXPECT_TRUE(first.rays_world.empty());
  pipeline.Publish(1);
  const auto v1 = pipeline.view();
  ASSERT_NE(v1, nullptr);
  EXPECT_EQ(v1->last_processed_seq, 1u);
  EXPECT_EQ(v1->builder.wheel_speeds, 1u);

  pipeline.Process(Msg(2, 2.0, WheelSpeed{5.0}));
  pipeline.Publish(2);
  const auto v2 = pipeline.view();
  EXPECT_EQ(v2->last_processed_seq, 2u);
  EXPECT_EQ(v2->pose.stamp_ns, SecondsToNanos(2.0));
  EXPECT_EQ(v2->builder.wheel_speeds, 2u);
  EXPECT_EQ(v1->last_processed_seq, 1u) << "a published view never changes";
  EXPECT_EQ(v1->builder.wheel_speeds, 1u);

  pipeline.Publish(std::nullopt);  // a refresh after a pose-graph step keeps the seq
  EXPECT_EQ(pipeline.view()->last_processed_seq, 2u);
  EXPECT_EQ(pipeline.view()->world_alignment, v2->world_alignment);
}

RadarScan OneDetection(double range_m) {
  RadarDetection d;
  d.range_m = range_m;
  return RadarScan{"front", {d}};
}

// Merged views read the published surroundings: the live grid's window is copied when a radar cycle updated the
// grid, and shared by the views published after messages that did not.
TEST(VehiclePipelineTest, SurroundingsArePublishedAndTheLiveGridIsCopiedOncePerUpdate) {
  const EngineOptions options;
  VehiclePipeline pipeline = MakePipeline(options);
  EXPECT_FALSE(pipeline.Surroundings().has_value());
  uint64_t seq = 0;
  const auto step = [&](double t_s, SensorPayload payload) {
    pipeline.Process(Msg(++seq, t_s, std::move(payload)));
    pipeline.Publish(seq);
  };
  step(1.0, WheelSpeed{5.0});
  ASSERT_TRUE(pipeline.Surroundings().has_value());
  EXPECT_EQ(pipeline.Surroundings()->live_grid, nullptr) << "no radar cycle yet";
  step(1.5, WheelSpeed{5.0});
  step(2.0, OneDetection(10.0));
  step(2.5, WheelSpeed{5.0});
  step(3.0, OneDetection(10.0));  // closes the cycle at 2.0 s: its ray goes into the live grid
  const auto after_cycle = pipeline.Surroundings();
  ASSERT_TRUE(after_cycle.has_value());
  ASSERT_NE(after_cycle->live_grid, nullptr);
  EXPECT_EQ(after_cycle->live_grid->stamp_ns, SecondsToNanos(2.0));
  EXPECT_GT(after_cycle->live_grid->size_cells, 0);
  EXPECT_EQ(after_cycle->pose.stamp_ns, SecondsToNanos(3.0));
  EXPECT_NEAR(after_cycle->motion.velocity_vehicle_mps.x(), 5.0, 0.1);
  step(3.5, WheelSpeed{5.0});
  const auto later = pipeline.Surroundings();
  EXPECT_EQ(later->live_grid, after_cycle->live_grid) << "the same window, not a copy";
  EXPECT_EQ(later->pose.stamp_ns, SecondsToNanos(3.5));
}

TEST(VehiclePipelineTest, QueriesSayWhatIsMissingBeforeRadarData) {
  const EngineOptions options;
  VehiclePipeline pipeline = MakePipeline(options);
  EXPECT_EQ(pipeline.LiveRaster().status().code(), StatusCode::kFailedPrecondition);
  EXPECT_FALSE(pipeline.LatestBoundaries().has_value());
  EXPECT_TRUE(pipeline.Trajectory(nullptr).empty());
  EXPECT_TRUE(pipeline.Objects().empty());
  const TrajectoryRecord record = pipeline.Record();
  EXPECT_TRUE(record.trajectory.empty());
  EXPECT_FALSE(record.optimized);
}

}  // namespace
}  // namespace fleetslam
