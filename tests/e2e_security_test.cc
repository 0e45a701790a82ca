// Transport security and roles against the real server (docs/security.md): mutual TLS with dev certificates
// (scripts/dev-certs.sh into a temporary directory), a tokens file written by `fleetslam token add`, and every
// refusal checked for its code and for leaving the server unchanged.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <thread>

#include "api/translate.h"
#include "client/fleet_client.h"
#include "tests/server_process.h"
#include "tools/sim/default_rig.h"

namespace fleetslam {
namespace {

using testing::RunCli;

// Runs a shell command from the repository root; its exit status and its output (stdout and stderr).
testing::CommandResult Shell(const std::string& command) { return testing::RunShell(command + " 2>&1"); }

// The token `fleetslam token add` printed (its only line on stdout).
std::string AddToken(const std::string& file, const std::string& role, const std::string& name,
                     const std::vector<std::string>& scope) {
  std::vector<std::string> args = {"token", "add", "--file", file, "--role", role, "--name", name};
  for (const auto& s : scope) args.insert(args.end(), {"--scope", s});
  const auto added = RunCli(args);
  EXPECT_EQ(added.exit_code, 0) << added.out;
  std::string token = added.out;
  while (!token.empty() && (token.back() == '\n' || token.back() == '\r')) token.pop_back();
  return token;
}

class SecurityE2eTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(testing::MakeTempDir());
    const auto certs = Shell("scripts/dev-certs.sh " + *dir_ + "/certs");
    ASSERT_EQ(certs.exit_code, 0) << certs.out;
    const auto foreign = Shell("scripts/dev-certs.sh " + *dir_ + "/foreign");
    ASSERT_EQ(foreign.exit_code, 0) << foreign.out;
    tokens_ = new std::string(*dir_ + "/tokens.yaml");
    operator_token_ = new std::string(AddToken(*tokens_, "operator", "ops", {}));
    vehicle_token_ = new std::string(AddToken(*tokens_, "vehicle", "highway-fleet", {"highway-car-"}));
    viewer_token_ = new std::string(AddToken(*tokens_, "viewer", "dashboard", {"*"}));
    // The dev client certificate's common name: a principal by its certificate alone.
    AddToken(*tokens_, "viewer", "fleetslam-client", {"*"});
    server_ = new testing::ServerProcess(
        "config/server.yaml", {"--tls-cert", Cert("server.pem"), "--tls-key", Cert("server.key"), "--tls-client-ca",
                               Cert("ca.pem"), "--tokens", *tokens_, "--durability", "none"});
    ASSERT_TRUE(server_->ready());
  }
  static void TearDownTestSuite() {
    delete server_;
    for (std::string* s : {dir_, tokens_, operator_token_, vehicle_token_, viewer_token_}) delete s;
  }

  static std::string Cert(const std::string& name) { return *dir_ + "/certs/" + name; }
  // Mutual TLS with the dev client certificate, and `token` (none when empty).
  static ConnectionOptions Mtls(const std::string& token) {
    return ConnectionOptions{Cert("ca.pem"), Cert("client.pem"), Cert("client.key"), token};
  }
  static std::unique_ptr<FleetClient> Client(const ConnectionOptions& connection) {
    auto c = FleetClient::Connect(server_->address(), std::chrono::seconds(5), connection);
    EXPECT_TRUE(c.ok()) << c.status().ToString();
    return c.ok() ? std::move(*c) : nullptr;
  }
  // The CLI's secure connection arguments, then `args`.
  static std::vector<std::string> Cli(const std::string& token, std::vector<std::string> args) {
    std::vector<std::string> all = {
        "--server",         server_->address(), "--tls-ca",         Cert("ca.pem"), "--tls-cert",
        Cert("client.pem"), "--tls-key",        Cert("client.key"), "--token",      token};
    all.insert(all.end(), args.begin(), args.end());
    return all;
  }
  static std::vector<std::string> VehicleIds(FleetClient* operator_client) {
    std::vector<std::string> ids;
    const auto list = operator_client->ListVehicles("");
    EXPECT_TRUE(list.ok()) << list.status().ToString();
    if (list.ok()) {
      for (const auto& v : list->vehicles()) ids.push_back(v.vehicle_id());
    }
    return ids;
  }
  static v1::SecurityStatus Security() {
    auto ops = Client(Mtls(*operator_token_));
    const auto status = ops->GetStatus();
    EXPECT_TRUE(status.ok()) << status.status().ToString();
    return status.ok() ? status->security() : v1::SecurityStatus();
  }

