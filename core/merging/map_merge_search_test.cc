#include "core/merging/map_merge_search.h"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "core/common/math.h"
#include "core/merging/icp_2d.h"
#include "core/merging/submap_points.h"
#include "core/scan_matching/testing/synthetic_world.h"

namespace fleetslam {
namespace {

using testing::SyntheticWorld;

constexpr double kResolutionM = 0.1;

// The world as seen from `T_world_frame`'s frame: every point, pole and sensor origin in that frame.
SyntheticWorld InFrame(const SyntheticWorld& w, const Rigid2d& T_world_frame) {
  const Rigid2d T_frame_world = T_world_frame.inverse();
  SyntheticWorld out;
  for (const Eigen::Vector2d& p : w.points_world_m) out.points_world_m.push_back(T_frame_world * p);
  for (const testing::Pole& pole : w.poles) out.poles.push_back({T_frame_world * pole.center_m, pole.radius_m});
  for (const Eigen::Vector2d& o : w.sensor_origins_world_m) out.sensor_origins_world_m.push_back(T_frame_world * o);
  return out;
}

// A submap built from a few sensor positions (world frame) of `w`, held in its own frame T_world_submap.
std::shared_ptr<const Submap2d> SubmapOf(const SyntheticWorld& w, const std::vector<Eigen::Vector2d>& origins_world_m,
                                         const Rigid2d& T_world_submap, int index, double max_range_m) {
  SyntheticWorld seen = w;
  seen.sensor_origins_world_m = origins_world_m;
  ProbabilityGrid grid = testing::BuildGrid(InFrame(seen, T_world_submap), kResolutionM, max_range_m);
  auto submap = std::make_shared<Submap2d>(index, Rigid2d(), std::move(grid), 40);
  submap->Finish();
  return submap;
}

// A room with asymmetric poles: the map's vehicle saw it all (one target submap in the map frame = world).
class MapMergeSearchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    world_ = testing::RoomWorld(0.05);
    target_ = {"anchor", SubmapOf(world_, world_.sensor_origins_world_m, Rigid2d(), 0, 60.0), Rigid2d()};
  }
  // The merging vehicle's submap `index` seen from `origins` at T_world_submap; the vehicle's frame is
  // T_world_frame, so the submap sits at T_frame_submap = T_world_frame^-1 * T_world_submap in it.
  MergeQuerySubmap Query(int index, const Rigid2d& T_world_submap, const std::vector<Eigen::Vector2d>& origins) const {
    return {SubmapOf(world_, origins, T_world_submap, index, 20.0), T_world_frame_.inverse() * T_world_submap};
  }

  SyntheticWorld world_;
  MergeTargetSubmap target_;
  const Rigid2d T_world_frame_ = Rigid2d({31.0, -47.0}, 2.2);  // the merging vehicle's unknown frame
};

void ExpectNear(const Rigid2d& actual, const Rigid2d& expected, double tolerance_m, double tolerance_deg) {
  EXPECT_LT((actual.translation() - expected.translation()).norm(), tolerance_m)
      << actual.x_m() << ", " << actual.y_m() << " vs " << expected.x_m() << ", " << expected.y_m();
  EXPECT_LT(std::abs(NormalizeAngle(actual.yaw_rad() - expected.yaw_rad())) * 180.0 / kPi, tolerance_deg);
}

TEST_F(MapMergeSearchTest, TwoIndependentMatchesMergeAtTheTrueFrame) {
  auto search = MapMergeSearch::Create(MapMergeSearchOptions{});
  ASSERT_TRUE(search.ok()) << search.status().message();
  const auto first = (*search)->Attempt(Query(3, Rigid2d({12.0, 12.0}, 0.7), {{12.0, 12.0}, {14.0, 10.0}}), {target_});
  ASSERT_TRUE(first.ok()) << first.status().message();
  ASSERT_TRUE(first->candidate.has_value()) << first->rejection;
  EXPECT_EQ(first->targets_searched, 1u);
  ExpectNear(first->candidate->T_map_frame, T_world_frame_, 0.1, 0.5);
  EXPECT_FALSE((*search)->decision().has_value()) << "one match is a hypothesis, not a merge";

  const auto second = (*search)->Attempt(Query(6, Rigid2d({28.0, 14.0}, -1.1), {{28.0, 12.0}, {26.0, 16.0}}), {target_});
  ASSERT_TRUE(second.ok());
  ASSERT_TRUE(second->candidate.has_value()) << second->rejection;
  ASSERT_TRUE((*search)->decision().has_value());
  ExpectNear((*search)->decision()->T_map_frame, T_world_frame_, 0.1, 0.5);
  EXPECT_EQ((*search)->decision()->agreeing.size(), 2u);
  // Every stage's estimate is near the truth in this clean world; the covariance is a covariance.
  const MergeCandidate& c = (*search)->decision()->agreeing.front();
  ExpectNear(c.ImpliedFrame(c.T_target_query_search), T_world_frame_, 0.3, 2.0);
  ExpectNear(c.ImpliedFrame(c.T_target_query_icp), T_world_frame_, 0.1, 0.5);
  EXPECT_GT(c.covariance.determinant(), 0.0);
  EXPECT_TRUE(c.covariance.isApprox(c.covariance.transpose()));
}

