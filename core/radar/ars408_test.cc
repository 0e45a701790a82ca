#include "core/radar/ars408.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace fleetslam {
namespace ars408 {
namespace {

TEST(Ars408Test, Seed000KeepSetsAreExactlyThePaperChoice) {
  const StateSet ambig = Seed000AmbigKeepSet();
  for (uint32_t code = 0; code < 8; ++code) {
    EXPECT_EQ(ambig.Contains(code), code == 3 || code == 4) << ClusterAmbigStateName(code);
  }
  const StateSet invalid = Seed000InvalidKeepSet();
  for (uint32_t code = 0; code < 0x12; ++code) {
    const bool expected = code == 0x00 || code == 0x04 || code == 0x0B || code == 0x10;
    EXPECT_EQ(invalid.Contains(code), expected) << ClusterInvalidStateName(code);
  }
  EXPECT_FALSE(invalid.Contains(64));  // out of range is never kept
}

TEST(Ars408Test, NamesMatchTheSensorDocumentation) {
  EXPECT_EQ(std::string(ClusterAmbigStateName(4)), "stationary candidates");
  EXPECT_EQ(std::string(ClusterInvalidStateName(0x10)), "valid cluster with high multi-target probability");
  EXPECT_EQ(std::string(ClusterInvalidStateName(0x0E)), "invalid cluster because it is a harmonics");
  EXPECT_EQ(std::string(ClusterDynPropName(7)), "stopped");
  EXPECT_EQ(std::string(ClusterInvalidStateName(99)), "unknown");
}

TEST(Ars408Test, RmsTableIsTheGeometricSequenceOfTheSensor) {
  EXPECT_DOUBLE_EQ(QualityRmsFromCode(0), 0.005);
  EXPECT_DOUBLE_EQ(QualityRmsFromCode(0x1E), 10.0);
  for (uint32_t code = 0; code <= 0x1E; ++code) {
    EXPECT_NEAR(QualityRmsFromCode(code), 0.005 * std::pow(2000.0, code / 30.0), 0.004 * QualityRmsFromCode(code) + 1e-3);
  }
  EXPECT_TRUE(std::isnan(QualityRmsFromCode(0x1F)));
}

}  // namespace
}  // namespace ars408
}  // namespace fleetslam
