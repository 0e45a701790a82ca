#include "core/boundaries/band_ransac.h"

#include <gtest/gtest.h>

#include <random>

#include "core/common/testing/invalid_options.h"

namespace fleetslam {
namespace {

TEST(BandRansacTest, OptionsAreValidated) {
  testing::ExpectErrorsNameTheirKeys<BandRansacOptions>({
      FLEETSLAM_SPOIL(cell_m, 0.0),
      FLEETSLAM_SPOIL(band_width_m, -0.6),
      FLEETSLAM_SPOIL(max_slope, 0.0),
      FLEETSLAM_SPOIL(max_pairs, -1),
      FLEETSLAM_SPOIL(max_candidates, 0),
      FLEETSLAM_SPOIL(min_score, -1.0),
      FLEETSLAM_SPOIL(coverage_bin_m, 0.0),
  });
}

TEST(BandRansacTest, FindsARailAmongClutterAndKeepsTheSecondLine) {
  std::vector<Eigen::Vector2d> pts;
  for (double s = 0.0; s < 10.0; s += 0.2) pts.emplace_back(s, 4.0 + 0.12 * s);  // a rail diverging from the path
  for (double s = 0.0; s < 10.0; s += 1.0) pts.emplace_back(s, 9.0);            // a sparser, farther line
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> us(0.0, 10.0), ud(1.0, 15.0);
  for (int i = 0; i < 20; ++i) pts.emplace_back(us(rng), ud(rng));
  const auto c = FindLineCandidates(pts, 0.0, 10.0, 1.0, 15.0, 0.0, BandRansacOptions{});
  ASSERT_GE(c.size(), 2u);
  EXPECT_NEAR(c[0].a, 0.12, 0.02);
  EXPECT_NEAR(c[0].a * 5.0 + c[0].b, 4.6, 0.15);
  EXPECT_GE(c[0].score, 50);
  EXPECT_GT(c[0].coverage, 0.95);
  bool far_line = false;
  for (const auto& x : c) far_line |= std::abs(x.a * 5.0 + x.b - 9.0) < 0.3;
  EXPECT_TRUE(far_line);
}

TEST(BandRansacTest, SteepPairsAreAbandoned) {
  // Points on a line across the road (slope 1): no candidate may take that direction.
  std::vector<Eigen::Vector2d> pts;
  for (double s = 0.0; s < 8.0; s += 0.2) pts.emplace_back(s, 2.0 + s);
  for (const auto& c : FindLineCandidates(pts, 0.0, 10.0, 1.0, 15.0, 0.0, BandRansacOptions{})) {
    EXPECT_LE(std::abs(c.a), BandRansacOptions{}.max_slope + 1e-12);
    EXPECT_LT(c.score, 10);
  }
}

TEST(BandRansacTest, ASinglePostGivesALineWithTheExpectedSlope) {
  const std::vector<Eigen::Vector2d> post{{5.0, 3.0}, {5.2, 3.0}, {5.0, 3.2}};
  const auto c = FindLineCandidates(post, 0.0, 10.0, 1.0, 15.0, 0.02, BandRansacOptions{});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0].a, 0.02, 1e-12);
  EXPECT_NEAR(c[0].coverage, 0.1, 1e-12);
  EXPECT_TRUE(FindLineCandidates({}, 0.0, 10.0, 1.0, 15.0, 0.0, BandRansacOptions{}).empty());
}

}  // namespace
}  // namespace fleetslam