  static std::string* dir_;
  static std::string* tokens_;
  static std::string* operator_token_;
  static std::string* vehicle_token_;
  static std::string* viewer_token_;
  static testing::ServerProcess* server_;
};
std::string* SecurityE2eTest::dir_ = nullptr;
std::string* SecurityE2eTest::tokens_ = nullptr;
std::string* SecurityE2eTest::operator_token_ = nullptr;
std::string* SecurityE2eTest::vehicle_token_ = nullptr;
std::string* SecurityE2eTest::viewer_token_ = nullptr;
testing::ServerProcess* SecurityE2eTest::server_ = nullptr;

TEST_F(SecurityE2eTest, TheTokensFileHoldsOnlyHashes) {
  const std::string text = testing::ReadFile(*tokens_);
  for (const std::string* token : {operator_token_, vehicle_token_, viewer_token_}) {
    ASSERT_EQ(token->rfind("fst_", 0), 0u) << *token;
    EXPECT_EQ(text.find(*token), std::string::npos);
  }
  const auto list = RunCli({"token", "list", "--file", *tokens_, "--json"});
  ASSERT_EQ(list.exit_code, 0);
  const auto json = nlohmann::json::parse(list.out);
  ASSERT_EQ(json["tokens"].size(), 4u);
  EXPECT_EQ(json["tokens"][1]["name"], "highway-fleet");
  EXPECT_EQ(json["tokens"][1]["role"], "vehicle");
  EXPECT_EQ(json["tokens"][1]["scope"][0], "highway-car-");
}

TEST_F(SecurityE2eTest, AWrongTokenIsUnauthenticated) {
  auto client = Client(Mtls("fst_0123456789abcdef"));
  ASSERT_TRUE(client);
  const auto list = client->ListVehicles("");
  EXPECT_EQ(list.status().code(), StatusCode::kUnauthenticated);
  EXPECT_NE(list.status().message().find("not in the server's tokens file"), std::string::npos)
      << list.status().message();
  const auto cli = RunCli(Cli("fst_wrong", {"status"}));
  EXPECT_EQ(cli.exit_code, 1);
  EXPECT_GE(Security().unauthenticated(), 2u);
}

TEST_F(SecurityE2eTest, ACertificateOfAForeignCaIsRefusedAtTheHandshake) {
  ConnectionOptions foreign = Mtls(*operator_token_);
  foreign.tls_cert_file = *dir_ + "/foreign/client.pem";
  foreign.tls_key_file = *dir_ + "/foreign/client.key";
  const auto c = FleetClient::Connect(server_->address(), std::chrono::seconds(3), foreign);
  EXPECT_EQ(c.status().code(), StatusCode::kUnavailable) << "the server must not accept a foreign client certificate";
  ConnectionOptions no_cert{Cert("ca.pem"), "", "", *operator_token_};
  EXPECT_EQ(FleetClient::Connect(server_->address(), std::chrono::seconds(3), no_cert).status().code(),
            StatusCode::kUnavailable)
      << "mutual TLS: a client without a certificate is refused too";
  ConnectionOptions wrong_ca = Mtls(*operator_token_);
  wrong_ca.tls_ca_file = *dir_ + "/foreign/ca.pem";
  EXPECT_EQ(FleetClient::Connect(server_->address(), std::chrono::seconds(3), wrong_ca).status().code(),
            StatusCode::kUnavailable)
      << "the client must not trust a server certificate of another CA";
}

