// ServerMetrics: what the service counts and what a scrape reads from the engine and the access guard, checked
// in the Prometheus text a scrape would see.
#include "server/metrics.h"

#include <gmock/gmock.h>
#include <grpcpp/test/server_context_test_spouse.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include "core/common/testing/prometheus_text.h"
#include "server/testing/mock_engine.h"

namespace fleetslam {
namespace {

using ::testing::NiceMock;
using ::testing::Return;

using testing::PrometheusSamples;

VehicleStatusInfo Vehicle(const std::string& id, std::size_t queue_depth) {
  VehicleStatusInfo v;
  v.vehicle.vehicle_id = id;
  v.queue_depth = queue_depth;
  return v;
}

class ServerMetricsTest : public ::testing::Test {
 protected:
  NiceMock<testing::MockEngine> engine_;
};

TEST_F(ServerMetricsTest, IngestResultsAreCountedByResultAndRejectionsByReason) {
  ServerMetrics metrics(&engine_, nullptr);
  for (int i = 0; i < 3; ++i) metrics.CountAccepted();
  metrics.CountDuplicate();
  metrics.CountRejected(StatusCode::kInvalidArgument);
  metrics.CountRejected(StatusCode::kInvalidArgument);
  metrics.CountRejected(StatusCode::kOutOfRange);
  const auto s = PrometheusSamples(metrics.ToText());
  EXPECT_EQ(s.at(R"(fleetslam_ingest_messages_total{result="accepted"})"), 3);
  EXPECT_EQ(s.at(R"(fleetslam_ingest_messages_total{result="duplicate"})"), 1);
  EXPECT_EQ(s.at(R"(fleetslam_ingest_messages_total{reason="invalid_argument",result="rejected"})"), 2);
  EXPECT_EQ(s.at(R"(fleetslam_ingest_messages_total{reason="out_of_range",result="rejected"})"), 1);
  EXPECT_EQ(s.count(R"(fleetslam_ingest_messages_total{reason="not_found",result="rejected"})"), 0u);
}

TEST_F(ServerMetricsTest, StreamsAreCountedWhileOpenAndAckLatenciesSeparateTheFinalAck) {
  ServerMetrics metrics(&engine_, nullptr);
  metrics.StreamOpened();
  metrics.StreamOpened();
  metrics.StreamClosed();
  metrics.ObserveAckLatency(std::chrono::microseconds(2000), /*final_ack=*/false);
  metrics.ObserveAckLatency(std::chrono::microseconds(40), false);
  metrics.ObserveAckLatency(std::chrono::milliseconds(1500), /*final_ack=*/true);
  const auto s = PrometheusSamples(metrics.ToText());
  EXPECT_EQ(s.at("fleetslam_ingest_active_streams"), 1);
  EXPECT_EQ(s.at(R"(fleetslam_ingest_ack_latency_seconds_count{ack="stream"})"), 2);
  EXPECT_NEAR(s.at(R"(fleetslam_ingest_ack_latency_seconds_sum{ack="stream"})"), 0.00204, 1e-9);
  EXPECT_EQ(s.at(R"(fleetslam_ingest_ack_latency_seconds_bucket{ack="stream",le="0.0001"})"), 1);
  EXPECT_EQ(s.at(R"(fleetslam_ingest_ack_latency_seconds_bucket{ack="stream",le="0.001"})"), 1);
  EXPECT_EQ(s.at(R"(fleetslam_ingest_ack_latency_seconds_bucket{ack="stream",le="0.0025"})"), 2);
  EXPECT_EQ(s.at(R"(fleetslam_ingest_ack_latency_seconds_count{ack="final"})"), 1);
  EXPECT_EQ(s.at(R"(fleetslam_ingest_ack_latency_seconds_bucket{ack="final",le="1"})"), 0);
  EXPECT_EQ(s.at(R"(fleetslam_ingest_ack_latency_seconds_bucket{ack="final",le="2.5"})"), 1);
}

TEST_F(ServerMetricsTest, EngineStatusIsReadAtEachScrape) {
  VehicleStatusInfo solved = Vehicle("car-a", 7);
  solved.scans_processed = 42;
  solved.pose_graph = TrajectoryGraphCounters{};
  solved.pose_graph->optimizations = 3;
  solved.pose_graph->last_optimization_wall_s = 0.125;
  solved.pose_graph->loop_searches = 0;  // no search yet: no loop-search gauge for it
  solved.pose_graph->optimization_durations.Observe(0.004);
  solved.pose_graph->optimization_durations.Observe(0.125);
  solved.pose_graph->optimization_durations.Observe(0.125);
  MapStatusInfo map;
  map.map_id = "city";
  map.tiles = 12;
  map.memory_bytes = 49152;
  EXPECT_CALL(engine_, GetVehicleStatus())
      .WillOnce(Return(std::vector<VehicleStatusInfo>{solved, Vehicle("car-b", 0)}))
      .WillOnce(Return(std::vector<VehicleStatusInfo>{Vehicle("car-a", 2)}));
  EXPECT_CALL(engine_, GetMapStatus()).WillRepeatedly(Return(std::vector<MapStatusInfo>{map}));
  ServerMetrics metrics(&engine_, nullptr);

  auto s = PrometheusSamples(metrics.ToText());
  EXPECT_EQ(s.at("fleetslam_vehicles"), 2);
  EXPECT_EQ(s.at(R"(fleetslam_queue_depth_messages{vehicle_id="car-a"})"), 7);
  EXPECT_EQ(s.at(R"(fleetslam_queue_depth_messages{vehicle_id="car-b"})"), 0);
  EXPECT_EQ(s.at(R"(fleetslam_scans_processed_total{vehicle_id="car-a"})"), 42);
  EXPECT_EQ(s.at(R"(fleetslam_pose_graph_last_solve_duration_seconds{vehicle_id="car-a"})"), 0.125);
  EXPECT_EQ(s.count(R"(fleetslam_pose_graph_last_solve_duration_seconds{vehicle_id="car-b"})"), 0u);
  EXPECT_EQ(s.count(R"(fleetslam_pose_graph_last_loop_search_duration_seconds{vehicle_id="car-a"})"), 0u);
  // Every solve, as a histogram.
  EXPECT_EQ(s.at(R"(fleetslam_pose_graph_solve_duration_seconds_count{vehicle_id="car-a"})"), 3);
  EXPECT_NEAR(s.at(R"(fleetslam_pose_graph_solve_duration_seconds_sum{vehicle_id="car-a"})"), 0.254, 1e-12);
  EXPECT_EQ(s.at(R"(fleetslam_pose_graph_solve_duration_seconds_bucket{vehicle_id="car-a",le="0.005"})"), 1);
  EXPECT_EQ(s.at(R"(fleetslam_pose_graph_solve_duration_seconds_bucket{vehicle_id="car-a",le="0.1"})"), 1);
  EXPECT_EQ(s.at(R"(fleetslam_pose_graph_solve_duration_seconds_bucket{vehicle_id="car-a",le="0.25"})"), 3);
  EXPECT_EQ(s.at(R"(fleetslam_pose_graph_solve_duration_seconds_bucket{vehicle_id="car-a",le="+Inf"})"), 3);
  EXPECT_EQ(s.at(R"(fleetslam_pose_graph_loop_search_duration_seconds_count{vehicle_id="car-a"})"), 0);
  EXPECT_EQ(s.count(R"(fleetslam_pose_graph_solve_duration_seconds_count{vehicle_id="car-b"})"), 0u) << "no pose graph";
  EXPECT_EQ(s.at(R"(fleetslam_map_tiles{map_id="city"})"), 12);
  EXPECT_EQ(s.at(R"(fleetslam_map_memory_bytes{map_id="city"})"), 49152);
  EXPECT_EQ(s.count(R"(fleetslam_rpc_refused_total{code="unauthenticated"})"), 0u);  // no guard

  s = PrometheusSamples(metrics.ToText());  // the engine changed since: the scrape says so
  EXPECT_EQ(s.at("fleetslam_vehicles"), 1);
  EXPECT_EQ(s.at(R"(fleetslam_queue_depth_messages{vehicle_id="car-a"})"), 2);
  EXPECT_EQ(s.count(R"(fleetslam_queue_depth_messages{vehicle_id="car-b"})"), 0u);
}

TEST_F(ServerMetricsTest, RefusedCallsComeFromTheAccessGuardsCounts) {
  char tmpl[] = "/tmp/fleetslam_metrics_XXXXXX";
  const std::string dir = mkdtemp(tmpl);
  TokenStore store;
  const auto viewer_token = store.Add("viewer", Role::kViewer, {"city"}, "");
  ASSERT_TRUE(viewer_token.ok()) << viewer_token.status().ToString();
  const std::string viewer = *viewer_token;
  ASSERT_TRUE(store.Save(dir + "/tokens.yaml").ok());
  AccessGuard::Options options;
  options.tokens_file = dir + "/tokens.yaml";
  auto guard = AccessGuard::Create(options);
  ASSERT_TRUE(guard.ok()) << guard.status().ToString();
  ServerMetrics metrics(&engine_, guard->get());

  for (const std::string& authorization : {std::string(), std::string("Bearer fst_0000"), "Bearer " + viewer}) {
    grpc::ServerContext context;
    grpc::testing::ServerContextTestSpouse spouse(&context);
    if (!authorization.empty()) spouse.AddClientMetadata("authorization", authorization);
    EXPECT_FALSE((*guard)->Check(context, Action::kSaveState, AccessTarget{}).ok());
  }
  const auto s = PrometheusSamples(metrics.ToText());
  EXPECT_EQ(s.at(R"(fleetslam_rpc_refused_total{code="unauthenticated"})"), 2);
  EXPECT_EQ(s.at(R"(fleetslam_rpc_refused_total{code="permission_denied"})"), 1);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fleetslam
