// The Prometheus endpoint of the real server (server.metrics_listen, docs/operations.md): a simulated drive
// replayed with the real CLI, then /metrics scraped over HTTP as Prometheus would.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "client/fleet_client.h"
#include "core/common/testing/prometheus_text.h"
#include "tests/server_process.h"

namespace fleetslam {
namespace {

using testing::RunCli;

// A loopback port free a moment ago (the kernel's pick for port 0; the server binds it right after).
int FreeLoopbackPort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  socklen_t length = sizeof(address);
  int port = 0;
  if (bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0 &&
      getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0) {
    port = ntohs(address.sin_port);
  }
  close(fd);
  return port;
}

// The whole answer to an HTTP/1.0 GET of `path` on the loopback port (status line, headers, body), or "".
std::string HttpGet(int port, const std::string& path) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  timeval timeout{5, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = htons(static_cast<uint16_t>(port));
  std::string answer;
  if (connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0) {
    const std::string request = "GET " + path + " HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n";
    if (send(fd, request.data(), request.size(), 0) == static_cast<ssize_t>(request.size())) {
      char buffer[4096];
      ssize_t n;
      while ((n = recv(fd, buffer, sizeof(buffer), 0)) > 0) answer.append(buffer, static_cast<std::size_t>(n));
    }
  }
  close(fd);
  return answer;
}

// GET /metrics: `name{labels}` -> value, or an empty map (with a test failure) when the scrape fails.
std::map<std::string, double> Scrape(int port) {
  const std::string answer = HttpGet(port, "/metrics");
  const auto body = answer.find("\r\n\r\n");
  if (answer.rfind("HTTP/1.1 200", 0) != 0 && answer.rfind("HTTP/1.0 200", 0) != 0) {
    ADD_FAILURE() << "GET http://127.0.0.1:" << port << "/metrics: " << answer.substr(0, answer.find("\r\n"));
    return {};
  }
  return testing::PrometheusSamples(answer.substr(body + 4));
}

TEST(MetricsE2eTest, AScrapeCountsEveryReplayedMessageAndItsAcks) {
  const std::string dir = testing::MakeTempDir();
  const std::string log = dir + "/drive.log";
  const auto sim = RunCli({"sim", "--scenario", "demo-loop", "--seed", "3", "--duration", "4", "-o", log});
  ASSERT_EQ(sim.exit_code, 0) << sim.out;
  // The port is free when picked, not reserved: another process may take it before the server binds it, and
  // then the server does not start (the test below), so a few picks are tried.
  int port = 0;
  std::unique_ptr<testing::ServerProcess> started;
  for (int attempt = 0; attempt < 3 && !(started && started->ready()); ++attempt) {
    port = FreeLoopbackPort();
    ASSERT_GT(port, 0);
    started = std::make_unique<testing::ServerProcess>(
        "config/server.yaml",
        std::vector<std::string>{"--insecure", "--metrics-listen", "127.0.0.1:" + std::to_string(port)});
  }
  ASSERT_TRUE(started->ready()) << "fleetslam-server did not start";
  testing::ServerProcess& server = *started;

  auto before = Scrape(port);  // the endpoint is up with the server, before any data
  EXPECT_EQ(before[R"(fleetslam_ingest_messages_total{result="accepted"})"], 0);
  EXPECT_EQ(before.at("fleetslam_vehicles"), 0);

  const auto replay = RunCli({"--server", server.address(), "replay", log, "--no-progress", "--json"});
  ASSERT_EQ(replay.exit_code, 0) << replay.out;
  const auto summary = nlohmann::json::parse(replay.out);
  const double messages = summary["messages"].get<double>();
  ASSERT_GT(messages, 0);
  ASSERT_EQ(summary["rejected"], 0);

  const auto after = Scrape(port);
  EXPECT_EQ(after.at(R"(fleetslam_ingest_messages_total{result="accepted"})"), messages);
  EXPECT_EQ(after.at(R"(fleetslam_ingest_messages_total{result="duplicate"})"), 0);
  for (const auto& [name, value] : after) {
    EXPECT_EQ(name.find(R"(result="rejected")"), std::string::npos) << name << " " << value;
  }
  // Both cars' streams acked (every server.ack_every messages and a final ack each), and are closed now.
  EXPECT_GT(after.at(R"(fleetslam_ingest_ack_latency_seconds_count{ack="stream"})"), 0);
  EXPECT_EQ(after.at(R"(fleetslam_ingest_ack_latency_seconds_count{ack="final"})"), 2);
  EXPECT_EQ(after.at("fleetslam_ingest_active_streams"), 0);
  EXPECT_EQ(after.at("fleetslam_vehicles"), 2);
  // The final ack waits for processing: nothing is queued any more.
  for (const char* id : {"demo-car", "demo-car-2"}) {
    EXPECT_EQ(after.at(std::string(R"(fleetslam_queue_depth_messages{vehicle_id=")") + id + "\"}"), 0) << id;
    EXPECT_GT(after.at(std::string(R"(fleetslam_scans_processed_total{vehicle_id=")") + id + "\"}"), 0) << id;
  }
  // Plain text without tokens: no one is refused.
  EXPECT_EQ(after.at(R"(fleetslam_rpc_refused_total{code="unauthenticated"})"), 0);

  // One stream more for demo-car: its seq 1 again (a duplicate), then a seq far beyond engine.limits.max_seq_gap
  // (rejected in the ack, INVALID_ARGUMENT).
  auto client = FleetClient::Connect(server.address(), std::chrono::seconds(5));
  ASSERT_TRUE(client.ok()) << client.status().ToString();
  grpc::ClientContext context;
  auto stream = (*client)->stub()->Ingest(&context);
  v1::IngestRequest request;
  request.mutable_open()->set_vehicle_id("demo-car");
  ASSERT_TRUE(stream->Write(request));
  for (const uint64_t seq : {uint64_t{1}, UINT64_MAX}) {
    request.Clear();
    request.mutable_message()->set_seq(seq);
    request.mutable_message()->set_stamp_ns(1'000'000);
    request.mutable_message()->mutable_wheel_speed()->set_speed_mps(1.0);
    ASSERT_TRUE(stream->Write(request));
  }
  stream->WritesDone();
  v1::IngestResponse response;
  while (stream->Read(&response)) {}
  ASSERT_TRUE(stream->Finish().ok());
  const auto last = Scrape(port);
  EXPECT_EQ(last.at(R"(fleetslam_ingest_messages_total{result="accepted"})"), messages);
  EXPECT_EQ(last.at(R"(fleetslam_ingest_messages_total{result="duplicate"})"), 1);
  EXPECT_EQ(last.at(R"(fleetslam_ingest_messages_total{reason="invalid_argument",result="rejected"})"), 1);
  EXPECT_EQ(last.at(R"(fleetslam_ingest_ack_latency_seconds_count{ack="stream"})") +
                last.at(R"(fleetslam_ingest_ack_latency_seconds_count{ack="final"})"),
            after.at(R"(fleetslam_ingest_ack_latency_seconds_count{ack="stream"})") +
                after.at(R"(fleetslam_ingest_ack_latency_seconds_count{ack="final"})") + 1)
      << "the rejection's ack covers both messages; the final ack then covers none";
  EXPECT_EQ(server.Terminate(), 0);
}

// A metrics address that cannot be bound stops the start, saying why, rather than serving without metrics.
TEST(MetricsE2eTest, AnUnbindableMetricsAddressStopsTheStart) {
  testing::ServerProcess server("config/server.yaml", {"--insecure", "--metrics-listen", "192.0.2.1:1"});
  EXPECT_FALSE(server.ready());
}

}  // namespace
}  // namespace fleetslam
