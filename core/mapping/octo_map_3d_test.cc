#include "core/mapping/octo_map_3d.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <sstream>

#include "core/common/testing/invalid_options.h"

namespace fleetslam {
namespace {

// Voxel centres at 0.2 m are odd multiples of 0.1 m: probe there, away from voxel faces.
TEST(OctoMap3dTest, EndOfARayIsOccupiedAndTheRayIsFree) {
  OctoMap3d map({});
  EXPECT_TRUE(map.empty());
  const OctoInsertCounts counts = map.InsertPointCloud({0.1, 0.1, 0.1}, {{5.1, 0.1, 0.1}});
  EXPECT_EQ(counts.points_inserted, 1u);
  EXPECT_EQ(counts.points_out_of_bounds, 0u);
  EXPECT_FALSE(map.empty());

  EXPECT_TRUE(map.IsOccupied({5.1, 0.1, 0.1}));
  EXPECT_NEAR(*map.OccupancyProbability({5.1, 0.1, 0.1}), 0.7, 1e-4);  // one hit: p_hit
  for (const double x : {0.3, 1.5, 2.9, 4.9}) {
    const auto p = map.OccupancyProbability({x, 0.1, 0.1});
    ASSERT_TRUE(p.has_value()) << "x = " << x;
    EXPECT_NEAR(*p, 0.4, 1e-4) << "x = " << x;  // one miss: p_miss
    EXPECT_FALSE(map.IsOccupied({x, 0.1, 0.1}));
  }
  // Beyond the end and beside the ray nothing was observed.
  EXPECT_FALSE(map.OccupancyProbability({5.5, 0.1, 0.1}).has_value());
  EXPECT_FALSE(map.OccupancyProbability({2.9, 1.1, 0.1}).has_value());
  EXPECT_FALSE(map.IsOccupied({5.5, 0.1, 0.1}));
}

TEST(OctoMap3dTest, RepeatedHitsConvergeToTheClampAndAMissLowersThem) {
  OctoMap3d map({});
  for (int i = 0; i < 20; ++i) map.InsertPointCloud({0.1, 0.1, 0.1}, {{3.1, 0.1, 0.1}});
  EXPECT_NEAR(*map.OccupancyProbability({3.1, 0.1, 0.1}), 0.971, 1e-3);
  // A longer ray through the same voxel: one miss moves it down by log-odds(0.4) (eq. 4.4).
  map.InsertPointCloud({0.1, 0.1, 0.1}, {{6.1, 0.1, 0.1}});
  const double l = std::log(0.971 / 0.029) + std::log(0.4 / 0.6);
  EXPECT_NEAR(*map.OccupancyProbability({3.1, 0.1, 0.1}), 1.0 - 1.0 / (1.0 + std::exp(l)), 1e-3);
}

TEST(OctoMap3dTest, RaysLongerThanMaxRangeAreCutWithoutAHit) {
  OctoMap3dOptions options;
  options.max_range_m = 10.0;
  OctoMap3d map(options);
  map.InsertPointCloud({0.1, 0.1, 0.1}, {{30.1, 0.1, 0.1}});
  EXPECT_FALSE(map.IsOccupied({30.1, 0.1, 0.1}));
  EXPECT_FALSE(map.OccupancyProbability({30.1, 0.1, 0.1}).has_value());
  EXPECT_LT(*map.OccupancyProbability({9.7, 0.1, 0.1}), 0.5);
  EXPECT_FALSE(map.OccupancyProbability({11.1, 0.1, 0.1}).has_value());
}

TEST(OctoMap3dTest, PointsOutsideTheOctreeCubeAreSkippedAndCounted) {
  OctoMap3dOptions options;
  options.resolution_m = 0.01;  // cube of +-327.68 m
  options.max_range_m = 1000.0;  // (a ray cut at 80 m would end inside it)
  OctoMap3d map(options);
  const auto counts = map.InsertPointCloud({0.0, 0.0, 0.0}, {{400.0, 0.0, 0.0}, {0.5, 0.0, 0.0}});
  EXPECT_EQ(counts.points_inserted, 1u);
  EXPECT_EQ(counts.points_out_of_bounds, 1u);
  EXPECT_TRUE(map.IsOccupied({0.505, 0.005, 0.005}));
  const auto outside_origin = map.InsertPointCloud({500.0, 0.0, 0.0}, {{0.5, 0.0, 0.0}});
  EXPECT_EQ(outside_origin.points_inserted, 0u);
  EXPECT_EQ(outside_origin.points_out_of_bounds, 1u);
}

// A wall at x = 8 m seen from the origin: the .bt read back by OctoMap itself has the same occupancy.
TEST(OctoMap3dTest, BinaryRoundTripGivesTheSameOccupancy) {
  OctoMap3d map({});
  std::vector<Eigen::Vector3d> wall;
  for (double y = -2.0; y <= 2.0; y += 0.1) {
    for (double z = 0.0; z <= 2.0; z += 0.1) wall.emplace_back(8.1, y, z);
  }
  map.InsertPointCloud({0.0, 0.0, 1.0}, wall);
  const double p_before = *map.OccupancyProbability({8.1, 0.1, 1.1});
  const std::string bytes = map.WriteBinary();
  ASSERT_FALSE(bytes.empty());
  EXPECT_EQ(bytes.rfind("# Octomap OcTree binary file", 0), 0u);

  octomap::OcTree read(1.0);
  std::istringstream in(bytes);
  ASSERT_TRUE(read.readBinary(in));
  EXPECT_DOUBLE_EQ(read.getResolution(), 0.2);
  std::size_t occupied = 0, free = 0;
  for (auto it = read.begin_leafs(), end = read.end_leafs(); it != end; ++it) {
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    ASSERT_TRUE(map.OccupancyProbability(c).has_value()) << c.transpose();
    EXPECT_EQ(read.isNodeOccupied(*it), map.IsOccupied(c)) << c.transpose();
    (read.isNodeOccupied(*it) ? occupied : free) += 1;
  }
  EXPECT_GT(occupied, 180u);  // 41 x 21 end points in about 21 x 11 voxels
  EXPECT_GT(free, occupied);
  const octomap::OcTreeNode* wall_voxel = read.search(8.1, 0.1, 1.1);
  ASSERT_NE(wall_voxel, nullptr);
  EXPECT_TRUE(read.isNodeOccupied(wall_voxel));
  const octomap::OcTreeNode* in_front = read.search(4.1, 0.1, 1.1);
  ASSERT_NE(in_front, nullptr);
  EXPECT_FALSE(read.isNodeOccupied(in_front));
  EXPECT_EQ(read.search(12.1, 0.1, 1.1), nullptr);  // behind the wall: unknown

  // Writing keeps the map's probabilities (OcTree::writeBinary would have set them to the clamps).
  EXPECT_DOUBLE_EQ(*map.OccupancyProbability({8.1, 0.1, 1.1}), p_before);
  EXPECT_GT(map.node_count(), 0u);
  EXPECT_GT(map.MemoryBytes(), map.node_count());
}

TEST(OctoMap3dTest, InvalidOptionsAreRejectedNamingTheField) {
  testing::ExpectErrorsNameTheirKeys<OctoMap3dOptions>({
      FLEETSLAM_SPOIL(resolution_m, 0.0),
      FLEETSLAM_SPOIL(resolution_m, std::nan("")),
      FLEETSLAM_SPOIL(max_range_m, -1.0),
      FLEETSLAM_SPOIL(p_hit, 0.5),
      FLEETSLAM_SPOIL(p_miss, 0.6),
      FLEETSLAM_SPOIL(clamp_min_probability, 0.5),
      FLEETSLAM_SPOIL(clamp_max_probability, 1.0),
  });
}

TEST(OctoMap3dTest, TreeDataRestoresEveryVoxelsLogOdds) {
  OctoMap3d map({});
  for (int i = 0; i < 3; ++i) map.InsertPointCloud({0.1, 0.1, 0.1}, {{3.1, 0.1, 0.1}, {0.1, 4.1, 0.3}});
  map.InsertPointCloud({0.1, 0.1, 0.1}, {{6.1, 0.1, 0.1}});
  OctoMap3d restored({});
  ASSERT_TRUE(restored.Restore(map.WriteTreeData()).ok());
  EXPECT_EQ(restored.node_count(), map.node_count());
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(3.1, 0.1, 0.1), Eigen::Vector3d(0.1, 4.1, 0.3),
                                  Eigen::Vector3d(6.1, 0.1, 0.1), Eigen::Vector3d(1.5, 0.1, 0.1)}) {
    ASSERT_TRUE(restored.OccupancyProbability(p).has_value()) << p.transpose();
    EXPECT_DOUBLE_EQ(*restored.OccupancyProbability(p), *map.OccupancyProbability(p)) << p.transpose();
  }
  EXPECT_FALSE(restored.Restore(map.WriteTreeData().substr(0, 20)).ok());
  EXPECT_TRUE(restored.empty());  // a failed restore leaves no half tree
}

}  // namespace
}  // namespace fleetslam
