#include "client/commands/cli_util.h"

#include <google/protobuf/util/json_util.h>

#include <cstdlib>
#include <iostream>

#include "client/commands/commands.h"
#include "client/progress.h"

namespace fleetslam::cli {

std::unique_ptr<FleetClient> ConnectOrReport(const Global& g) {
  ConnectionOptions connection;
  connection.tls_ca_file = g.tls_ca;
  connection.tls_cert_file = g.tls_cert;
  connection.tls_key_file = g.tls_key;
  connection.token = g.token;
  auto client = FleetClient::Connect(g.server, std::chrono::milliseconds(g.connect_timeout_ms), connection);
  if (!client.ok()) {
    Fail("connect", client.status());
    return nullptr;
  }
  return std::move(*client);
}

int Fail(const std::string& what, const fleetslam::Status& status) {
  ProgressLine::ClearForMessage();  // the error on its own line, not after a half-drawn progress line
  std::fprintf(stderr, "fleetslam: %s: %s\n", what.c_str(), status.ToString().c_str());
  return 1;
}

void PrintJson(const nlohmann::json& j) { std::cout << j.dump(2) << std::endl; }

nlohmann::ordered_json MessageJson(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;     // "messages_accepted", as in the proto, not "messagesAccepted"
  options.always_print_primitive_fields = true;  // zeros and empty lists too
  std::string text;
  const auto printed = google::protobuf::util::MessageToJsonString(message, &text, options);
  if (!printed.ok()) {  // only for what the API has none of (Any without a type resolver): a programmer error
    std::fprintf(stderr, "fleetslam: %s as JSON: %s\n", message.GetTypeName().c_str(), printed.ToString().c_str());
    std::abort();
  }
  return nlohmann::ordered_json::parse(text);
}

void PrintMessageJson(const google::protobuf::Message& message, const nlohmann::ordered_json& cli_keys) {
  nlohmann::ordered_json j = cli_keys;
  const nlohmann::ordered_json fields = MessageJson(message);
  for (auto it = fields.begin(); it != fields.end(); ++it) j[it.key()] = it.value();
  std::cout << j.dump(2) << std::endl;
}

}  // namespace fleetslam::cli
