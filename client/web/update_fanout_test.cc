#include "client/web/update_fanout.h"

#include <gtest/gtest.h>

#include <thread>

namespace fleetslam::web {
namespace {

using std::chrono::milliseconds;

v1::Update Pose(const std::string& vehicle, double x_m, uint64_t seq) {
  v1::Update u;
  u.mutable_pose()->set_vehicle_id(vehicle);
  u.mutable_pose()->mutable_t_world_vehicle()->set_x_m(x_m);
  u.mutable_pose()->set_last_processed_seq(seq);
  return u;
}

v1::Update Map(const std::string& map_id, double min_x, double min_y, double max_x, double max_y, uint64_t version) {
  v1::Update u;
  u.mutable_map()->set_map_id(map_id);
  auto* r = u.mutable_map()->mutable_changed_region();
  r->set_min_x_m(min_x);
  r->set_min_y_m(min_y);
  r->set_max_x_m(max_x);
  r->set_max_y_m(max_y);
  u.mutable_map()->set_map_version(version);
  return u;
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

TEST(UpdateFanoutTest, FirstTheConnectionState) {
  UpdateFanout fanout;
  auto s = fanout.Add();
  const auto text = fanout.Next(s.get(), milliseconds(0));
  ASSERT_TRUE(text.has_value());
  EXPECT_EQ(*text, "event: server\ndata: {\"connected\":false,\"dropped\":0,\"error\":\"connecting\"}\n\n");
  EXPECT_EQ(fanout.Next(s.get(), milliseconds(0)), std::string());  // nothing new
  fanout.SetConnection(true, "");
  EXPECT_EQ(Count(*fanout.Next(s.get(), milliseconds(0)), "\"connected\":true"), 1u);
}

TEST(UpdateFanoutTest, PosesCoalescedToTheLatestPerVehicle) {
  UpdateFanout fanout;
  auto s = fanout.Add();
  (void)fanout.Next(s.get(), milliseconds(0));
  for (uint64_t seq = 1; seq <= 100; ++seq) fanout.Publish(Pose("car-a", static_cast<double>(seq), seq));
  fanout.Publish(Pose("car-b", -1.0, 7));
  const std::string text = *fanout.Next(s.get(), milliseconds(0));
  EXPECT_EQ(Count(text, "event: pose\n"), 2u) << text;
  EXPECT_NE(text.find("\"last_processed_seq\":100"), std::string::npos) << text;
  EXPECT_EQ(text.find("\"last_processed_seq\":99,"), std::string::npos) << text;
  EXPECT_NE(text.find("\"vehicle_id\":\"car-b\""), std::string::npos) << text;
}

TEST(UpdateFanoutTest, MapRegionsUnitedPerMap) {
  UpdateFanout fanout;
  auto s = fanout.Add();
  (void)fanout.Next(s.get(), milliseconds(0));
  fanout.Publish(Map("default", 0, 0, 10, 10, 3));
  fanout.Publish(Map("default", -5, 2, 4, 20, 4));
  fanout.Publish(Map("other", 1, 1, 2, 2, 1));
  const std::string text = *fanout.Next(s.get(), milliseconds(0));
  EXPECT_EQ(Count(text, "event: map\n"), 2u) << text;
  EXPECT_NE(text.find("{\"map_id\":\"default\",\"map_version\":4,\"max_x_m\":10.0,\"max_y_m\":20.0,\"min_x_m\":-5.0,"
                      "\"min_y_m\":0.0}"),
            std::string::npos)
      << text;
}

TEST(UpdateFanoutTest, EachSubscriberItsOwnPendingSet) {
  UpdateFanout fanout;
  auto a = fanout.Add();
  (void)fanout.Next(a.get(), milliseconds(0));
  fanout.Publish(Pose("car-a", 1.0, 1));
  auto b = fanout.Add();  // after the update: gets only the connection state
  EXPECT_EQ(Count(*fanout.Next(a.get(), milliseconds(0)), "event: pose"), 1u);
  EXPECT_EQ(Count(*fanout.Next(b.get(), milliseconds(0)), "event: pose"), 0u);
  EXPECT_EQ(fanout.subscribers(), 2u);
  fanout.Remove(a);
  EXPECT_EQ(fanout.subscribers(), 1u);
}

TEST(UpdateFanoutTest, OtherKindsPassedOnInOrderAndBounded) {
  UpdateFanout fanout(/*max_pending_other=*/2);
  auto s = fanout.Add();
  (void)fanout.Next(s.get(), milliseconds(0));
  for (int k = 0; k < 3; ++k) {
    v1::Update u;  // no kind this page knows: an update of a newer server
    u.set_dropped_before(static_cast<uint64_t>(k));
    fanout.Publish(u);
  }
  const std::string text = *fanout.Next(s.get(), milliseconds(0));
  EXPECT_EQ(Count(text, "event: update\n"), 2u) << text;  // the oldest dropped
  EXPECT_NE(text.find("\"dropped_before\":\"2\""), std::string::npos) << text;
}

TEST(UpdateFanoutTest, NextWakesOnPublishAndEndsOnClose) {
  UpdateFanout fanout;
  auto s = fanout.Add();
  (void)fanout.Next(s.get(), milliseconds(0));
  std::thread publisher([&] { fanout.Publish(Pose("car-a", 1.0, 1)); });
  const auto text = fanout.Next(s.get(), milliseconds(10000));
  publisher.join();
  ASSERT_TRUE(text.has_value());
  EXPECT_EQ(Count(*text, "event: pose"), 1u);
  std::thread closer([&] { fanout.Close(); });
  EXPECT_FALSE(fanout.Next(s.get(), milliseconds(10000)).has_value());
  closer.join();
}

TEST(UpdateFanoutTest, SseEventFormat) { EXPECT_EQ(SseEvent("map", "{}"), "event: map\ndata: {}\n\n"); }

}  // namespace
}  // namespace fleetslam::web