// Between two attempts the map's vehicle re-solved its graph and its submap moved 1.5 m and 3 degrees (the room
// is where it always was; the map's estimate of it changed). The first hypothesis, a relative pose between two
// submaps, follows its target: both then imply the same frame, and the merge is at the target's new pose.
TEST_F(MapMergeSearchTest, EarlierHypothesesFollowTheirSubmapsWhenTheGraphsMove) {
  auto search = MapMergeSearch::Create(MapMergeSearchOptions{});
  ASSERT_TRUE(search.ok());
  ASSERT_TRUE((*search)->Attempt(Query(3, Rigid2d({12.0, 12.0}, 0.7), {{12.0, 12.0}, {14.0, 10.0}}), {target_})->candidate);
  const Rigid2d T_moved({1.5, -0.5}, 3.0 * kPi / 180.0);
  MergeTargetSubmap moved = target_;
  moved.T_world_submap = T_moved * target_.T_world_submap;
  // Taken at face value, the first match implies the frame at the target's old pose, 1.5 m from the second's.
  ASSERT_TRUE((*search)->Attempt(Query(6, Rigid2d({28.0, 14.0}, -1.1), {{28.0, 12.0}, {26.0, 16.0}}), {moved})->candidate);
  ASSERT_TRUE((*search)->decision().has_value());
  ExpectNear((*search)->decision()->T_map_frame, T_moved * T_world_frame_, 0.1, 0.5);
  for (const MergeCandidate& c : (*search)->decision()->agreeing) {
    EXPECT_LT((c.T_map_target.translation() - moved.T_world_submap.translation()).norm(), 1e-12);
  }
}

TEST_F(MapMergeSearchTest, OverlappingQuerySubmapsAreNotIndependentEvidence) {
  auto search = MapMergeSearch::Create(MapMergeSearchOptions{});
  ASSERT_TRUE(search.ok());
  // Submaps 3 and 4 share half their scans: two agreeing matches of them decide nothing.
  ASSERT_TRUE((*search)->Attempt(Query(3, Rigid2d({12.0, 12.0}, 0.7), {{12.0, 12.0}, {14.0, 10.0}}), {target_})->candidate);
  ASSERT_TRUE((*search)->Attempt(Query(4, Rigid2d({28.0, 14.0}, -1.1), {{28.0, 12.0}, {26.0, 16.0}}), {target_})->candidate);
  EXPECT_EQ((*search)->candidates().size(), 2u);
  EXPECT_FALSE((*search)->decision().has_value());
}

TEST_F(MapMergeSearchTest, DisagreeingMatchesDoNotMerge) {
  auto search = MapMergeSearch::Create(MapMergeSearchOptions{});
  ASSERT_TRUE(search.ok());
  ASSERT_TRUE((*search)->Attempt(Query(3, Rigid2d({12.0, 12.0}, 0.7), {{12.0, 12.0}, {14.0, 10.0}}), {target_})->candidate);
  // The second submap claims to be 3 m and 10 degrees elsewhere in the vehicle's frame than it is (a wrong
  // match, or a vehicle whose frame jumped): its implied frame disagrees with the first.
  MergeQuerySubmap wrong = Query(6, Rigid2d({28.0, 14.0}, -1.1), {{28.0, 12.0}, {26.0, 16.0}});
  wrong.T_frame_submap = Rigid2d({3.0, 0.0}, 10.0 * kPi / 180.0) * wrong.T_frame_submap;
  ASSERT_TRUE((*search)->Attempt(wrong, {target_})->candidate);
  EXPECT_FALSE((*search)->decision().has_value());
}