TEST_F(SecurityE2eTest, APlainTextClientCannotTalkToTheTlsServer) {
  const auto c = FleetClient::Connect(server_->address(), std::chrono::seconds(3), ConnectionOptions{});
  EXPECT_EQ(c.status().code(), StatusCode::kUnavailable);
  const auto cli = RunCli({"--server", server_->address(), "--connect-timeout-ms", "2000", "health"});
  EXPECT_NE(cli.exit_code, 0);
}

TEST_F(SecurityE2eTest, AVehicleTokenCannotRegisterOrStreamAnotherVehicle) {
  auto ops = Client(Mtls(*operator_token_));
  auto car = Client(Mtls(*vehicle_token_));
  ASSERT_TRUE(ops && car);
  v1::RegisterVehicleRequest other;
  *other.mutable_vehicle() = ToProto(sim::DefaultCarRig("depot-car-1"));
  ASSERT_TRUE(ops->RegisterVehicle(other).ok());
  const std::vector<std::string> before = VehicleIds(ops.get());
  const uint64_t denied_before = Security().permission_denied();

  *other.mutable_vehicle() = ToProto(sim::DefaultCarRig("depot-car-2"));
  const auto registered = car->RegisterVehicle(other);
  EXPECT_EQ(registered.status().code(), StatusCode::kPermissionDenied);
  EXPECT_NE(registered.status().message().find("vehicle \"highway-fleet\" (role vehicle, scope highway-car-) may not "
                                               "call RegisterVehicle: vehicle \"depot-car-2\" is outside its scope"),
            std::string::npos)
      << registered.status().message();

  grpc::ClientContext context;
  auto stream = car->stub()->Ingest(&context);
  v1::IngestRequest open;
  open.mutable_open()->set_vehicle_id("depot-car-1");
  stream->Write(open);
  v1::IngestRequest message;
  message.mutable_message()->set_seq(1);
  message.mutable_message()->set_stamp_ns(1'000'000'000);
  message.mutable_message()->mutable_wheel_speed()->set_speed_mps(3.0);
  stream->Write(message);
  stream->WritesDone();
  v1::IngestResponse response;
  int responses = 0;
  while (stream->Read(&response)) ++responses;
  const grpc::Status finished = stream->Finish();
  EXPECT_EQ(finished.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_NE(finished.error_message().find("may not call Ingest: vehicle \"depot-car-1\" is outside its scope"),
            std::string::npos)
      << finished.error_message();
  EXPECT_EQ(responses, 0) << "a refused stream is not even acknowledged";

  EXPECT_EQ(VehicleIds(ops.get()), before);
  const auto status = ops->GetStatus();
  ASSERT_TRUE(status.ok());
  for (const auto& v : status->vehicles()) {
    if (v.vehicle_id() == "depot-car-1") {
      EXPECT_EQ(v.messages_accepted() + v.messages_rejected(), 0u);
    }
  }
  EXPECT_EQ(status->security().permission_denied(), denied_before + 2);
}

TEST_F(SecurityE2eTest, AViewerCannotSaveState) {
  auto viewer = Client(Mtls(*viewer_token_));
  ASSERT_TRUE(viewer);
  const auto saved = viewer->SaveState("viewer.fsstate");
  EXPECT_EQ(saved.status().code(), StatusCode::kPermissionDenied);
  EXPECT_NE(saved.status().message().find("viewer \"dashboard\" (role viewer, scope *) may not call SaveState"),
            std::string::npos)
      << saved.status().message();
  EXPECT_TRUE(testing::ReadFile(server_->state_dir() + "/viewer.fsstate").empty()) << "nothing was written";
  EXPECT_EQ(viewer->LoadState("viewer.fsstate").status().code(), StatusCode::kPermissionDenied);
  EXPECT_EQ(viewer->RunFinalOptimization("").status().code(), StatusCode::kPermissionDenied);
  EXPECT_EQ(viewer->FinishTrajectory("depot-car-1").status().code(), StatusCode::kPermissionDenied);
  EXPECT_TRUE(viewer->ListVehicles("").ok()) << "queries are a viewer's";
}

TEST_F(SecurityE2eTest, AClientCertificateAloneNamesItsPrincipal) {
  auto by_certificate = Client(Mtls(""));  // CN=fleetslam-client: a viewer of every map
  ASSERT_TRUE(by_certificate);
  const auto status = by_certificate->GetStatus();
  ASSERT_TRUE(status.ok()) << status.status().ToString();
  EXPECT_EQ(status->security().transport(), "mutual_tls");
  EXPECT_EQ(by_certificate->SaveState("cert.fsstate").status().code(), StatusCode::kPermissionDenied);
}

TEST_F(SecurityE2eTest, TheHappyPathOverMutualTlsWithTokens) {
  const std::string log = *dir_ + "/drive.log";
  ASSERT_EQ(RunCli({"sim", "--scenario", "highway:only=1", "--seed", "1", "--duration", "8", "-o", log}).exit_code, 0);
  const auto registered = RunCli(Cli(*vehicle_token_, {"register", "--from-log", log}));
  ASSERT_EQ(registered.exit_code, 0) << registered.out;
  const auto replay = RunCli(Cli(*vehicle_token_, {"replay", log, "--no-progress", "--json"}));
  ASSERT_EQ(replay.exit_code, 0) << replay.out;
  const auto summary = nlohmann::json::parse(replay.out);
  EXPECT_EQ(summary["sent"], summary["messages"]);
  EXPECT_EQ(summary["rejected"], 0);
  // The vehicle reads its own pose; a viewer (token in the environment this time) reads it too.
  EXPECT_EQ(RunCli(Cli(*vehicle_token_, {"pose", "highway-car-1"})).exit_code, 0);
  const std::string env = "FLEETSLAM_TLS_CA=" + Cert("ca.pem") + " FLEETSLAM_TLS_CERT=" + Cert("client.pem") +
                          " FLEETSLAM_TLS_KEY=" + Cert("client.key") + " FLEETSLAM_TOKEN=" + *viewer_token_ + " ";
  const auto pose = Shell(env + FLEETSLAM_CLI_BIN + " --server " + server_->address() + " pose highway-car-1 --json");
  ASSERT_EQ(pose.exit_code, 0) << pose.out;
  EXPECT_NE(pose.out.find("\"vehicle_id\": \"highway-car-1\""), std::string::npos) << pose.out;
  // ... but not the operator's work: finishing is refused to the vehicle, done by the operator.
  EXPECT_EQ(RunCli(Cli(*vehicle_token_, {"finish", "highway-car-1"})).exit_code, 1);
  EXPECT_EQ(RunCli(Cli(*operator_token_, {"finish", "highway-car-1"})).exit_code, 0);
  auto ops = Client(Mtls(*operator_token_));
  const auto status = ops->GetStatus();
  ASSERT_TRUE(status.ok());
  bool seen = false;
  for (const auto& v : status->vehicles()) {
    if (v.vehicle_id() != "highway-car-1") continue;
    seen = true;
    EXPECT_EQ(v.messages_accepted(), summary["messages"].get<uint64_t>());
  }
  EXPECT_TRUE(seen);
}

TEST_F(SecurityE2eTest, SighupReloadsTheTokensFile) {
  const std::string late = AddToken(*tokens_, "viewer", "late-viewer", {"*"});
  auto late_client = Client(Mtls(late));
  ASSERT_TRUE(late_client);
  EXPECT_EQ(late_client->ListVehicles("").status().code(), StatusCode::kUnauthenticated) << "not reloaded yet";
  const uint64_t reloads = Security().token_reloads();
  server_->Signal(SIGHUP);
  bool reloaded = false;
  for (int i = 0; i < 100 && !reloaded; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    reloaded = Security().token_reloads() > reloads;
  }
  ASSERT_TRUE(reloaded);
  EXPECT_TRUE(late_client->ListVehicles("").ok());

  // A broken file keeps the one in use.
  const std::string good = testing::ReadFile(*tokens_);
  std::ofstream(*tokens_) << "tokens:\n  - name: broken\n";
  server_->Signal(SIGHUP);
  bool failed = false;
  for (int i = 0; i < 100 && !failed; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    failed = Security().token_reload_failures() > 0;
  }
  EXPECT_TRUE(failed);
  EXPECT_NE(Security().last_reload_error().find("tokens[0]"), std::string::npos);
  EXPECT_TRUE(late_client->ListVehicles("").ok());

  // Revoked and reloaded: the token stops working.
  std::ofstream(*tokens_) << good;
  ASSERT_EQ(RunCli({"token", "revoke", "--file", *tokens_, "--name", "late-viewer"}).exit_code, 0);
  const uint64_t before = Security().token_reloads();
  server_->Signal(SIGHUP);
  for (int i = 0; i < 100 && Security().token_reloads() == before; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(late_client->ListVehicles("").status().code(), StatusCode::kUnauthenticated);
}

TEST(SecurityStartE2eTest, TheServerRefusesToStartWithoutTlsOrInsecure) {
  const std::string dir = testing::MakeTempDir();
  const auto refused = Shell(std::string(FLEETSLAM_SERVER_BIN) + " --config config/server.yaml --listen 127.0.0.1:0 " +
                             "--durability none --state-dir " + dir);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.out.find("no transport security"), std::string::npos) << refused.out;
  const auto no_tokens =
      Shell(std::string(FLEETSLAM_SERVER_BIN) + " --config config/server.yaml --listen 127.0.0.1:0 --durability none " +
            "--state-dir " + dir + " --tls-cert config/server.yaml --tls-key config/server.yaml");
  EXPECT_EQ(no_tokens.exit_code, 2);
  EXPECT_NE(no_tokens.out.find("server.tokens_file"), std::string::npos) << no_tokens.out;
}

TEST(SecurityStartE2eTest, TokensWorkOverPlainTextWhenInsecureIsExplicit) {
  const std::string dir = testing::MakeTempDir();
  const std::string tokens = dir + "/tokens.yaml";
  const std::string token = AddToken(tokens, "viewer", "local", {"*"});
  testing::ServerProcess server("config/server.yaml", {"--insecure", "--tokens", tokens, "--durability", "none"});
  ASSERT_TRUE(server.ready());
  auto anonymous = FleetClient::Connect(server.address(), std::chrono::seconds(5));
  ASSERT_TRUE(anonymous.ok());
  EXPECT_EQ((*anonymous)->GetStatus().status().code(), StatusCode::kUnauthenticated);
  auto viewer = FleetClient::Connect(server.address(), std::chrono::seconds(5), ConnectionOptions{"", "", "", token});
  ASSERT_TRUE(viewer.ok());
  const auto status = (*viewer)->GetStatus();
  ASSERT_TRUE(status.ok()) << status.status().ToString();
  EXPECT_EQ(status->security().transport(), "plain_text");
  EXPECT_EQ(status->security().unauthenticated(), 1u);
  // Health is not access-controlled (container and load-balancer checks carry no credential).
  const auto health = (*anonymous)->CheckHealth();
  ASSERT_TRUE(health.ok()) << health.status().ToString();
  EXPECT_TRUE(*health);
}


// server.limits (docs/security.md "Limits"): one principal (here the anonymous operator of a plain-text server)
// may hold one stream and send 100 messages/s; a second stream and a flood are refused RESOURCE_EXHAUSTED naming
// the limit, what was accepted before is kept, and the client resumes after a pause.
TEST(SecurityLimitsE2eTest, AFloodingPrincipalIsCutAtItsLimitsAndKeepsWhatWasAccepted) {
  const std::string dir = testing::MakeTempDir(), config = dir + "/limits.yaml";
  {
    std::ofstream out(config);
    out << "server:\n  limits:\n    max_streams_per_principal: 1\n    max_messages_per_s_per_principal: 100\n";
  }
  testing::ServerProcess server(config, {"--durability", "none"});
  ASSERT_TRUE(server.ready());
  auto client = FleetClient::Connect(server.address(), std::chrono::seconds(5));
  ASSERT_TRUE(client.ok());
  for (const char* id : {"flooder", "second"}) {
    v1::RegisterVehicleRequest r;
    *r.mutable_vehicle() = ToProto(sim::DefaultCarRig(id));
    ASSERT_TRUE((*client)->RegisterVehicle(r).ok());
  }
  const auto open_stream = [&](grpc::ClientContext* context, const std::string& id) {
    auto stream = (*client)->stub()->Ingest(context);
    v1::IngestRequest open;
    open.mutable_open()->set_vehicle_id(id);
    stream->Write(open);
    return stream;
  };
  const auto wheel = [](uint64_t seq) {
    v1::IngestRequest m;
    m.mutable_message()->set_seq(seq);
    m.mutable_message()->set_stamp_ns(static_cast<int64_t>(seq) * 10'000'000);
    m.mutable_message()->mutable_wheel_speed()->set_speed_mps(5.0);
    return m;
  };

  grpc::ClientContext first_context;
  auto first = open_stream(&first_context, "flooder");
  v1::IngestResponse response;
  ASSERT_TRUE(first->Read(&response)) << "the stream's opening ack";

  grpc::ClientContext second_context;
  auto second = open_stream(&second_context, "second");
  second->WritesDone();
  while (second->Read(&response)) {
  }
  const grpc::Status second_end = second->Finish();
  EXPECT_EQ(second_end.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(second_end.error_message().find("server.limits.max_streams_per_principal: principal \"anonymous\" "
                                            "already has 1 Ingest streams open"),
            std::string::npos)
      << second_end.error_message();

  // The flood: 1,000 messages as fast as they go; about one second's worth (100) is taken.
  for (uint64_t seq = 1; seq <= 1000; ++seq) {
    if (!first->Write(wheel(seq))) break;
  }
  first->WritesDone();
  while (first->Read(&response)) {
  }
  const grpc::Status flood_end = first->Finish();
  EXPECT_EQ(flood_end.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(flood_end.error_message().find("server.limits.max_messages_per_s_per_principal: principal "
                                           "\"anonymous\" sends more than 100 messages/s"),
            std::string::npos)
      << flood_end.error_message();

  auto status = (*client)->GetStatus();
  ASSERT_TRUE(status.ok());
  uint64_t accepted = 0;
  for (const auto& v : status->vehicles()) {
    if (v.vehicle_id() == "flooder") accepted = v.messages_accepted();
  }
  EXPECT_GE(accepted, 100u) << "the second's worth in hand";
  EXPECT_LT(accepted, 400u) << "the rest of the flood was refused";
  EXPECT_GE(status->security().limit_refusals(), 2u);
  EXPECT_EQ(status->security().open_streams(), 0u) << "both refused streams gave their places back";

  // After a pause the budget is back: the client resumes after its last accepted seq, and the data is whole.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  grpc::ClientContext resume_context;
  auto resume = open_stream(&resume_context, "flooder");
  ASSERT_TRUE(resume->Read(&response));
  const uint64_t last = response.ack().last_accepted_seq();
  EXPECT_EQ(last, accepted);
  for (uint64_t seq = last + 1; seq <= last + 50; ++seq) ASSERT_TRUE(resume->Write(wheel(seq)));
  resume->WritesDone();
  uint64_t final_seq = 0;
  while (resume->Read(&response)) {
    if (response.ack().final()) final_seq = response.ack().last_processed_seq();
  }
  EXPECT_TRUE(resume->Finish().ok());
  EXPECT_EQ(final_seq, last + 50);
}

}  // namespace
}  // namespace fleetslam
