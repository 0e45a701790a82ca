#include "client/merges_file.h"

#include <gtest/gtest.h>

namespace fleetslam {
namespace {

TEST(MergesFileTest, ReadsTheRunsMerges) {
  const StatusOr<MergesFile> m = ParseMergesFile(R"({"map_id": "default", "vehicles": [
      {"vehicle_id": "carmen-intel-0", "merged": true, "method": "root", "merged_at_data_s": 0, "attempts": 0},
      {"vehicle_id": "carmen-intel-1", "merged": true, "method": "place_recognition", "merged_at_data_s": 41.3,
       "attempts": 12, "mean_attempt_ms": 85.2, "max_attempt_ms": 140.0,
       "T_map_vehicle_frame": {"x_m": 1.0, "y_m": 2.0, "yaw_rad": 0.3},
       "covariance": [1, 0, 0, 0, 1, 0, 0, 0, 0.01]},
      {"vehicle_id": "carmen-intel-2", "merged": false, "method": "none", "merged_at_data_s": null, "attempts": 30,
       "mean_attempt_ms": 90.0, "max_attempt_ms": 150.0, "T_map_vehicle_frame": null}]})", "merges.json");
  ASSERT_TRUE(m.ok()) << m.status().message();
  EXPECT_EQ(m->map_id, "default");
  ASSERT_EQ(m->vehicles.size(), 3u);
  const VehicleMergeRecord& root = m->vehicles.at("carmen-intel-0");
  EXPECT_TRUE(root.state.merged);
  EXPECT_EQ(root.state.method, "root");
  EXPECT_EQ(root.state.merged_at_data_s, std::optional<double>(0.0));
  EXPECT_FALSE(root.state.mean_attempt_ms.has_value());
  const VehicleMergeRecord& placed = m->vehicles.at("carmen-intel-1");
  EXPECT_EQ(placed.state.attempts, 12);
  EXPECT_EQ(placed.state.mean_attempt_ms, std::optional<double>(85.2));
  EXPECT_EQ(placed.state.max_attempt_ms, std::optional<double>(140.0));
  ASSERT_TRUE(placed.T_map_vehicle_frame.has_value());
  EXPECT_DOUBLE_EQ(placed.T_map_vehicle_frame->y_m(), 2.0);
  EXPECT_DOUBLE_EQ(placed.T_map_vehicle_frame->yaw_rad(), 0.3);
  ASSERT_TRUE(placed.covariance.has_value());
  EXPECT_DOUBLE_EQ((*placed.covariance)[8], 0.01);
  const VehicleMergeRecord& none = m->vehicles.at("carmen-intel-2");
  EXPECT_FALSE(none.state.merged);
  EXPECT_FALSE(none.state.merged_at_data_s.has_value());
  EXPECT_FALSE(none.T_map_vehicle_frame.has_value());
}

TEST(MergesFileTest, MalformedFilesNameWhatIsWrong) {
  const auto error = [](const std::string& text) {
    const StatusOr<MergesFile> m = ParseMergesFile(text, "run/merges.json");
    EXPECT_FALSE(m.ok()) << text;
    return m.ok() ? std::string() : m.status().message();
  };
  EXPECT_EQ(error("{\"vehicles\": ["), "run/merges.json: not JSON");
  EXPECT_EQ(error("[]"), "run/merges.json: expected an object {\"map_id\", \"vehicles\": [...]}");
  EXPECT_EQ(error("{\"map_id\": \"default\"}"), "run/merges.json: \"vehicles\" must be a list");
  EXPECT_EQ(error("{\"vehicles\": [{\"merged\": true}]}"),
            "run/merges.json: vehicles[0]: vehicle_id must be a non-empty string");
  EXPECT_EQ(error("{\"vehicles\": [{\"vehicle_id\": \"a\", \"merged\": \"yes\"}]}"),
            "run/merges.json: vehicles[0] (a): merged must be true or false");
  EXPECT_EQ(error("{\"vehicles\": [{\"vehicle_id\": \"a\", \"merged\": true, \"merged_at_data_s\": \"41\"}]}"),
            "run/merges.json: vehicles[0] (a): merged_at_data_s must be a number or null");
  EXPECT_EQ(error("{\"vehicles\": [{\"vehicle_id\": \"a\", \"merged\": true, \"covariance\": [1, 2]}]}"),
            "run/merges.json: vehicles[0] (a): covariance must be a list of 9 numbers");
  EXPECT_EQ(error("{\"vehicles\": [{\"vehicle_id\": \"a\", \"merged\": true, \"T_map_vehicle_frame\": {\"x_m\": 1}}]}"),
            "run/merges.json: vehicles[0] (a): T_map_vehicle_frame must be {\"x_m\", \"y_m\", \"yaw_rad\"} numbers");
  EXPECT_EQ(error("{\"vehicles\": [{\"vehicle_id\": \"a\", \"merged\": true},"
                  " {\"vehicle_id\": \"a\", \"merged\": false}]}"),
            "run/merges.json: vehicles[1] (a) is listed twice");
  EXPECT_EQ(ReadMergesFile("/nonexistent/merges.json").status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace fleetslam
