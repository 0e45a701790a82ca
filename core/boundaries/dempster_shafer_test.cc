#include "core/boundaries/dempster_shafer.h"

#include <gtest/gtest.h>

namespace fleetslam {
namespace {

// Seed 002 Table 2 and eq. (28)-(31): colour (0.6, 0.4, 0) and direction (0.8, 0.1, 0.1).
TEST(DempsterShaferTest, ReproducesSeed002Table2) {
  const BoundaryMass color{0.6, 0.4, 0.0}, direction{0.8, 0.1, 0.1};
  double k = 0.0;
  const BoundaryMass m = Combine(color, direction, &k);
  EXPECT_NEAR(k, 0.38, 1e-12);                      // eq. (28): 0.06 + 0.32
  EXPECT_NEAR(m.boundary, 0.54 / 0.62, 1e-12);      // eq. (29): 0.8710
  EXPECT_NEAR(m.boundary, 0.8710, 5e-5);
  EXPECT_NEAR(m.not_boundary, 0.08 / 0.62, 1e-12);  // eq. (30): 0.1290
  EXPECT_NEAR(m.not_boundary, 0.1290, 5e-5);
  EXPECT_NEAR(m.unknown, 0.0, 1e-12);               // eq. (31)
  EXPECT_EQ(Decide(m), BoundaryDecision::kBoundary);
}

TEST(DempsterShaferTest, CombinationIsCommutativeAndVacuousIsNeutral) {
  const BoundaryMass a{0.5, 0.2, 0.3}, b{0.1, 0.6, 0.3};
  const BoundaryMass ab = Combine(a, b), ba = Combine(b, a);
  EXPECT_NEAR(ab.boundary, ba.boundary, 1e-12);
  EXPECT_NEAR(ab.not_boundary, ba.not_boundary, 1e-12);
  EXPECT_NEAR(ab.boundary + ab.not_boundary + ab.unknown, 1.0, 1e-12);
  const BoundaryMass av = Combine(a, BoundaryMass::Vacuous());
  EXPECT_NEAR(av.boundary, a.boundary, 1e-12);
  EXPECT_NEAR(av.not_boundary, a.not_boundary, 1e-12);
  EXPECT_NEAR(av.unknown, a.unknown, 1e-12);
}

TEST(DempsterShaferTest, TotalConflictIsVacuous) {
  double k = 0.0;
  const BoundaryMass m = Combine(BoundaryMass::Decisive(1.0), BoundaryMass::Decisive(0.0), &k);
  EXPECT_EQ(k, 1.0);
  EXPECT_EQ(Decide(m), BoundaryDecision::kUnknown);
}

TEST(DempsterShaferTest, Table1ColumnShapes) {
  const BoundaryMass hedged = BoundaryMass::Hedged(0.6), decisive = BoundaryMass::Decisive(0.6);
  EXPECT_NEAR(hedged.not_boundary, 0.2, 1e-12);
  EXPECT_NEAR(hedged.unknown, 0.2, 1e-12);
  EXPECT_NEAR(decisive.not_boundary, 0.4, 1e-12);
  EXPECT_EQ(decisive.unknown, 0.0);
  EXPECT_EQ(Decide(BoundaryMass{0.3, 0.5, 0.2}), BoundaryDecision::kNotBoundary);
}

TEST(DempsterShaferTest, TrapezoidSupportFollowsEquation24) {
  EXPECT_EQ(TrapezoidSupport(0.5, 1.0, 3.0), 1.0);
  EXPECT_EQ(TrapezoidSupport(-1.0, 1.0, 3.0), 1.0);
  EXPECT_NEAR(TrapezoidSupport(2.0, 1.0, 3.0), 0.5, 1e-12);
  EXPECT_NEAR(TrapezoidSupport(-2.5, 1.0, 3.0), 0.25, 1e-12);
  EXPECT_EQ(TrapezoidSupport(3.5, 1.0, 3.0), 0.0);
}

}  // namespace
}  // namespace fleetslam
