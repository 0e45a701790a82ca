// Malformed input against the real server: each bad request gets its documented status and names the field,
// and the session keeps working (the good messages around the bad ones are all processed).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <random>

#include <grpcpp/impl/rpc_method.h>
#include <grpcpp/support/sync_stream.h>
#include <nlohmann/json.hpp>

#include "api/translate.h"
#include "client/fleet_client.h"
#include "tests/server_process.h"
#include "tools/sim/default_rig.h"

namespace fleetslam {
namespace {

using Stream = grpc::ClientReaderWriter<v1::IngestRequest, v1::IngestResponse>;

class MalformedE2eTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string dir = testing::MakeTempDir();
    config_ = new std::string(dir + "/server.yaml");
    std::ofstream(*config_) << "server:\n  ack_every: 1\n  max_message_bytes: 1048576\n";
    server_ = new testing::ServerProcess(*config_);
    ASSERT_TRUE(server_->ready());
  }
  static void TearDownTestSuite() {
    delete server_;
    delete config_;
  }
  void SetUp() override {
    auto c = FleetClient::Connect(server_->address(), std::chrono::seconds(5));
    ASSERT_TRUE(c.ok());
    client_ = std::move(*c);
  }

  void Register(const std::string& id) {
    v1::RegisterVehicleRequest r;
    *r.mutable_vehicle() = ToProto(sim::DefaultCarRig(id));
    ASSERT_TRUE(client_->RegisterVehicle(r).ok());
  }

  static v1::IngestRequest Wheel(uint64_t seq, int64_t stamp_ns, double speed) {
    v1::IngestRequest r;
    r.mutable_message()->set_seq(seq);
    r.mutable_message()->set_stamp_ns(stamp_ns);
    r.mutable_message()->mutable_wheel_speed()->set_speed_mps(speed);
    return r;
  }
  static v1::IngestRequest Scan(uint64_t seq, int64_t stamp_ns, const std::string& sensor, double range_m, double az) {
    v1::IngestRequest r;
    r.mutable_message()->set_seq(seq);
    r.mutable_message()->set_stamp_ns(stamp_ns);
    auto* scan = r.mutable_message()->mutable_radar_scan();
    scan->set_sensor_id(sensor);
    auto* d = scan->add_detections();
    d->set_range_m(range_m);
    d->set_azimuth_rad(az);
    return r;
  }

  static std::string* config_;
  static testing::ServerProcess* server_;
  std::unique_ptr<FleetClient> client_;
};
std::string* MalformedE2eTest::config_ = nullptr;
testing::ServerProcess* MalformedE2eTest::server_ = nullptr;