TEST_F(MapMergeSearchTest, AnotherPlaceFindsNoCandidate) {
  // The query comes from a different room (other pole layout, other proportions): no merge, and a reason.
  SyntheticWorld other;
  testing::AddSegment({0, 0}, {18, 0}, 0.05, &other.points_world_m);
  testing::AddSegment({18, 0}, {18, 30}, 0.05, &other.points_world_m);
  testing::AddSegment({18, 30}, {0, 30}, 0.05, &other.points_world_m);
  testing::AddSegment({0, 30}, {0, 0}, 0.05, &other.points_world_m);
  testing::AddSegment({6, 10}, {12, 10}, 0.05, &other.points_world_m);
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(3, 25), Eigen::Vector2d(14, 4), Eigen::Vector2d(9, 20)}) {
    testing::AddPole({c, 0.3}, 0.05, &other);
  }
  auto search = MapMergeSearch::Create(MapMergeSearchOptions{});
  ASSERT_TRUE(search.ok());
  for (int i = 0; i < 3; ++i) {
    const Rigid2d T_world_submap({9.0, 5.0 + 8.0 * i}, 0.3 * i);
    MergeQuerySubmap q{SubmapOf(other, {T_world_submap.translation()}, T_world_submap, 2 * i, 20.0), T_world_submap};
    const auto attempt = (*search)->Attempt(q, {target_});
    ASSERT_TRUE(attempt.ok());
    EXPECT_FALSE(attempt->candidate.has_value()) << "query " << i;
    EXPECT_FALSE(attempt->rejection.empty());
  }
  EXPECT_FALSE((*search)->decision().has_value());
}

TEST_F(MapMergeSearchTest, NoTargetsIsNoCandidateWithAReason) {
  auto search = MapMergeSearch::Create(MapMergeSearchOptions{});
  ASSERT_TRUE(search.ok());
  const auto attempt = (*search)->Attempt(Query(3, Rigid2d({12.0, 12.0}, 0.7), {{12.0, 12.0}}), {});
  ASSERT_TRUE(attempt.ok());
  EXPECT_FALSE(attempt->candidate.has_value());
  EXPECT_NE(attempt->rejection.find("no target"), std::string::npos) << attempt->rejection;
}

TEST(MapMergeSearchOptionsTest, InvalidOptionsNameTheField) {
  MapMergeSearchOptions o;
  o.min_inlier_fraction = 1.5;
  const auto search = MapMergeSearch::Create(o);
  ASSERT_FALSE(search.ok());
  EXPECT_EQ(search.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(search.status().message().find("min_inlier_fraction"), std::string::npos) << search.status().message();
  auto ok = MapMergeSearch::Create(MapMergeSearchOptions{});
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ((*ok)->Attempt(MergeQuerySubmap{}, {}).status().code(), StatusCode::kInvalidArgument);
}

TEST(Icp2dTest, RecoversAKnownPlanarMotion) {
  // From a guess as far off as the global search's result can be (a few cells, a degree).
  // The two sides sample the surfaces differently (as two vehicles' grids do): shifting the source by one
  // point spacing along a wall is then no exact match.
  const SyntheticWorld w = testing::RoomWorld(0.1);
  const Rigid2d T_target_source({0.15, -0.1}, 0.02);
  std::vector<Eigen::Vector2d> source;
  for (const Eigen::Vector2d& p : testing::RoomWorld(0.07).points_world_m) source.push_back(T_target_source.inverse() * p);
  const auto result = AlignIcp2d(source, w.points_world_m, Rigid2d(), Icp2dOptions{});
  ASSERT_TRUE(result.ok()) << result.status().message();
  EXPECT_TRUE(result->converged);
  ExpectNear(result->T_target_source, T_target_source, 0.03, 0.1);
  EXPECT_GT(result->inlier_fraction, 0.99);
  EXPECT_EQ(AlignIcp2d({{0, 0}, {1, 0}}, w.points_world_m, Rigid2d(), Icp2dOptions{}).status().code(),
            StatusCode::kInvalidArgument);
  Icp2dOptions bad;
  bad.max_correspondence_m = -1.0;
  const auto refused = AlignIcp2d(source, w.points_world_m, Rigid2d(), bad);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("max_correspondence_m"), std::string::npos);
}

TEST(SubmapPointsTest, OccupiedCellsAndDecimation) {
  ProbabilityGridOptions o;
  o.resolution_m = 0.5;
  ProbabilityGrid grid(o);
  grid.AddLogOdds(grid.CellOf({1.2, 1.2}), 2.0f);   // p = 0.88
  grid.AddLogOdds(grid.CellOf({3.2, 1.2}), -2.0f);  // free
  grid.AddLogOdds(grid.CellOf({5.2, 1.2}), 0.1f);   // p = 0.52
  const auto points = OccupiedCellCenters(grid, 0.6);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_NEAR(points[0].x(), 1.25, 1e-9);
  EXPECT_NEAR(points[0].y(), 1.25, 1e-9);

  std::vector<Eigen::Vector2d> dense;
  for (int i = 0; i < 100; ++i) dense.push_back({0.01 * i, 0.0});  // 1 m of points
  EXPECT_EQ(DecimatePoints(dense, 0.25, 0).size(), 4u);
  EXPECT_EQ(DecimatePoints(dense, 0.01, 10).size(), 10u);
  EXPECT_NEAR(DecimatePoints(dense, 2.0, 0).front().x(), 0.495, 1e-9);  // the mean of its voxel
}

}  // namespace
}  // namespace fleetslam
