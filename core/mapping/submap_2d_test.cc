#include "core/mapping/submap_2d.h"

#include <gtest/gtest.h>

#include "core/common/math.h"

namespace fleetslam {
namespace {

std::vector<Ray> OneRay(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  Ray r;
  r.origin_m = from;
  r.hit_m = to;
  r.range_sigma_m = 0.1;
  return {r};
}

TEST(ActiveSubmaps2dTest, TwoOverlappingSubmapsAndTheEvenOnesPartitionTheScans) {
  SubmapOptions options;
  options.scans_per_submap = 4;
  ActiveSubmaps2d submaps(options);
  std::vector<std::vector<int>> scans_of(8);
  std::vector<int> finished;
  for (int k = 0; k < 14; ++k) {
    const auto insertion = submaps.InsertScan(Rigid2d({1.0 * k, 0.0}, 0.0), OneRay({1.0 * k, 0.0}, {1.0 * k, 5.0}), {});
    for (const auto& s : insertion.inserted_into) scans_of[static_cast<std::size_t>(s->index())].push_back(k);
    for (const auto& s : insertion.finished) finished.push_back(s->index());
    if (k == 0) {
      ASSERT_TRUE(insertion.started);
    }
    EXPECT_LE(submaps.active().size(), 2u);
  }
  // Submap k covers scans [2k, 2k + 4).
  for (int s = 0; s < 5; ++s) {
    ASSERT_EQ(scans_of[static_cast<std::size_t>(s)].size(), 4u) << "submap " << s;
    EXPECT_EQ(scans_of[static_cast<std::size_t>(s)].front(), 2 * s);
  }
  EXPECT_EQ(finished, (std::vector<int>{0, 1, 2, 3, 4, 5}));
  // Even submaps 0, 2, 4 cover scans 0..11 once each.
  std::vector<int> covered;
  for (int s : {0, 2, 4}) {
    for (int k : scans_of[static_cast<std::size_t>(s)]) covered.push_back(k);
  }
  EXPECT_EQ(covered, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}));
  // The matching target is the older active submap; its origin is the pose of its first scan.
  ASSERT_NE(submaps.matching_submap(), nullptr);
  EXPECT_EQ(submaps.matching_submap()->index(), 6);
  EXPECT_NEAR(submaps.matching_submap()->T_local_submap().translation().x(), 12.0, 1e-12);
}

TEST(ActiveSubmaps2dTest, ScansAreStoredInTheSubmapFrame) {
  SubmapOptions options;
  options.scans_per_submap = 2;
  ActiveSubmaps2d submaps(options);
  const Rigid2d T_local_scan({10.0, 5.0}, kPi / 2);
  // A hit 4 m ahead of the scan pose: (10, 9) in the local frame, (4, 0) in the submap frame.
  submaps.InsertScan(T_local_scan, OneRay({10.0, 5.0}, {10.0, 9.0}), {});
  const Submap2d& s = *submaps.matching_submap();
  const auto hit = s.grid().Probability(s.grid().CellOf({4.0, 0.0}));
  ASSERT_TRUE(hit);
  EXPECT_GT(*hit, 0.6);
  const auto free = s.grid().Probability(s.grid().CellOf({2.0, 0.0}));
  ASSERT_TRUE(free);
  EXPECT_LT(*free, 0.5);
}

TEST(AddSubmapToGridTest, PlacesTheSubmapAtItsWorldPose) {
  ProbabilityGridOptions g;
  g.resolution_m = 0.1;
  Submap2d submap(0, Rigid2d::Identity(), g);
  submap.InsertRays(OneRay({0.0, 0.0}, {5.0, 0.0}), {});
  ProbabilityGrid world(g);
  const Rigid2d T_world_submap({100.0, -20.0}, kPi / 2);  // the hit lands at (100, -15)
  const auto touched = AddSubmapToGrid(submap.grid(), T_world_submap, &world);
  ASSERT_TRUE(touched);
  const CellIndex hit_cell = submap.grid().CellOf({5.0, 0.0});
  const Eigen::Vector2d hit_world = T_world_submap * submap.grid().CellCenter(hit_cell);
  EXPECT_NEAR(hit_world.x(), 100.0, 0.1);
  EXPECT_NEAR(hit_world.y(), -15.0, 0.1);
  const auto hit = world.Probability(world.CellOf(hit_world));
  ASSERT_TRUE(hit);
  EXPECT_NEAR(*hit, *submap.grid().Probability(hit_cell), 1e-6);
  EXPECT_LT(*world.Probability(world.CellOf({100.0, -17.0})), 0.5);
  EXPECT_FALSE(world.Probability(world.CellOf({105.0, -20.0})));  // where the unrotated hit would be
  // Adding it twice sums the log-odds (two observations).
  AddSubmapToGrid(submap.grid(), T_world_submap, &world);
  EXPECT_GT(*world.Probability(world.CellOf(hit_world)), *hit);
  ProbabilityGrid empty_world(g);
  EXPECT_FALSE(AddSubmapToGrid(ProbabilityGrid(g), T_world_submap, &empty_world));
}

TEST(SubmapOptionsTest, RejectsAnOddScanCount) {
  SubmapOptions o;
  o.scans_per_submap = 5;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("scans_per_submap"), std::string::npos);
}

}  // namespace
}  // namespace fleetslam
