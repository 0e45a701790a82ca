#include "core/eval/boundary_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fleetslam {
namespace {

Polyline Line(double y, double x0, double x1) { return {{x0, y}, {x1, y}}; }

TEST(BoundaryMetricsTest, PerfectDetectionScoresOne) {
  const BoundaryFrame f{Rigid2d(), {Line(3.5, -50, 50), Line(-3.5, -50, 50)}, {Line(3.5, -50, 50), Line(-3.5, -50, 50)}};
  const auto m = EvaluateBoundaries({f, f}, {});
  ASSERT_TRUE(m.ok());
  EXPECT_DOUBLE_EQ(m->f_score, 1.0);
  EXPECT_DOUBLE_EQ(m->detection_rate, 1.0);
  EXPECT_DOUBLE_EQ(m->tpr, 1.0);
  EXPECT_DOUBLE_EQ(m->fpr, 0.0);
}

TEST(BoundaryMetricsTest, MissingOneSideHalvesRecallAndOnlyCountsWithin30m) {
  const BoundaryFrame f{Rigid2d(), {Line(3.5, -50, 50)}, {Line(3.5, -50, 50), Line(-3.5, -50, 50)}};
  const auto m = EvaluateBoundaries({f}, {});
  EXPECT_DOUBLE_EQ(m->precision, 1.0);
  EXPECT_NEAR(m->recall, 0.5, 0.01);
  EXPECT_EQ(m->frames_correct, 0u);  // F = 0.67 < 0.8
  // A boundary 40 m away is out of range on both sides: nothing to score, nothing wrong.
  const BoundaryFrame far{Rigid2d(), {Line(40.0, -50, 50)}, {Line(3.5, -50, 50)}};
  const auto mf = EvaluateBoundaries({far}, {});
  EXPECT_DOUBLE_EQ(mf->recall, 0.0);
  EXPECT_DOUBLE_EQ(mf->fpr, 0.0);
}

TEST(BoundaryMetricsTest, OffsetWithinToleranceAndPseudoFrames) {
  const BoundaryFrame shifted{Rigid2d(), {Line(3.8, -20, 20)}, {Line(3.5, -20, 20)}};
  EXPECT_GT(EvaluateBoundaries({shifted}, {})->f_score, 0.95);
  BoundaryMetricsOptions strict;
  strict.tolerance_m = 0.0;
  EXPECT_DOUBLE_EQ(EvaluateBoundaries({shifted}, strict)->f_score, 0.0);
  // A frame with a detection where there is no road counts against the detection rate.
  const BoundaryFrame good{Rigid2d(), {Line(3.5, -20, 20)}, {Line(3.5, -20, 20)}};
  const BoundaryFrame pseudo{Rigid2d(), {Line(3.5, -20, 20)}, {}};
  const auto m = EvaluateBoundaries({good, pseudo}, {});
  EXPECT_EQ(m->frames_pseudo, 1u);
  EXPECT_DOUBLE_EQ(m->detection_rate, 0.5);
  EXPECT_DOUBLE_EQ(m->fpr, 1.0);  // as many false cells as true ones
}

TEST(BoundaryMetricsTest, RegionsShowWhereAlongTheVehicleAndOnWhichSideItFails) {
  // The vehicle at (100, 0) heading +y: its left is -x. The left estimate is right behind it and 1 m off
  // ahead of it (beyond the tolerance); the right one is missing.
  const Rigid2d T_world_vehicle({100.0, 0.0}, M_PI / 2);
  const BoundaryFrame f{T_world_vehicle,
                        {{{96.5, -30.0}, {96.5, 0.0}}, {{95.5, 0.0}, {95.5, 30.0}}},
                        {{{96.5, -30.0}, {96.5, 30.0}}, {{103.5, -30.0}, {103.5, 30.0}}}};
  const auto m = EvaluateBoundaries({f}, {});
  ASSERT_TRUE(m.ok());
  ASSERT_EQ(m->regions.size(), 12u);  // 6 stretches of 10 m per side
  for (const auto& r : m->regions) {
    SCOPED_TRACE(::testing::Message() << (r.left ? "left " : "right ") << r.x_min_m);
    EXPECT_DOUBLE_EQ(r.x_max_m - r.x_min_m, 10.0);
    EXPECT_GT(r.reference, 0u);
    if (!r.left) {
      EXPECT_EQ(r.estimated, 0u);
      EXPECT_DOUBLE_EQ(r.recall(), 0.0);
    } else if (r.x_max_m <= 0.0) {
      EXPECT_DOUBLE_EQ(r.precision(), 1.0);
      EXPECT_DOUBLE_EQ(r.recall(), 1.0);
    } else if (r.x_min_m >= 10.0) {
      EXPECT_DOUBLE_EQ(r.precision(), 0.0);
      EXPECT_DOUBLE_EQ(r.recall(), 0.0);
    }
  }
  std::size_t reference = 0, matched = 0;
  for (const auto& r : m->regions) {
    reference += r.reference;
    matched += r.reference_matched;
  }
  EXPECT_DOUBLE_EQ(static_cast<double>(matched) / static_cast<double>(reference), m->recall);
}

// A dual carriageway along x like the simulator's highway: each carriageway 14.75 m wide, its centre 9.375 m
// from the axis, driven in opposite directions; the physical boundaries are the median rails (+-0.6 m) and the
// outer guardrails (+-17.75 m); road 0 is the south (eastbound) carriageway.
struct DualCarriageway {
  std::vector<RoadCentreline> roads{{"eastbound", {{0.0, -9.375}, {100.0, -9.375}, {200.0, -9.375}}, 14.75, false},
                                    {"westbound", {{200.0, 9.375}, {100.0, 9.375}, {0.0, 9.375}}, 14.75, false}};
  std::vector<Polyline> boundaries{Line(-0.6, 0, 200), Line(-17.75, 0, 200), Line(0.6, 200, 0), Line(17.75, 200, 0)};
  std::vector<std::size_t> boundary_roads{0, 0, 1, 1};
};

TEST(OwnRoadTest, RoadsAtPicksTheCarriagewayDrivenNotTheOtherOne) {
  const DualCarriageway h;
  EXPECT_EQ(RoadsAt(h.roads, {50.0, -4.875}), (std::vector<std::size_t>{0}));   // eastbound fast lane
  EXPECT_EQ(RoadsAt(h.roads, {50.0, -15.5}), (std::vector<std::size_t>{0}));    // eastbound hard shoulder
  EXPECT_EQ(RoadsAt(h.roads, {150.0, 12.625}), (std::vector<std::size_t>{1}));  // westbound middle lane
  EXPECT_TRUE(RoadsAt(h.roads, {50.0, 0.0}).empty());   // in the median: 9.375 m from both, reach 8.375 m
  EXPECT_TRUE(RoadsAt(h.roads, {50.0, -18.0}).empty());  // beyond the guardrail
  EXPECT_EQ(RoadsAt(h.roads, {50.0, 0.0}, 2.5), (std::vector<std::size_t>{0, 1}));  // a wider margin reaches both
  EXPECT_EQ(RoadsAt(h.roads, {200.5, -9.0}), (std::vector<std::size_t>{0}));  // just past the end of an open road
}

TEST(OwnRoadTest, RoadsAtAtAJunctionAndOnALoop) {
  // A 7 m street along x and a side street from its north edge at x = 100 going north.
  const std::vector<RoadCentreline> roads{{"street", {{0.0, 0.0}, {200.0, 0.0}}, 7.0, false},
                                          {"side", {{100.0, 3.5}, {100.0, 100.0}}, 7.0, false}};
  EXPECT_EQ(RoadsAt(roads, {100.0, -1.75}), (std::vector<std::size_t>{0}));  // passing the mouth in the right lane
  EXPECT_EQ(RoadsAt(roads, {98.25, 20.0}), (std::vector<std::size_t>{1}));   // up the side street
  EXPECT_EQ(RoadsAt(roads, {100.0, 3.0}), (std::vector<std::size_t>{0, 1}));  // turning in
  // A closed square loop sampled without its last point: the closing side counts.
  const std::vector<RoadCentreline> loop{{"loop", {{0.0, 0.0}, {50.0, 0.0}, {50.0, 50.0}, {0.0, 50.0}}, 7.0, true}};
  EXPECT_EQ(RoadsAt(loop, {1.0, 25.0}), (std::vector<std::size_t>{0}));
  EXPECT_TRUE(RoadsAt(loop, {25.0, 25.0}).empty());
}

TEST(OwnRoadTest, LinesOfRoadsAndTheFallbackForOldTruthFiles) {
  const DualCarriageway h;
  const auto own = LinesOfRoads(h.boundaries, h.boundary_roads, {0});
  ASSERT_EQ(own.size(), 2u);
  EXPECT_DOUBLE_EQ(own[0][0].y(), -0.6);
  EXPECT_DOUBLE_EQ(own[1][0].y(), -17.75);
  EXPECT_TRUE(LinesOfRoads(h.boundaries, h.boundary_roads, {}).empty());  // off every road: nothing to find
  EXPECT_EQ(LinesOfRoads(h.boundaries, {}, {0}).size(), 4u);  // no road_boundary_roads: every boundary
}

TEST(OwnRoadTest, APerfectDetectorOfItsOwnCarriagewayScoresOneOnlyAgainstItsOwnRoad) {
  const DualCarriageway h;
  const Rigid2d pose({50.0, -8.625}, 0.0);  // eastbound middle lane
  const std::vector<Polyline> detected{Line(-0.6, 0, 200), Line(-17.75, 0, 200)};
  const BoundaryFrame own{pose, detected, LinesOfRoads(h.boundaries, h.boundary_roads, RoadsAt(h.roads, pose.translation()))};
  const auto m = EvaluateBoundaries({own}, {});
  ASSERT_TRUE(m.ok());
  EXPECT_DOUBLE_EQ(m->f_score, 1.0);
  // Scored against every boundary within 30 m, the opposite carriageway's rails count as missed.
  const BoundaryFrame all{pose, detected, h.boundaries};
  EXPECT_LT(EvaluateBoundaries({all}, {})->recall, 0.7);
}

}  // namespace
}  // namespace fleetslam
