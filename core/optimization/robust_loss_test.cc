#include "core/optimization/robust_loss.h"

#include <ceres/loss_function.h>

#include <gtest/gtest.h>

namespace fleetslam {
namespace {

TEST(RobustLossTest, NoneIsThePlainSquaredLoss) { EXPECT_EQ(MakeLossFunction(RobustLossOptions::None()), nullptr); }

TEST(RobustLossTest, HuberIsQuadraticInsideAndLinearOutside) {
  const auto loss = MakeLossFunction(RobustLossOptions::Huber(2.0));
  ASSERT_NE(loss, nullptr);
  double rho[3];
  loss->Evaluate(1.0, rho);  // |r| = 1 sigma < 2: unchanged
  EXPECT_NEAR(rho[0], 1.0, 1e-12);
  loss->Evaluate(100.0, rho);  // |r| = 10 sigmas: 2 * 2 * 10 - 4
  EXPECT_NEAR(rho[0], 36.0, 1e-12);
}

TEST(RobustLossTest, RejectsNonPositiveScales) {
  std::string error;
  EXPECT_FALSE(RobustLossOptions::Cauchy(0.0).IsValid(&error));
  EXPECT_EQ(error.rfind("scale_sigma: ", 0), 0u) << error;
  EXPECT_FALSE(RobustLossOptions::Huber(-1.0).IsValid(nullptr));
  EXPECT_TRUE(RobustLossOptions::None().IsValid(nullptr));
}

}  // namespace
}  // namespace fleetslam
