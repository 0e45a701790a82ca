#include "core/boundaries/boundary_map.h"

#include <gtest/gtest.h>

#include "core/common/testing/invalid_options.h"

namespace fleetslam {
namespace {

TEST(BoundaryMapTest, OptionsAreValidated) {
  testing::ExpectErrorsNameTheirKeys<BoundaryMapOptions>({
      FLEETSLAM_SPOIL(fuse_radius_m, 0.0),
      FLEETSLAM_SPOIL(fuse_angle_rad, -0.1),
      FLEETSLAM_SPOIL(fuse_angle_rad, 2.0),
      FLEETSLAM_SPOIL(vertex_spacing_m, 0.0),
      FLEETSLAM_SPOIL(max_gap_m, -1.0),
      FLEETSLAM_SPOIL(min_confidence, 1.5),
  });
}

// A frame of a vehicle at (x, 0) heading +x (or -x) with a measured boundary at y = offset.
BoundaryFrameResult FrameAt(double x, double offset, bool backwards = false) {
  BoundaryFrameResult f;
  f.T_world_vehicle = Rigid2d({x, 0.0}, backwards ? M_PI : 0.0);
  BoundaryEstimate b;
  b.measured = true;
  b.mass = {0.9, 0.05, 0.05};
  const double dir = backwards ? -1.0 : 1.0;
  for (double s = -10.0; s <= 10.0; s += 2.0) b.points_world.emplace_back(x + dir * s, offset);
  b.segment_confidence.assign(b.points_world.size() - 1, 0.9);
  f.boundaries.push_back(b);
  return f;
}

TEST(BoundaryMapTest, OneVehicleDrawsOneLine) {
  BoundaryMap map;
  for (double x = 0.0; x <= 100.0; x += 5.0) map.Add("a", FrameAt(x, 4.0));
  const auto lines = map.Query(std::nullopt);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].points_world.size(), 21u);
  EXPECT_NEAR(lines[0].points_world.back().x(), 100.0, 1e-9);
}

TEST(BoundaryMapTest, ASecondVehicleTheOtherWayRefinesTheSameLine) {
  BoundaryMap map;
  for (double x = 0.0; x <= 100.0; x += 5.0) map.Add("a", FrameAt(x, 4.0));
  for (double x = 100.0; x >= 0.0; x -= 5.0) map.Add("b", FrameAt(x, 4.4, /*backwards=*/true));
  const auto lines = map.Query(std::nullopt);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].vehicles.size(), 2u);
  EXPECT_NEAR(lines[0].points_world[10].y(), 4.2, 1e-9);  // equal weights
  EXPECT_EQ(lines[0].observations[10], 2u);
}

TEST(BoundaryMapTest, AParallelLineFartherAwayStaysSeparateAndRegionsFilter) {
  BoundaryMap map;
  for (double x = 0.0; x <= 50.0; x += 5.0) map.Add("a", FrameAt(x, 4.0));
  for (double x = 0.0; x <= 50.0; x += 5.0) map.Add("b", FrameAt(x, 8.0));
  EXPECT_EQ(map.Query(std::nullopt).size(), 2u);
  EXPECT_EQ(map.Query(WorldRegion{0.0, 6.0, 50.0, 10.0}).size(), 1u);
  // Unmeasured or doubtful evidence is not mapped.
  BoundaryFrameResult weak = FrameAt(200.0, 4.0);
  weak.boundaries[0].mass = {0.3, 0.3, 0.4};
  map.Add("a", weak);
  EXPECT_EQ(map.size(), 2u);
}

}  // namespace
}  // namespace fleetslam
