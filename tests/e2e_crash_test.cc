// Durable ingest under crashes (issue "durable ingest"): a client streams a simulated two-car drive into the
// real server while the test kills the server with SIGKILL at random moments and restarts it on the same port
// and state directory. After every restart, every sequence number the client saw acknowledged as stored is
// there and nothing was applied twice. Then both cars finish, so their map settles and is checkpointed
// (checkpoint_interval_s 1), and the kills go on through checkpoints; a clean restart at the end starts from
// the checkpoint. Each trajectory, after all of it, equals an uninterrupted run's exactly.
//
// FLEETSLAM_CRASH_ROUNDS (default 3) and FLEETSLAM_CRASH_SEED choose the number of kills and their moments
// (the seed is printed so a failure can be rerun); FLEETSLAM_CRASH_REPORT names a JSON file for the figures
// (bench/crash.sh runs many rounds and prints it).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "client/fleet_client.h"
#include "client/log_source.h"
#include "tests/server_process.h"

namespace fleetslam {
namespace {

using testing::RunCli;
using testing::ServerProcess;

constexpr char kConfig[] = "config/server.yaml";

int EnvInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v ? std::atoi(v) : fallback;
}

std::unique_ptr<FleetClient> ConnectTo(const std::string& address) {
  auto client = FleetClient::Connect(address, std::chrono::seconds(10));
  EXPECT_TRUE(client.ok()) << client.status().ToString();
  return client.ok() ? std::move(*client) : nullptr;
}

std::vector<v1::RegisterVehicleRequest> Registrations(const std::string& log) {
  auto reader = LogReader::Open(log);
  EXPECT_TRUE(reader.ok());
  std::vector<v1::RegisterVehicleRequest> out;
  if (!reader.ok()) return out;
  for (int i = 0; i < (*reader)->header().vehicles_size(); ++i) out.push_back(LogRegistration((*reader)->header(), i));
  return out;
}

std::map<std::string, v1::VehicleStatus> StatusByVehicle(FleetClient* client) {
  std::map<std::string, v1::VehicleStatus> out;
  const auto status = client->GetStatus();
  EXPECT_TRUE(status.ok()) << status.status().ToString();
  if (status.ok()) {
    for (const auto& v : status->vehicles()) out[v.vehicle_id()] = v;
  }
  return out;
}

std::vector<v1::TrajectoryNode> Trajectory(FleetClient* client, const std::string& vehicle_id) {
  const auto t = client->GetTrajectory(vehicle_id);
  EXPECT_TRUE(t.ok()) << t.status().ToString();
  return t.ok() ? std::vector<v1::TrajectoryNode>(t->nodes().begin(), t->nodes().end())
                : std::vector<v1::TrajectoryNode>{};
}

TEST(CrashE2eTest, KilledAtRandomMomentsTheServerLosesNothingAcknowledgedAndAppliesNothingTwice) {
  const int rounds = EnvInt("FLEETSLAM_CRASH_ROUNDS", 3);
  const unsigned seed = static_cast<unsigned>(EnvInt("FLEETSLAM_CRASH_SEED", static_cast<int>(std::random_device{}() % 100000)));
  std::printf("crash test: %d rounds, FLEETSLAM_CRASH_SEED=%u\n", rounds, seed);
  std::mt19937 random(seed);
  const std::string dir = testing::MakeTempDir();
  const std::string log = dir + "/drive.log";
  ASSERT_EQ(RunCli({"sim", "--scenario", "demo-loop", "--seed", "6", "--duration", "40", "-o", log}).exit_code, 0);
  const auto registrations = Registrations(log);
  ASSERT_EQ(registrations.size(), 2u);

  // The uninterrupted run.
  std::map<std::string, std::vector<v1::TrajectoryNode>> reference;
  {
    ServerProcess server(kConfig);
    ASSERT_TRUE(server.ready());
    ASSERT_EQ(RunCli({"--server", server.address(), "replay", log, "--finish", "--no-progress"}).exit_code, 0);
    auto client = ConnectTo(server.address());
    for (const auto& r : registrations) reference[r.vehicle().vehicle_id()] = Trajectory(client.get(), r.vehicle().vehicle_id());
  }

  // The run that crashes: one streaming client per car, resuming after every restart.
  const std::string state_dir = dir + "/state";
  const std::string config = dir + "/server.yaml";  // the defaults, checkpointing every second
  std::ofstream(config) << "server:\n  checkpoint_interval_s: 1\n";
  auto server = std::make_unique<ServerProcess>(config, std::vector<std::string>{"--state-dir", state_dir});
  ASSERT_TRUE(server->ready());
  const std::string address = server->address();
  auto client = ConnectTo(address);
  ASSERT_TRUE(client);
  std::vector<StreamProgress> progress(registrations.size());
  std::vector<StreamReport> reports(registrations.size());
  std::vector<std::thread> streams;
  for (std::size_t i = 0; i < registrations.size(); ++i) {
    ASSERT_TRUE(client->RegisterVehicle(registrations[i]).ok());
    streams.emplace_back([&, i] {
      StreamOptions options;
      options.max_attempts = 1000;  // the test decides when the server comes back
      options.backoff_initial = std::chrono::milliseconds(20);
      options.backoff_max = std::chrono::milliseconds(500);
      options.registration = registrations[i];
      LogVehicleSource source(log, registrations[i].vehicle().vehicle_id());
      reports[i] = client->StreamVehicle(registrations[i].vehicle().vehicle_id(), &source, options, &progress[i]);
    });
  }

  // On a failed assertion the streams are left retrying against a server that is gone (the test has failed).
  struct DetachOnFailure {
    std::vector<std::thread>* threads;
    ~DetachOnFailure() {
      for (auto& t : *threads) {
        if (t.joinable()) t.detach();
      }
    }
  } detach_on_failure{&streams};
  std::uniform_int_distribution<int> kill_after_ms(100, 1500);
  uint64_t acked_messages = 0, lost_acked = 0, duplicated = 0;
  std::vector<double> recovery_s, restart_s;
  // Kills the server at a random moment, restarts it, and checks every car against what it had acknowledged.
  const auto kill_round = [&](int round) {
    std::this_thread::sleep_for(std::chrono::milliseconds(kill_after_ms(random)));
    std::vector<uint64_t> acknowledged;
    for (const auto& p : progress) acknowledged.push_back(p.acknowledged_seq);
    server->Kill();
    const auto killed = std::chrono::steady_clock::now();
    server = std::make_unique<ServerProcess>(config,
                                             std::vector<std::string>{"--state-dir", state_dir, "--listen", address});
    ASSERT_TRUE(server->ready()) << "round " << round << ": the server did not restart";
    restart_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count());
    // A fresh channel: the streaming one may still be backing off from the dead server.
    auto checker = ConnectTo(address);
    ASSERT_TRUE(checker);
    if (const auto s = checker->GetStatus(); s.ok()) {
      recovery_s.push_back(s->durability().recovery().duration_s());
      EXPECT_EQ(s->durability().recovery().problems_size(), 0) << s->durability().recovery().problems(0);
    }
    auto status = StatusByVehicle(checker.get());
    for (std::size_t i = 0; i < registrations.size(); ++i) {
      const std::string& id = registrations[i].vehicle().vehicle_id();
      EXPECT_EQ(status.count(id), 1u) << "round " << round << ": " << id << " is gone";
      const v1::VehicleStatus& v = status[id];
      EXPECT_GE(v.last_accepted_seq(), acknowledged[i]) << "round " << round << ": " << id << " lost acknowledged data";
      // The log's seqs are 1, 2, ...: each accepted exactly once means as many accepted as the last seq.
      EXPECT_EQ(v.messages_accepted(), v.last_accepted_seq()) << "round " << round << ": " << id;
      acked_messages += acknowledged[i];
      if (v.last_accepted_seq() < acknowledged[i]) lost_acked += acknowledged[i] - v.last_accepted_seq();
      if (v.messages_accepted() > v.last_accepted_seq()) duplicated += v.messages_accepted() - v.last_accepted_seq();
    }
  };
  for (int round = 0; round < rounds; ++round) {
    kill_round(round);
    if (::testing::Test::HasFatalFailure()) return;
  }
  for (auto& t : streams) t.join();
  client = ConnectTo(address);
  ASSERT_TRUE(client);
  int reconnects = 0;
  for (std::size_t i = 0; i < registrations.size(); ++i) {
    const std::string& id = registrations[i].vehicle().vehicle_id();
    ASSERT_TRUE(reports[i].status.ok()) << id << ": " << reports[i].status.ToString();
    ASSERT_TRUE(client->FinishTrajectory(id).ok());
    reconnects += reports[i].reconnects;
  }
  // The map is settled: the kills now land before, during or after its checkpoints.
  for (int round = rounds; round < rounds + 2; ++round) {
    kill_round(round);
    if (::testing::Test::HasFatalFailure()) return;
  }
  // A clean stop checkpoints what is left; the next start restores the map instead of replaying its log.
  EXPECT_EQ(server->Terminate(), 0);
  server = std::make_unique<ServerProcess>(config, std::vector<std::string>{"--state-dir", state_dir, "--listen", address});
  ASSERT_TRUE(server->ready());
  client = ConnectTo(address);
  ASSERT_TRUE(client);
  const auto final_status = client->GetStatus();
  ASSERT_TRUE(final_status.ok());
  EXPECT_EQ(final_status->durability().recovery().maps_restored(), 1u);
  EXPECT_EQ(final_status->durability().recovery().messages_replayed(), 0u);
  EXPECT_EQ(final_status->durability().log_records(), 0u);

