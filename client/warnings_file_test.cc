#include "client/warnings_file.h"

#include <gtest/gtest.h>

#include "core/eval/warnings_file.h"

namespace fleetslam {
namespace {

WarningEvent Event(const std::string& ego, int64_t stamp_ns) {
  WarningEvent e;
  e.ego_vehicle_id = ego;
  e.stamp_ns = stamp_ns;
  MergedObject hidden;
  hidden.source_vehicle_id = "truck";
  hidden.object_id = 4;
  hidden.T_ego_object = Rigid2d({32.0, -0.5}, 0.0);
  MergedObject truck;
  truck.source_vehicle_id = "truck";
  truck.is_vehicle = true;
  truck.T_ego_object = Rigid2d({15.0, 0.2}, 0.0);
  e.cooperative.objects = {truck, hidden};
  CollisionWarning w;  // the hidden car first: soonest
  w.object_index = 1;
  w.source_vehicle_id = "truck";
  w.object_id = 4;
  w.gap_m = 29.0;
  w.closing_speed_mps = 15.0;
  w.time_to_collision_s = 29.0 / 15.0;
  w.safe_gap_m = 71.25;
  w.level = WarningLevel::kWarning;
  w.occluded_from_ego = true;
  CollisionWarning t;
  t.object_index = 0;
  t.source_vehicle_id = "truck";
  t.gap_m = 12.0;
  t.level = WarningLevel::kNone;  // not closing: no TTC
  e.cooperative.warnings = {w, t};
  e.own_sensors.objects = {truck};
  t.object_index = 0;
  e.own_sensors.warnings = {t};
  return e;
}

TEST(WarningsFileTest, WritesEveryAssessmentOfEachEgoWithTheObjectsPlaced) {
  WarningsFile file;
  file.Add(Event("car", 1000));
  file.Add(Event("car", 1000));  // no new data since: not kept twice
  file.Add(Event("car", 2000));
  file.Add(Event("bus", 1500));
  EXPECT_EQ(file.size(), 3u);
  MergedViewOptions options;
  options.warning_interval_s = 0.2;
  const nlohmann::json j = file.ToJson(options);
  EXPECT_DOUBLE_EQ(j["interval_s"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(j["ttc_warning_s"].get<double>(), options.warnings.ttc_warning_s);
  EXPECT_DOUBLE_EQ(j["ttc_caution_s"].get<double>(), options.warnings.ttc_caution_s);
  ASSERT_EQ(j["vehicles"]["car"].size(), 2u);
  ASSERT_EQ(j["vehicles"]["bus"].size(), 1u);
  const nlohmann::json& r = j["vehicles"]["car"][1];
  EXPECT_EQ(r["stamp_ns"].get<int64_t>(), 2000);
  ASSERT_EQ(r["cooperative"].size(), 2u);
  const nlohmann::json& w = r["cooperative"][0];
  EXPECT_EQ(w["level"], "warning");
  EXPECT_EQ(w["source_vehicle_id"], "truck");
  EXPECT_EQ(w["object_id"].get<uint64_t>(), 4u);
  EXPECT_FALSE(w["is_vehicle"].get<bool>());
  EXPECT_TRUE(w["occluded_from_ego"].get<bool>());
  EXPECT_DOUBLE_EQ(w["gap_m"].get<double>(), 29.0);
  EXPECT_DOUBLE_EQ(w["closing_speed_mps"].get<double>(), 15.0);
  EXPECT_DOUBLE_EQ(w["ttc_s"].get<double>(), 29.0 / 15.0);
  EXPECT_DOUBLE_EQ(w["safe_gap_m"].get<double>(), 71.25);
  EXPECT_DOUBLE_EQ(w["x_m"].get<double>(), 32.0);  // the object the warning names, not the first object
  EXPECT_DOUBLE_EQ(w["y_m"].get<double>(), -0.5);
  EXPECT_TRUE(r["cooperative"][1]["ttc_s"].is_null());
  EXPECT_TRUE(r["cooperative"][1]["is_vehicle"].get<bool>());
  ASSERT_EQ(r["own_sensors"].size(), 1u);
  EXPECT_EQ(r["own_sensors"][0]["level"], "none");
}

TEST(WarningsFileTest, WhatRunWritesIsWhatEvalWarningsReads) {
  WarningsFile file;
  file.Add(Event("car", 1000));
  file.Add(Event("car", 2000));
  const auto log = ParseWarningsFile(file.ToJson(MergedViewOptions{}).dump(), "warnings.json");
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  ASSERT_EQ(log->vehicles.at("car").size(), 2u);
  const WarningRecord& r = log->vehicles.at("car")[1];
  EXPECT_EQ(r.stamp_ns, 2000);
  ASSERT_EQ(r.cooperative.size(), 2u);
  EXPECT_EQ(r.cooperative[0].level, WarningEntryLevel::kWarning);
  EXPECT_EQ(r.cooperative[0].object_id, 4u);
  EXPECT_TRUE(r.cooperative[0].occluded_from_ego);
  ASSERT_TRUE(r.cooperative[0].ttc_s.has_value());
  EXPECT_DOUBLE_EQ(*r.cooperative[0].ttc_s, 29.0 / 15.0);
  EXPECT_DOUBLE_EQ(r.cooperative[0].x_m, 32.0);
  EXPECT_FALSE(r.cooperative[1].ttc_s.has_value());
  EXPECT_TRUE(r.cooperative[1].is_vehicle);
  ASSERT_EQ(r.own_sensors.size(), 1u);
  EXPECT_EQ(r.own_sensors[0].level, WarningEntryLevel::kNone);
  EXPECT_DOUBLE_EQ(log->interval_s, MergedViewOptions{}.warning_interval_s);
}

}  // namespace
}  // namespace fleetslam
