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

using Decision = FleetMap::FrameDecision;

TEST(FleetMapFrameTest, TheFirstVehicleIsTheRootAndWithoutGnssTheOthersWaitThenMerge) {
  FleetMap map("default", GeodeticOrigin{}, EngineOptions{});
  map.RegisterVehicle("a");
  map.RegisterVehicle("b");
  map.RegisterVehicle("c");
  std::string method;
  // b decides first, but the map's frame is the root's: b waits for it.
  EXPECT_EQ(map.ResolveFrame("b", /*gnss=*/false, &method), Decision::kPending);
  EXPECT_EQ(map.ResolveFrame("a", false, &method), Decision::kMapFrame);
  EXPECT_EQ(method, "root");
  // The map is in a's odometry frame: neither b without GNSS nor c with it shares that frame.
  EXPECT_EQ(map.ResolveFrame("b", false, &method), Decision::kOwnFrame);
  EXPECT_EQ(map.ResolveFrame("c", true, &method), Decision::kOwnFrame);
}

TEST(FleetMapFrameTest, AGnssRootPutsTheMapInEnuWhereEveryGnssVehicleIs) {
  FleetMap map("default", GeodeticOrigin{}, EngineOptions{});
  map.RegisterVehicle("a");
  std::string method;
  EXPECT_EQ(map.ResolveFrame("a", true, &method), Decision::kMapFrame);
  EXPECT_EQ(method, "gnss");
  EXPECT_EQ(map.ResolveFrame("b", true, &method), Decision::kMapFrame);
  EXPECT_EQ(method, "gnss");
  EXPECT_EQ(map.ResolveFrame("c", false, &method), Decision::kOwnFrame);
}

TEST(FleetMapFrameTest, ASavedMapIsInEnuAndItsRestoredSharesAreInItsFrame) {
  auto map = FleetMap::FromSaved(SavedMap{}, EngineOptions{});
  ASSERT_TRUE(map.ok());
  (*map)->RegisterVehicle("new");
  std::string method;
  EXPECT_EQ((*map)->ResolveFrame("new", false, &method), Decision::kOwnFrame) << "a saved map has no root to wait for";
  EXPECT_EQ((*map)->ResolveFrame("gnss", true, &method), Decision::kMapFrame);
}

TEST(FleetMapFrameTest, AVehicleOutsideTheMapFrameIsHeldOutOfAssemblyTargetsAndSavedState) {
  FleetMap map("default", GeodeticOrigin{}, EngineOptions{});
  ProbabilityGridOptions grid_options;
  ProbabilityGrid grid(grid_options);
  (void)InsertRays(WallRays(5.0), RayInsertionOptions{}, &grid);
  auto submap = std::make_shared<Submap2d>(0, Rigid2d(), std::move(grid), 40);
  submap->Finish();
  map.AddFrozenShare("anchor", VehicleMapPart::Frozen({{submap, Rigid2d()}}, {}));
  map.UpdateShare("own", {}, {submap}, [] {
    TrajectoryGraphSnapshot s;
    s.started = true;
    s.T_world_submap[0] = Rigid2d({100.0, 0.0}, 0.0);  // in its own frame: nowhere in the map
    return s;
  }());
  const auto targets = map.MergeTargets("someone");
  ASSERT_EQ(targets.size(), 1u);
  EXPECT_EQ(targets[0].vehicle_id, "anchor");
  EXPECT_TRUE(map.MergeTargets("anchor").empty());
  EXPECT_EQ(map.FinishedSubmapsOf({"anchor", "own"}).size(), 1u);
  EXPECT_EQ(map.CaptureState().shares.count("own"), 0u);
  map.Rebuild();
  ASSERT_TRUE(map.Status().extent.has_value());
  EXPECT_LT(map.Status().extent->max_x_m, 50.0) << "the held-out share was assembled";
  map.AdmitToMapFrame("own");
  EXPECT_EQ(map.MergeTargets("anchor").size(), 1u);
  map.Rebuild();
  EXPECT_GT(map.Status().extent->max_x_m, 100.0);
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
