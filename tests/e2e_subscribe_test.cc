// Subscribe against the real server: pose updates arrive for the vehicles asked for, in processing order.
#include <gtest/gtest.h>

#include <thread>

#include "api/translate.h"
#include "client/fleet_client.h"
#include "tests/server_process.h"
#include "tools/sim/default_rig.h"

namespace fleetslam {
namespace {

TEST(SubscribeE2eTest, PoseUpdatesFollowIngestedOdometry) {
  testing::ServerProcess server;
  ASSERT_TRUE(server.ready());
  auto client = FleetClient::Connect(server.address(), std::chrono::seconds(5));
  ASSERT_TRUE(client.ok());
  for (const char* id : {"watched", "other"}) {
    v1::RegisterVehicleRequest r;
    *r.mutable_vehicle() = ToProto(sim::DefaultCarRig(id));
    ASSERT_TRUE((*client)->RegisterVehicle(r).ok());
  }

  grpc::ClientContext sub_context;
  sub_context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  v1::SubscribeRequest request;
  request.add_vehicle_ids("watched");
  request.add_kinds(v1::UPDATE_KIND_POSE);
  auto updates = (*client)->stub()->Subscribe(&sub_context, request);
  updates->WaitForInitialMetadata();  // the subscription is live from here on

  for (const char* id : {"other", "watched"}) {
    grpc::ClientContext context;
    auto stream = (*client)->stub()->Ingest(&context);
    v1::IngestRequest open;
    open.mutable_open()->set_vehicle_id(id);
    ASSERT_TRUE(stream->Write(open));
    for (uint64_t seq = 1; seq <= 20; ++seq) {
      v1::IngestRequest m;
      m.mutable_message()->set_seq(seq);
      m.mutable_message()->set_stamp_ns(static_cast<int64_t>(seq) * 100'000'000);
      m.mutable_message()->mutable_wheel_speed()->set_speed_mps(10.0);
      ASSERT_TRUE(stream->Write(m));
    }
    stream->WritesDone();
    v1::IngestResponse r;
    while (stream->Read(&r)) {}
    ASSERT_TRUE(stream->Finish().ok());
  }

  uint64_t last_seq = 0;
  v1::Update update;
  while (last_seq < 20 && updates->Read(&update)) {
    ASSERT_TRUE(update.has_pose());
    EXPECT_EQ(update.pose().vehicle_id(), "watched");
    EXPECT_GT(update.pose().last_processed_seq(), last_seq);
    last_seq = update.pose().last_processed_seq();
  }
  EXPECT_EQ(last_seq, 20u);
  // 10 m/s for 1.9 s (stamps 0.1 s .. 2.0 s), as the EKF fuses it from the first message on.
  EXPECT_NEAR(update.pose().t_world_vehicle().x_m(), 19.0, 0.05);
  sub_context.TryCancel();
  updates->Finish();
}

}  // namespace
}  // namespace fleetslam
