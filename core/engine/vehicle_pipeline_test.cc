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