TEST_F(MalformedE2eTest, EachBadMessageIsRejectedWithItsFieldAndTheSessionGoesOn) {
  Register("bad-input-car");
  grpc::ClientContext context;
  auto stream = client_->stub()->Ingest(&context);
  v1::IngestRequest open;
  open.mutable_open()->set_vehicle_id("bad-input-car");
  ASSERT_TRUE(stream->Write(open));
  v1::IngestResponse response;
  ASSERT_TRUE(stream->Read(&response));
  EXPECT_EQ(response.ack().last_accepted_seq(), 0u);

  const int64_t t0 = 1'000'000'000;
  struct Case {
    v1::IngestRequest request;
    std::string field;  // expected in the rejection message; empty = must be accepted
  };
  std::vector<Case> corpus;
  corpus.push_back({Wheel(1, t0, 5.0), ""});
  corpus.push_back({Scan(2, t0 + 1, "front", std::nan(""), 0.0), "radar_scan.detections[0].range_m"});
  corpus.push_back({Scan(3, t0 + 2, "front", 20.0, 1.2), "radar_scan.detections[0].azimuth_rad"});
  corpus.push_back({Scan(4, t0 + 3, "front", 500.0, 0.0), "radar_scan.detections[0].range_m"});
  corpus.push_back({Scan(5, t0 + 4, "roof", 20.0, 0.0), "radar_scan.sensor_id"});
  corpus.push_back({Wheel(6, t0 + 5, std::numeric_limits<double>::infinity()), "wheel_speed.speed_mps"});
  corpus.push_back({Wheel(7, t0 - 10, 5.0), "time went backwards"});
  v1::IngestRequest empty;
  empty.mutable_message()->set_seq(8);
  empty.mutable_message()->set_stamp_ns(t0 + 6);
  corpus.push_back({empty, "payload"});
  v1::IngestRequest zero_stamp = Wheel(9, 0, 1.0);
  corpus.push_back({zero_stamp, "stamp_ns"});
  v1::IngestRequest gnss;
  gnss.mutable_message()->set_seq(10);
  gnss.mutable_message()->set_stamp_ns(t0 + 7);
  gnss.mutable_message()->mutable_gnss()->mutable_position()->set_latitude_deg(123.0);
  gnss.mutable_message()->mutable_gnss()->set_horizontal_accuracy_m(2.0);
  corpus.push_back({gnss, "gnss.position.latitude_deg"});
  v1::IngestRequest many = Scan(11, t0 + 8, "front", 20.0, 0.0);
  for (int i = 0; i < 5000; ++i) {
    *many.mutable_message()->mutable_radar_scan()->add_detections() = many.message().radar_scan().detections(0);
  }
  corpus.push_back({many, "exceed the limit of 4096"});
  corpus.push_back({Scan(12, t0 + 9, "front", 20.0, 0.1), ""});
  corpus.push_back({Wheel(12, t0 + 10, 5.0), ""});  // duplicate seq: acknowledged, not applied
  corpus.push_back({Wheel(13, t0 + 11, 6.0), ""});

  for (const auto& c : corpus) {
    ASSERT_TRUE(stream->Write(c.request));
    ASSERT_TRUE(stream->Read(&response)) << "stream ended at seq " << c.request.message().seq();
    const auto& ack = response.ack();
    if (c.field.empty()) {
      EXPECT_EQ(ack.rejections_size(), 0) << "seq " << c.request.message().seq() << ": "
                                           << (ack.rejections_size() ? ack.rejections(0).message() : "");
    } else {
      ASSERT_EQ(ack.rejections_size(), 1) << "seq " << c.request.message().seq() << " should be rejected";
      EXPECT_EQ(ack.rejections(0).seq(), c.request.message().seq());
      EXPECT_EQ(ack.rejections(0).code(), grpc::StatusCode::INVALID_ARGUMENT);
      EXPECT_NE(ack.rejections(0).message().find(c.field), std::string::npos) << ack.rejections(0).message();
    }
  }
  stream->WritesDone();
  uint64_t duplicates = 0;
  bool final_seen = false;
  while (stream->Read(&response)) {
    duplicates += response.ack().duplicates();
    if (response.ack().final()) {
      final_seen = true;
      EXPECT_EQ(response.ack().last_processed_seq(), 13u);
      EXPECT_EQ(response.ack().last_accepted_seq(), 13u);
    }
  }
  EXPECT_TRUE(final_seen);
  EXPECT_TRUE(stream->Finish().ok());
  const auto pose = client_->GetPose("bad-input-car");
  ASSERT_TRUE(pose.ok());
  EXPECT_EQ(pose->last_processed_seq(), 13u);
  const auto status = client_->GetStatus();
  for (const auto& v : status->vehicles()) {
    if (v.vehicle_id() != "bad-input-car") continue;
    EXPECT_EQ(v.messages_accepted(), 3u);  // seqs 1, 12 (the scan) and 13
    EXPECT_EQ(v.messages_rejected(), 10u);
    EXPECT_EQ(v.scans_processed(), 1u);
  }
}

