#include "core/engine/fleet_map.h"

#include <gtest/gtest.h>

namespace fleetslam {
namespace {

std::vector<Ray> WallRays(double x_m) {
  std::vector<Ray> rays;
  for (int i = -10; i <= 10; ++i) rays.push_back({Eigen::Vector2d::Zero(), {x_m, 0.2 * i}, 0.1});
  return rays;
}

TEST(FleetMapTest, InsertedRaysAreVersionedEventsAndShowInTheRasterAndStatus) {
  FleetMap map("default", GeodeticOrigin{}, EngineOptions{});
  EXPECT_FALSE(map.InsertRays({}).has_value());
  const auto first = map.InsertRays(WallRays(10.0));
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->map_id, "default");
  EXPECT_EQ(first->map_version, 1u);
  EXPECT_GE(first->changed_region.max_x_m, 10.0);
  EXPECT_EQ(map.InsertRays(WallRays(12.0))->map_version, 2u);
  const MapStatusInfo status = map.Status();
  EXPECT_GT(status.tiles, 0u);
  ASSERT_TRUE(status.extent.has_value());
  EXPECT_EQ(status.rebuilds, 0u);
  const auto raster = map.Raster(std::nullopt, 0.0);
  ASSERT_TRUE(raster.ok()) << raster.status().ToString();
  EXPECT_GT(raster->width, 0u);
}

TEST(FleetMapTest, AssemblyStartsFromTheSharesAndIsPacedByItsBudget) {
  FleetMap map("default", GeodeticOrigin{}, EngineOptions{});
  ASSERT_TRUE(map.InsertRays(WallRays(10.0)).has_value());
  // No vehicle has a share yet: the assembled grid is empty (direct insertions are previews until then).
  const MapEvent rebuilt = map.Rebuild();
  EXPECT_EQ(rebuilt.map_version, 2u);
  EXPECT_EQ(map.Status().tiles, 0u);
  EXPECT_EQ(map.Status().rebuilds, 1u);
  // Right after an assembly, a budget of a tiny share of the wall clock refuses the next one...
  EXPECT_FALSE(map.RebuildWithinBudget(1e-12).has_value());
  // ... and a budget of the whole wall clock allows it.
  EXPECT_TRUE(map.RebuildWithinBudget(1e12).has_value());
  EXPECT_EQ(map.Status().rebuilds, 2u);
}

TEST(FleetMapTest, ASavedMapThatDoesNotFitTheConfigurationIsRefusedNamingTheSetting) {
  EngineOptions options;
  SavedMap saved;
  saved.map_id = "old";
  ProbabilityGridOptions coarse = options.grid;
  coarse.resolution_m = options.grid.resolution_m * 2.0;
  saved.grid = ProbabilityGrid(coarse);
  const auto refused = FleetMap::FromSaved(std::move(saved), options);
  EXPECT_EQ(refused.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(refused.status().message().find("grid.resolution_m"), std::string::npos) << refused.status().ToString();

  SavedMap with_3d;
  with_3d.map_id = "3d";
  with_3d.octomap_tree_data = "not empty";
  options.octomap_enabled = false;
  const auto no_octomap = FleetMap::FromSaved(std::move(with_3d), options);
  EXPECT_EQ(no_octomap.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(no_octomap.status().message().find("engine.octomap.enabled"), std::string::npos);
}

TEST(FleetMapTest, ExportOctoMapSaysWhyThereIsNothingToExport) {
  EngineOptions options;
  FleetMap empty("default", GeodeticOrigin{}, options);
  EXPECT_EQ(empty.ExportOctoMap().status().code(), StatusCode::kFailedPrecondition);
  options.octomap_enabled = false;
  FleetMap disabled("default", GeodeticOrigin{}, options);
  EXPECT_NE(disabled.ExportOctoMap().status().message().find("engine.octomap.enabled"), std::string::npos);
  EXPECT_EQ(disabled.InsertPointCloud(Eigen::Vector3d::Zero(), {Eigen::Vector3d(1, 0, 0)}).points_inserted, 0u);
}

}  // namespace
}  // namespace fleetslam
