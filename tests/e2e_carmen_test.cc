// The Intel Research Lab laser log (../shared/data/carmen, issue "SLAM core", real data 2): `dataset carmen`,
// `run` with the laser profile (config/server-laser2d.yaml) and `eval trajectory` must give a relative error
// below 0.05 m and 1 degree against the reference poses, with noise-free (seed 0) and drifting (seed 1)
// odometry. Label `slow`: needs ../shared/data, skips without it (fails under CI=true); about 20 s.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/common/testing/shared_data.h"
#include "tests/server_process.h"

namespace fleetslam {
namespace {

using testing::RunCli;

class CarmenE2eTest : public ::testing::TestWithParam<int> {};

TEST_P(CarmenE2eTest, IntelWithTheLaserProfileMeetsTheRelativeErrorTarget) {
  const std::string intel = testing::SharedDataPath("carmen/intel-corrected.log.gz");
  FLEETSLAM_REQUIRE_SHARED_DATA(intel);
  const std::string dir = testing::MakeTempDir();
  const std::string seed = std::to_string(GetParam());
  const auto convert = RunCli({"dataset", "carmen", intel, "-o", dir + "/intel.log", "--reference", dir + "/intel.tum",
                               "--odom-noise", seed});
  ASSERT_EQ(convert.exit_code, 0) << convert.out;
  const auto run = RunCli({"run", dir + "/intel.log", "--config", "config/server-laser2d.yaml", "--out", dir + "/run"});
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const auto eval = RunCli({"eval", "trajectory", "--reference", dir + "/intel.tum", "--estimate",
                            dir + "/run/trajectory_carmen-intel.tum", "--json"});
  ASSERT_EQ(eval.exit_code, 0) << eval.out;
  const auto e = nlohmann::json::parse(eval.out);
  EXPECT_EQ(e["matched_poses"].get<int>(), 910);
  EXPECT_LT(e["rpe_trans_m"].get<double>(), 0.05) << eval.out;
  EXPECT_LT(e["rpe_rot_deg"].get<double>(), 1.0) << eval.out;
}

INSTANTIATE_TEST_SUITE_P(OdometrySeeds, CarmenE2eTest, ::testing::Values(0, 1));

}  // namespace
}  // namespace fleetslam
