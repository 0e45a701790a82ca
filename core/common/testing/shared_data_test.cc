#include "core/common/testing/shared_data.h"

#include <gtest/gtest.h>

namespace fleetslam {
namespace {

using testing::DecideSharedData;
using testing::SharedDataDecision;

TEST(SharedDataTest, PresentDataRunsWhereverTheTestRuns) {
  for (const char* ci : {static_cast<const char*>(nullptr), "", "true", "1", "false"}) {
    EXPECT_EQ(DecideSharedData(ci, true), SharedDataDecision::kRun) << (ci ? ci : "unset");
  }
}

TEST(SharedDataTest, MissingDataFailsOnCiAndSkipsElsewhere) {
  EXPECT_EQ(DecideSharedData("true", false), SharedDataDecision::kFail);
  EXPECT_EQ(DecideSharedData("1", false), SharedDataDecision::kFail);
  EXPECT_EQ(DecideSharedData(nullptr, false), SharedDataDecision::kSkip);
  EXPECT_EQ(DecideSharedData("", false), SharedDataDecision::kSkip);
  EXPECT_EQ(DecideSharedData("false", false), SharedDataDecision::kSkip);
  EXPECT_EQ(DecideSharedData("0", false), SharedDataDecision::kSkip);
}

TEST(SharedDataTest, TheRootIsTheOverrideWhenSetElseBesideTheRepository) {
  EXPECT_EQ(testing::SharedDataRootFrom(nullptr), "../shared/data");
  EXPECT_EQ(testing::SharedDataRootFrom(""), "../shared/data");
  EXPECT_EQ(testing::SharedDataRootFrom("/data/fleet"), "/data/fleet");
}

TEST(SharedDataTest, TheMessageNamesTheMissingPathAndWhy) {
  const std::string skip = testing::SharedDataMissingMessage("../nope/scene", SharedDataDecision::kSkip);
  EXPECT_EQ(skip.rfind("../nope/scene not found (/", 0), 0u) << skip;
  EXPECT_NE(skip.find("/nope/scene)"), std::string::npos) << skip;
  EXPECT_NE(skip.find("FLEETSLAM_SHARED_DATA"), std::string::npos) << skip;
  const std::string fail = testing::SharedDataMissingMessage("../nope/scene", SharedDataDecision::kFail);
  EXPECT_NE(fail.find("CI=true"), std::string::npos) << fail;
}

}  // namespace
}  // namespace fleetslam
