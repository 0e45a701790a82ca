#include "core/eval/warnings_file.h"

#include <gtest/gtest.h>

namespace fleetslam {
namespace {

constexpr char kEntry[] =
    R"({"level": "warning", "source_vehicle_id": "b", "object_id": 4, "is_vehicle": false, "occluded_from_ego": true,
        "gap_m": 12.5, "closing_speed_mps": 7.0, "ttc_s": 1.8, "safe_gap_m": 19.2, "x_m": 17.0, "y_m": -0.4})";

std::string File(const std::string& entry, const std::string& second_stamp = "1100000000") {
  return R"({"interval_s": 0.1, "ttc_warning_s": 2.0, "ttc_caution_s": 3.0, "extra": 1, "vehicles": {"a": [
      {"stamp_ns": 1000000000, "cooperative": [)" + entry + R"(], "own_sensors": []},
      {"stamp_ns": )" + second_stamp + R"(, "cooperative": [], "own_sensors": [)" + entry + R"(]}]}})";
}

TEST(WarningsFileTest, ReadsEveryField) {
  const auto f = ParseWarningsFile(File(kEntry), "warnings.json");
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  EXPECT_DOUBLE_EQ(f->interval_s, 0.1);
  EXPECT_DOUBLE_EQ(f->ttc_caution_s, 3.0);
  ASSERT_EQ(f->vehicles.at("a").size(), 2u);
  const WarningEntry& e = f->vehicles.at("a")[0].cooperative.at(0);
  EXPECT_EQ(e.level, WarningEntryLevel::kWarning);
  EXPECT_EQ(e.source_vehicle_id, "b");
  EXPECT_EQ(e.object_id, 4u);
  EXPECT_TRUE(e.occluded_from_ego);
  EXPECT_FALSE(e.is_vehicle);
  EXPECT_DOUBLE_EQ(*e.ttc_s, 1.8);
  EXPECT_DOUBLE_EQ(e.safe_gap_m, 19.2);
  EXPECT_DOUBLE_EQ(e.y_m, -0.4);
  EXPECT_EQ(f->vehicles.at("a")[1].own_sensors.size(), 1u);
  std::string not_closing = kEntry;
  not_closing.replace(not_closing.find("1.8"), 3, "null");
  const auto n = ParseWarningsFile(File(not_closing), "w");
  ASSERT_TRUE(n.ok());
  EXPECT_FALSE(n->vehicles.at("a")[0].cooperative[0].ttc_s.has_value());
}

TEST(WarningsFileTest, ErrorsNameThePlace) {
  std::string bad_level = kEntry;
  bad_level.replace(bad_level.find("\"warning\""), 9, "\"alarm\"");
  auto f = ParseWarningsFile(File(bad_level), "run/warnings.json");
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.status().message().find("run/warnings.json.vehicles.a[0].cooperative[0].level"), std::string::npos)
      << f.status().message();
  std::string no_gap = kEntry;
  no_gap.replace(no_gap.find("\"gap_m\": 12.5, "), 15, "");
  f = ParseWarningsFile(File(no_gap), "w");
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.status().message().find("missing \"gap_m\""), std::string::npos) << f.status().message();
  f = ParseWarningsFile(File(kEntry, "1000000000"), "w");
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.status().message().find("w.vehicles.a[1].stamp_ns: not increasing"), std::string::npos);
  EXPECT_FALSE(ParseWarningsFile("{", "w").ok());
  EXPECT_FALSE(ParseWarningsFile(R"({"interval_s": 0, "ttc_warning_s": 2, "ttc_caution_s": 3, "vehicles": {}})", "w").ok());
}

}  // namespace
}  // namespace fleetslam
