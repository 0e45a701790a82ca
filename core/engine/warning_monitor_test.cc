#include "core/engine/warning_monitor.h"

#include <gtest/gtest.h>

namespace fleetslam {
namespace {

constexpr int64_t kMs = 1000000;

WarningEvent Event(const std::string& ego, std::vector<std::pair<uint64_t, WarningLevel>> warnings) {
  WarningEvent e;
  e.ego_vehicle_id = ego;
  for (const auto& [id, level] : warnings) {
    CollisionWarning w;
    w.source_vehicle_id = "truck";
    w.object_id = id;
    w.level = level;
    e.cooperative.warnings.push_back(w);
  }
  return e;
}

TEST(WarningMonitorTest, AssessesEachVehicleOnceAnIntervalOfItsDataTime) {
  WarningMonitor monitor(0.1);
  EXPECT_TRUE(monitor.Due("car", 1000 * kMs));  // the first pose
  EXPECT_FALSE(monitor.Due("car", 1050 * kMs));
  EXPECT_FALSE(monitor.Due("car", 1099 * kMs));
  EXPECT_TRUE(monitor.Due("bus", 1099 * kMs));  // vehicles are independent
  EXPECT_TRUE(monitor.Due("car", 1100 * kMs));
  EXPECT_FALSE(monitor.Due("car", 1199 * kMs));  // the interval counts from the last due stamp
  EXPECT_TRUE(monitor.Due("car", 1250 * kMs));
  monitor.Forget("car");
  EXPECT_TRUE(monitor.Due("car", 1260 * kMs));
}

TEST(WarningMonitorTest, AChangeIsAWarningThatArisesChangesLevelOrClears) {
  WarningMonitor monitor(0.1);
  WarningEvent quiet = Event("car", {{7, WarningLevel::kNone}});
  monitor.MarkChange(&quiet);
  EXPECT_FALSE(quiet.changed) << "an object ahead with nothing due is no warning";

  WarningEvent caution = Event("car", {{7, WarningLevel::kCaution}});
  monitor.MarkChange(&caution);
  EXPECT_TRUE(caution.changed);
  WarningEvent same = Event("car", {{7, WarningLevel::kCaution}});
  monitor.MarkChange(&same);
  EXPECT_FALSE(same.changed);

  WarningEvent other_ego = Event("bus", {{7, WarningLevel::kCaution}});
  monitor.MarkChange(&other_ego);
  EXPECT_TRUE(other_ego.changed) << "each ego compares with its own previous event";

  WarningEvent warning = Event("car", {{7, WarningLevel::kWarning}});
  monitor.MarkChange(&warning);
  EXPECT_TRUE(warning.changed);
  WarningEvent second = Event("car", {{7, WarningLevel::kWarning}, {9, WarningLevel::kCaution}});
  monitor.MarkChange(&second);
  EXPECT_TRUE(second.changed);
  WarningEvent clear = Event("car", {{7, WarningLevel::kNone}});
  monitor.MarkChange(&clear);
  EXPECT_TRUE(clear.changed);
  WarningEvent still_clear = Event("car", {});
  monitor.MarkChange(&still_clear);
  EXPECT_FALSE(still_clear.changed);
}

}  // namespace
}  // namespace fleetslam
