// Streams do not cost a thread (docs/performance.md): Ingest and Subscribe are gRPC callback reactors, so a
// server with server.grpc_threads: 4 holds many more open streams than that, and answers unary calls meanwhile.
// With the synchronous API the streams beyond the few threads were refused "Server Threadpool Exhausted".
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <thread>

#include "api/translate.h"
#include "client/fleet_client.h"
#include "tests/server_process.h"
#include "tools/sim/default_rig.h"

namespace fleetslam {
namespace {

constexpr int kStreams = 40;
constexpr int kSubscribers = 8;
constexpr uint64_t kMessages = 100;  // per stream: three acks of server.ack_every (32) and the final one

TEST(ManyStreamsE2eTest, FarMoreOpenStreamsThanGrpcThreadsAreServedAndAcknowledged) {
  const std::string dir = testing::MakeTempDir(), config = dir + "/threads.yaml";
  std::ofstream(config) << "server:\n  grpc_threads: 4\n";
  testing::ServerProcess server(config);  // durable store on: every ack waits for its commit
  ASSERT_TRUE(server.ready());
  auto client = FleetClient::Connect(server.address(), std::chrono::seconds(5));
  ASSERT_TRUE(client.ok()) << client.status().ToString();
  for (int i = 0; i < kStreams; ++i) {
    v1::RegisterVehicleRequest r;
    *r.mutable_vehicle() = ToProto(sim::DefaultCarRig("car-" + std::to_string(i)));
    const auto registered = (*client)->RegisterVehicle(r);
    ASSERT_TRUE(registered.ok()) << registered.status().ToString();
  }

  // Subscribers first, held open throughout.
  std::vector<std::unique_ptr<grpc::ClientContext>> sub_contexts;
  std::vector<std::unique_ptr<grpc::ClientReader<v1::Update>>> subscriptions;
  for (int i = 0; i < kSubscribers; ++i) {
    sub_contexts.push_back(std::make_unique<grpc::ClientContext>());
    sub_contexts.back()->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
    v1::SubscribeRequest request;
    request.add_kinds(v1::UPDATE_KIND_POSE);
    subscriptions.push_back((*client)->stub()->Subscribe(sub_contexts.back().get(), request));
    subscriptions.back()->WaitForInitialMetadata();
  }

  // Every stream sends its messages, then waits until all are open before it half-closes.
  std::atomic<int> sent_all{0};
  std::atomic<bool> release{false};
  std::vector<grpc::Status> statuses(kStreams);
  std::vector<v1::IngestAck> finals(kStreams);
  std::vector<std::thread> threads;
  for (int i = 0; i < kStreams; ++i) {
    threads.emplace_back([&, i] {
      grpc::ClientContext context;
      context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
      auto stream = (*client)->stub()->Ingest(&context);
      v1::IngestRequest open;
      open.mutable_open()->set_vehicle_id("car-" + std::to_string(i));
      stream->Write(open);
      for (uint64_t seq = 1; seq <= kMessages; ++seq) {
        v1::IngestRequest m;
        m.mutable_message()->set_seq(seq);
        m.mutable_message()->set_stamp_ns(static_cast<int64_t>(seq) * 10'000'000);
        m.mutable_message()->mutable_wheel_speed()->set_speed_mps(5.0);
        if (!stream->Write(m)) break;
      }
      ++sent_all;
      while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      stream->WritesDone();
      v1::IngestResponse r;
      while (stream->Read(&r)) {
        if (r.ack().final()) finals[i] = r.ack();
      }
      statuses[i] = stream->Finish();
    });
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (sent_all < kStreams && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(sent_all, kStreams);
  // While everything is open, a unary call is answered and counts the open streams.
  const auto status = (*client)->GetStatus();
  ASSERT_TRUE(status.ok()) << status.status().ToString();
  EXPECT_EQ(status->security().open_streams(), static_cast<uint64_t>(kStreams));
  release = true;
  for (auto& t : threads) t.join();
  for (int i = 0; i < kStreams; ++i) {
    EXPECT_TRUE(statuses[i].ok()) << "car-" << i << ": " << statuses[i].error_message();
    EXPECT_EQ(finals[i].last_processed_seq(), kMessages) << "car-" << i;
    EXPECT_EQ(finals[i].last_stored_seq(), kMessages) << "car-" << i << ": the final ack reports it durable";
  }

  // Every subscriber saw pose updates, and ends cleanly when it cancels.
  for (int i = 0; i < kSubscribers; ++i) {
    v1::Update update;
    EXPECT_TRUE(subscriptions[i]->Read(&update)) << "subscriber " << i;
    EXPECT_TRUE(update.has_pose());
    sub_contexts[i]->TryCancel();
    subscriptions[i]->Finish();
  }
}

// A server shutting down ends open subscriptions with UNAVAILABLE (no thread was polling them).
TEST(ManyStreamsE2eTest, ShutdownEndsOpenSubscriptionsWithUnavailable) {
  testing::ServerProcess server;
  ASSERT_TRUE(server.ready());
  auto client = FleetClient::Connect(server.address(), std::chrono::seconds(5));
  ASSERT_TRUE(client.ok());
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  auto updates = (*client)->stub()->Subscribe(&context, v1::SubscribeRequest());
  updates->WaitForInitialMetadata();
  std::thread stopper([&] { EXPECT_EQ(server.Terminate(), 0); });
  v1::Update update;
  while (updates->Read(&update)) {}
  const grpc::Status ended = updates->Finish();
  stopper.join();
  EXPECT_EQ(ended.error_code(), grpc::StatusCode::UNAVAILABLE) << ended.error_message();
}

}  // namespace
}  // namespace fleetslam
