#include "core/boundaries/edge_map.h"

#include <gtest/gtest.h>

#include "core/common/testing/invalid_options.h"

namespace fleetslam {
namespace {

TEST(EdgeMapTest, OptionsAreValidated) {
  testing::ExpectErrorsNameTheirKeys<EdgeMapOptions>({
      FLEETSLAM_SPOIL(occupied_probability, 0.5),  // every unknown cell would be occupied
      FLEETSLAM_SPOIL(occupied_probability, 1.0),
  });
}

constexpr int64_t kMs = 1'000'000;

// A radar return seen once (a clutter detection) fades from the edge map within 2 s (live grid half-life
// 4 s); a structure seen again stays.
TEST(EdgeMapTest, ALoneHitFadesFromTheEdgesAStructureSeenAgainStays) {
  LiveGrid grid(LiveGridOptions{});
  const Eigen::Vector2d sensor(0.0, 0.0), clutter(10.0, 3.0), post(10.0, -3.0);
  grid.Update(100 * kMs, sensor, {{sensor, clutter, 0.1}, {sensor, post, 0.1}});
  for (int k = 2; k <= 20; ++k) grid.Update(k * 100 * kMs, sensor, {{sensor, post, 0.1}});
  const auto near = [](const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& p) {
    for (const auto& q : points) {
      if ((q - p).norm() < 0.3) return true;
    }
    return false;
  };
  const auto edges = EdgePoints(grid, sensor, 30.0, EdgeMapOptions{});
  EXPECT_TRUE(near(edges, post));
  EXPECT_FALSE(near(edges, clutter));
  // At the old threshold (0.6) the lone hit was still an edge.
  EdgeMapOptions permissive;
  permissive.occupied_probability = 0.6;
  EXPECT_TRUE(near(EdgePoints(grid, sensor, 30.0, permissive), clutter));
}

}  // namespace
}  // namespace fleetslam