TEST_F(MalformedE2eTest, StreamLevelErrors) {
  Register("stream-car");
  {  // first request must be open
    grpc::ClientContext context;
    auto stream = client_->stub()->Ingest(&context);
    stream->Write(Wheel(1, 1, 1.0));
    stream->WritesDone();
    v1::IngestResponse r;
    while (stream->Read(&r)) {}
    EXPECT_EQ(stream->Finish().error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  }
  {  // unknown vehicle
    grpc::ClientContext context;
    auto stream = client_->stub()->Ingest(&context);
    v1::IngestRequest open;
    open.mutable_open()->set_vehicle_id("ghost");
    stream->Write(open);
    stream->WritesDone();
    v1::IngestResponse r;
    while (stream->Read(&r)) {}
    const auto s = stream->Finish();
    EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND);
    EXPECT_NE(s.error_message().find("ghost"), std::string::npos);
  }
  {  // a second stream for the same vehicle, and an oversized message on the first
    grpc::ClientContext c1, c2;
    auto s1 = client_->stub()->Ingest(&c1);
    v1::IngestRequest open;
    open.mutable_open()->set_vehicle_id("stream-car");
    s1->Write(open);
    v1::IngestResponse r;
    ASSERT_TRUE(s1->Read(&r));
    auto s2 = client_->stub()->Ingest(&c2);
    s2->Write(open);
    s2->WritesDone();
    while (s2->Read(&r)) {}
    EXPECT_EQ(s2->Finish().error_code(), grpc::StatusCode::ALREADY_EXISTS);

    v1::IngestRequest huge = Scan(1, 5, "front", 20.0, 0.0);
    // About 2 MB: over the server's 1 MiB message limit.
    for (int i = 0; i < 100000; ++i) {
      *huge.mutable_message()->mutable_radar_scan()->add_detections() = huge.message().radar_scan().detections(0);
    }
    s1->Write(huge);
    s1->WritesDone();
    while (s1->Read(&r)) {}
    EXPECT_EQ(s1->Finish().error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  }
  // The vehicle can stream again afterwards, and nothing was accepted from the failed stream.
  const auto status = client_->GetStatus();
  for (const auto& v : status->vehicles()) {
    if (v.vehicle_id() == "stream-car") {
      EXPECT_EQ(v.messages_accepted(), 0u);
    }
  }
}

// Raw frames on FleetSlam/Ingest, as a client with a broken serializer (or an attacker) would send them.
class RawIngest {
 public:
  explicit RawIngest(const std::string& address)
      : channel_(grpc::CreateChannel(address, grpc::InsecureChannelCredentials())),
        method_("/fleetslam.v1.FleetSlam/Ingest", grpc::internal::RpcMethod::BIDI_STREAMING, channel_),
        stream_(grpc::internal::ClientReaderWriterFactory<grpc::ByteBuffer, grpc::ByteBuffer>::Create(
            channel_.get(), method_, &context_)) {}
  bool Write(const std::string& bytes) {
    grpc::Slice slice(bytes);
    grpc::ByteBuffer buffer(&slice, 1);
    return stream_->Write(buffer);
  }
  bool Write(const v1::IngestRequest& request) { return Write(request.SerializeAsString()); }
  // Half-closes, reads every response, returns the stream's status and how many responses came.
  grpc::Status Finish(int* responses) {
    stream_->WritesDone();
    grpc::ByteBuffer response;
    *responses = 0;
    while (stream_->Read(&response)) ++*responses;
    return stream_->Finish();
  }

 private:
  std::shared_ptr<grpc::Channel> channel_;
  grpc::internal::RpcMethod method_;
  grpc::ClientContext context_;
  std::unique_ptr<grpc::ClientReaderWriter<grpc::ByteBuffer, grpc::ByteBuffer>> stream_;
};

TEST_F(MalformedE2eTest, AFrameThatIsNotAnIngestRequestEndsTheStreamWithAnError) {
  // Field 1 with wire type 7 (there is none), then an unterminated varint: no protobuf parser takes it.
  const std::string garbage("\x0f\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff", 12);
  {  // as the first frame
    RawIngest raw(server_->address());
    ASSERT_TRUE(raw.Write(garbage));
    int responses = 0;
    const grpc::Status s = raw.Finish(&responses);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_NE(s.error_message().find("frame 1 of the stream could not be parsed as a fleetslam.v1.IngestRequest"),
              std::string::npos)
        << s.error_message();
    EXPECT_EQ(responses, 0);
  }
  // After good frames: they are taken, the bad one ends the stream, and the vehicle can stream again.
  Register("frame-car");
  RawIngest raw(server_->address());
  v1::IngestRequest open;
  open.mutable_open()->set_vehicle_id("frame-car");
  ASSERT_TRUE(raw.Write(open));
  ASSERT_TRUE(raw.Write(Wheel(1, 1'000'000'000, 2.0)));
  ASSERT_TRUE(raw.Write(garbage));
  int responses = 0;
  const grpc::Status s = raw.Finish(&responses);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("frame 3 of the stream could not be parsed"), std::string::npos) << s.error_message();
  EXPECT_GE(responses, 1);  // the ack after `open`
  const auto counters = client_->GetStatus();
  ASSERT_TRUE(counters.ok());
  bool seen = false;
  for (const auto& v : counters->vehicles()) {
    if (v.vehicle_id() != "frame-car") continue;
    seen = true;
    EXPECT_EQ(v.messages_accepted(), 1u);
  }
  EXPECT_TRUE(seen);
  RawIngest again(server_->address());
  ASSERT_TRUE(again.Write(open));
  ASSERT_TRUE(again.Write(Wheel(2, 1'100'000'000, 2.0)));
  EXPECT_TRUE(again.Finish(&responses).ok());
}

// Issue 20's hostile-input corpus: 5,000 messages drawn at random (seeded) from eleven kinds of bad input, each
// answered by its own rejection naming what is wrong, the server alive and serving throughout, and a good
// message after them taken.
TEST_F(MalformedE2eTest, FiveThousandAdversarialMessagesAreRejectedOneByOneAndTheServerServesOn) {
  Register("adversary");
  grpc::ClientContext context;
  auto stream = client_->stub()->Ingest(&context);
  v1::IngestRequest open;
  open.mutable_open()->set_vehicle_id("adversary");
  ASSERT_TRUE(stream->Write(open));
  v1::IngestResponse response;
  ASSERT_TRUE(stream->Read(&response));

  std::mt19937_64 rng(20);
  const auto pick = [&](std::initializer_list<double> values) {
    return *(values.begin() + std::uniform_int_distribution<std::size_t>(0, values.size() - 1)(rng));
  };
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const int64_t t0 = 1'000'000'000;
  constexpr int kMessages = 5000;
  std::map<std::string, int> per_kind;
  for (int i = 0; i < kMessages; ++i) {
    const uint64_t seq = static_cast<uint64_t>(i) + 1;
    const int64_t stamp = t0 + static_cast<int64_t>(i) * 1'000'000;
    v1::IngestRequest r;
    v1::SensorMessage* m = r.mutable_message();
    m->set_seq(seq);
    m->set_stamp_ns(stamp);
    std::string expected;  // in the rejection's message
    switch (std::uniform_int_distribution<int>(0, 10)(rng)) {
      case 0:  // not finite, or beyond any car
        m->mutable_wheel_speed()->set_speed_mps(pick({nan, inf, -inf, 1e308, -101.0}));
        expected = "wheel_speed.speed_mps";
        break;
      case 1: {
        auto* d = m->mutable_radar_scan()->add_detections();
        m->mutable_radar_scan()->set_sensor_id("front");
        d->set_range_m(pick({nan, inf, -1.0, 1e9}));
        expected = "radar_scan.detections[0].range_m";
        break;
      }
      case 2:
        m->mutable_imu()->mutable_angular_velocity_radps()->set_z(pick({nan, inf, -inf, 1e6}));
        expected = "imu.angular_velocity_radps.z";
        break;
      case 3:
        m->mutable_imu()->mutable_linear_acceleration_mps2()->set_x(pick({nan, -inf, 1e300}));
        expected = "imu.linear_acceleration_mps2.x";
        break;
      case 4:  // no time, or negative time
        m->set_stamp_ns(static_cast<int64_t>(pick({0.0, -1.0, -9.2e18})));
        m->mutable_wheel_speed()->set_speed_mps(1.0);
        expected = "stamp_ns: must be > 0";
        break;
      case 5:  // the far future: would make every later message of the sensor go back in time
        m->set_stamp_ns(std::numeric_limits<int64_t>::max() - static_cast<int64_t>(rng() % 1'000'000));
        m->mutable_wheel_speed()->set_speed_mps(1.0);
        expected = "engine.limits.max_future_stamp_s";
        break;
      case 6: {  // a sensor the rig does not have
        m->mutable_radar_scan()->set_sensor_id("roof-" + std::to_string(rng() % 1000));
        auto* d = m->mutable_radar_scan()->add_detections();
        d->set_range_m(10.0);
        expected = "radar_scan.sensor_id";
        break;
      }
      case 7: {  // more detections than any scan may hold
        m->mutable_radar_scan()->set_sensor_id("front");
        for (int k = 0; k < 5000; ++k) m->mutable_radar_scan()->add_detections()->set_range_m(20.0);
        expected = "exceed the limit of 4096";
        break;
      }
      case 8: {  // not a whole number of points
        auto* c = m->mutable_point_cloud();
        c->set_sensor_id("lidar");
        const int values = 3 * static_cast<int>(rng() % 100) + 1 + static_cast<int>(rng() % 2);
        for (int k = 0; k < values; ++k) c->add_xyz_m(1.0f);
        expected = "not a multiple of 3";
        break;
      }
      case 9:
        m->mutable_gnss()->mutable_position()->set_latitude_deg(pick({nan, 91.0, -1e9}));
        m->mutable_gnss()->set_horizontal_accuracy_m(2.0);
        expected = "gnss.position.latitude_deg";
        break;
      default:  // nothing in it
        expected = "payload";
        break;
    }
    ++per_kind[expected];
    ASSERT_TRUE(stream->Write(r)) << "message " << i;
    ASSERT_TRUE(stream->Read(&response)) << "message " << i << ": the stream ended";
    ASSERT_EQ(response.ack().rejections_size(), 1) << "message " << i << " (" << expected << ") was not rejected";
    EXPECT_EQ(response.ack().rejections(0).seq(), seq);
    EXPECT_EQ(response.ack().rejections(0).code(), static_cast<int>(grpc::StatusCode::INVALID_ARGUMENT));
    ASSERT_NE(response.ack().rejections(0).message().find(expected), std::string::npos)
        << "message " << i << ": " << response.ack().rejections(0).message();
  }
  EXPECT_EQ(per_kind.size(), 11u) << "every kind drawn";
  // The server still serves: a query answers, and a good message after the corpus is taken.
  const auto status = client_->GetStatus();
  ASSERT_TRUE(status.ok()) << status.status().ToString();
  for (const auto& v : status->vehicles()) {
    if (v.vehicle_id() == "adversary") {
      EXPECT_EQ(v.messages_rejected(), static_cast<uint64_t>(kMessages));
    }
  }
  ASSERT_TRUE(stream->Write(Wheel(kMessages + 1, t0 + int64_t{kMessages} * 1'000'000, 5.0)));
  ASSERT_TRUE(stream->Read(&response));
  EXPECT_EQ(response.ack().rejections_size(), 0);
  EXPECT_EQ(response.ack().last_accepted_seq(), static_cast<uint64_t>(kMessages) + 1);
  stream->WritesDone();
  while (stream->Read(&response)) {}
  EXPECT_TRUE(stream->Finish().ok());
}

TEST_F(MalformedE2eTest, ASeqOfTwoToThe64MinusOneIsRefusedAndTheRealDriveStillReplays) {
  const std::string dir = testing::MakeTempDir();
  const std::string log = dir + "/drive.log";
  ASSERT_EQ(testing::RunCli({"sim", "--scenario", "highway:only=1", "--seed", "2", "--duration", "5", "-o", log})
                .exit_code,
            0);
  ASSERT_EQ(testing::RunCli({"--server", server_->address(), "register", "--from-log", log}).exit_code, 0);

  grpc::ClientContext context;
  auto stream = client_->stub()->Ingest(&context);
  v1::IngestRequest open;
  open.mutable_open()->set_vehicle_id("highway-car-1");
  ASSERT_TRUE(stream->Write(open));
  v1::IngestResponse response;
  ASSERT_TRUE(stream->Read(&response));
  ASSERT_TRUE(stream->Write(Wheel(UINT64_MAX, 1'000'000, 1.0)));
  ASSERT_TRUE(stream->Read(&response));
  ASSERT_EQ(response.ack().rejections_size(), 1);
  EXPECT_EQ(response.ack().rejections(0).seq(), UINT64_MAX);
  EXPECT_EQ(response.ack().rejections(0).code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(response.ack().rejections(0).message().find("more than engine.limits.max_seq_gap (1000000) ahead"),
            std::string::npos)
      << response.ack().rejections(0).message();
  EXPECT_EQ(response.ack().last_accepted_seq(), 0u);
  stream->WritesDone();
  while (stream->Read(&response)) {
  }
  EXPECT_TRUE(stream->Finish().ok());

  const auto replay =
      testing::RunCli({"--server", server_->address(), "replay", log, "--no-progress", "--json"});
  ASSERT_EQ(replay.exit_code, 0) << replay.out;
  const auto summary = nlohmann::json::parse(replay.out);
  EXPECT_EQ(summary["sent"], summary["messages"]);
  EXPECT_EQ(summary["rejected"], 0);
  EXPECT_EQ(summary["vehicles"]["highway-car-1"]["duplicates"], 0);
  const auto status = client_->GetStatus();
  ASSERT_TRUE(status.ok());
  bool seen = false;
  for (const auto& v : status->vehicles()) {
    if (v.vehicle_id() != "highway-car-1") continue;
    seen = true;
    EXPECT_EQ(v.messages_accepted(), summary["messages"].get<uint64_t>());
    EXPECT_EQ(v.messages_rejected(), 1u);
  }
  EXPECT_TRUE(seen);
}

TEST_F(MalformedE2eTest, UnaryRequestsGetTheirDocumentedCodes) {
  v1::RegisterVehicleRequest bad;
  *bad.mutable_vehicle() = ToProto(sim::DefaultCarRig("Bad Id!"));
  auto r = client_->RegisterVehicle(bad);
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("vehicle.vehicle_id"), std::string::npos);
  *bad.mutable_vehicle() = ToProto(sim::DefaultCarRig("ok-id"));
  bad.mutable_vehicle()->mutable_rig()->mutable_radars(2)->set_max_range_m(-1.0);
  EXPECT_NE(client_->RegisterVehicle(bad).status().message().find("vehicle.rig.radars[2].max_range_m"), std::string::npos);

  Register("query-car");
  v1::RegisterVehicleRequest changed;
  *changed.mutable_vehicle() = ToProto(sim::DefaultCarRig("query-car"));
  changed.mutable_vehicle()->set_map_id("other");
  EXPECT_EQ(client_->RegisterVehicle(changed).status().code(), StatusCode::kAlreadyExists);

  EXPECT_EQ(client_->GetPose("nobody").status().code(), StatusCode::kNotFound);
  EXPECT_EQ(client_->GetPose("query-car").status().code(), StatusCode::kFailedPrecondition);
  v1::GetMapRequest map;
  map.set_map_id("nowhere");
  EXPECT_EQ(client_->GetMap(map).status().code(), StatusCode::kNotFound);
  map.set_map_id(kDefaultMapId);
  map.mutable_region()->set_min_x_m(10.0);
  map.mutable_region()->set_max_x_m(0.0);
  map.mutable_region()->set_max_y_m(5.0);
  EXPECT_EQ(client_->GetMap(map).status().code(), StatusCode::kInvalidArgument);

  grpc::ClientContext c1, c2, c3, c4, c5, c6, c7, c8;
  v1::GetRoadBoundariesResponse boundaries;
  EXPECT_EQ(client_->stub()->GetRoadBoundaries(&c1, v1::GetRoadBoundariesRequest(), &boundaries).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);  // neither vehicle_id nor map_id (tests/e2e_boundaries_test.cc)
  v1::RunFinalOptimizationResponse optimized;
  v1::RunFinalOptimizationRequest unknown_map;
  unknown_map.set_map_id("nowhere");
  EXPECT_EQ(client_->stub()->RunFinalOptimization(&c2, unknown_map, &optimized).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(client_->stub()->RunFinalOptimization(&c4, v1::RunFinalOptimizationRequest(), &optimized).error_code(),
            grpc::StatusCode::OK);  // the default map, with a registered vehicle that sent nothing yet
  v1::ExportPoseGraphRequest unknown_graph;
  unknown_graph.set_map_id("nowhere");
  v1::ExportPoseGraphResponse graph;
  EXPECT_EQ(client_->stub()->ExportPoseGraph(&c5, unknown_graph, &graph).error_code(), grpc::StatusCode::NOT_FOUND);
  // State files stay inside server.state_dir; a missing one is NOT_FOUND.
  v1::SaveStateRequest escape;
  escape.set_path("../outside.fsstate");
  v1::SaveStateResponse saved;
  const auto escaped = client_->stub()->SaveState(&c6, escape, &saved);
  EXPECT_EQ(escaped.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(escaped.error_message().find("leaves server.state_dir"), std::string::npos);
  v1::LoadStateRequest absolute;
  absolute.set_path("/etc/passwd");
  v1::LoadStateResponse loaded;
  EXPECT_EQ(client_->stub()->LoadState(&c7, absolute, &loaded).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  v1::LoadStateRequest missing;
  missing.set_path("never-saved.fsstate");
  EXPECT_EQ(client_->stub()->LoadState(&c8, missing, &loaded).error_code(), grpc::StatusCode::NOT_FOUND);
  // A merged view needs an ego that is registered, and a radius in range.
  v1::GetMergedViewResponse merged;
  const auto s = client_->stub()->GetMergedView(&c3, v1::GetMergedViewRequest(), &merged);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message(), "ego_vehicle_id: required");
  v1::GetMergedViewRequest ghost;
  ghost.set_ego_vehicle_id("ghost");
  ghost.set_radius_m(50.0);
  grpc::ClientContext c9;
  EXPECT_EQ(client_->stub()->GetMergedView(&c9, ghost, &merged).error_code(), grpc::StatusCode::NOT_FOUND);
}

}  // namespace
}  // namespace fleetslam