  double sum_sq_m = 0.0;
  std::size_t nodes = 0;
  for (std::size_t i = 0; i < registrations.size(); ++i) {
    const std::string& id = registrations[i].vehicle().vehicle_id();
    const auto status = StatusByVehicle(client.get());
    EXPECT_TRUE(status.at(id).finished());
    EXPECT_EQ(status.at(id).messages_accepted(), status.at(id).last_accepted_seq());
    const auto trajectory = Trajectory(client.get(), id);
    const auto& expected = reference[id];
    ASSERT_EQ(trajectory.size(), expected.size()) << id;
    double max_diff_m = 0.0;
    for (std::size_t k = 0; k < trajectory.size(); ++k) {
      ASSERT_EQ(trajectory[k].stamp_ns(), expected[k].stamp_ns());
      const double dx = trajectory[k].t_world_vehicle().x_m() - expected[k].t_world_vehicle().x_m();
      const double dy = trajectory[k].t_world_vehicle().y_m() - expected[k].t_world_vehicle().y_m();
      sum_sq_m += dx * dx + dy * dy;
      ++nodes;
      max_diff_m = std::max({max_diff_m, std::abs(dx), std::abs(dy)});
    }
    // The replay applies each car's messages in the order they were first accepted, which is all its
    // trajectory depends on (the pose graph's solves run on one thread: solver num_threads 1), and the
    // checkpoint holds the trajectory as solved, so it is equal to the last bit however often the server died.
    EXPECT_EQ(max_diff_m, 0.0) << id;
    std::printf("crash test: %s: %zu nodes, max difference to the uninterrupted run %.3g m, %d reconnects\n",
                id.c_str(), trajectory.size(), max_diff_m, reports[i].reconnects);
  }
  if (const char* report = std::getenv("FLEETSLAM_CRASH_REPORT")) {
    const auto percentile = [](std::vector<double> v, double q) {
      if (v.empty()) return 0.0;
      std::sort(v.begin(), v.end());
      return v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1)];
    };
    const nlohmann::json j = {{"rounds", rounds + 2},
                              {"seed", seed},
                              {"acked_messages", acked_messages},
                              {"lost_acked", lost_acked},
                              {"duplicated", duplicated},
                              {"reconnects", reconnects},
                              {"recovery_s_p50", percentile(recovery_s, 0.5)},
                              {"recovery_s_p99", percentile(recovery_s, 0.99)},
                              {"restart_s_p50", percentile(restart_s, 0.5)},
                              {"restart_s_p99", percentile(restart_s, 0.99)},
                              {"final_ate_m", nodes ? std::sqrt(sum_sq_m / static_cast<double>(nodes)) : 0.0}};
    std::ofstream(report) << j.dump(2) << "\n";
  }
}

}  // namespace
}  // namespace fleetslam
