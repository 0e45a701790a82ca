// server.log_format: json (docs/operations.md): every line the real server writes from its start to its
// drain on SIGTERM is one JSON object with time, level, logger and message.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/server_process.h"

namespace fleetslam {
namespace {

TEST(LogFormatE2eTest, JsonLinesFromStartToShutdown) {
  const std::string dir = testing::MakeTempDir();
  std::ofstream(dir + "/server.yaml") << "server:\n  log_format: json\n  insecure: true\n  durability: log\n";
  // Started and stopped by the shell so that its standard output is the file the lines are read from.
  const std::string script =
      "cd " + dir +
      " && (" FLEETSLAM_SERVER_BIN
      " --config server.yaml --listen 127.0.0.1:0 --ready-file ready --state-dir state > out.log 2>&1 & "
      "pid=$!; for i in $(seq 300); do [ -s ready ] && break; sleep 0.1; done; "
      "kill -TERM $pid; wait $pid; echo $?)";
  const auto run = testing::RunShell(script);
  ASSERT_EQ(run.exit_code, 0);
  EXPECT_EQ(run.out, "0\n") << "fleetslam-server's exit status after SIGTERM";
  std::istringstream lines(testing::ReadFile(dir + "/out.log"));
  int n = 0;
  bool serving = false, draining = false;
  for (std::string line; std::getline(lines, line); ++n) {
    nlohmann::json j;
    ASSERT_NO_THROW(j = nlohmann::json::parse(line)) << "line " << n + 1 << " is not JSON: " << line;
    ASSERT_TRUE(j.is_object()) << line;
    for (const char* key : {"time", "level", "logger", "message"}) {
      ASSERT_TRUE(j.contains(key) && j[key].is_string()) << key << " missing in " << line;
    }
    EXPECT_EQ(j["logger"], "fleetslam-server") << line;
    const std::string message = j["message"];
    serving = serving || message.find("serving on 127.0.0.1:") != std::string::npos;
    draining = draining || message.find("received signal") != std::string::npos;
    if (message.find("server.insecure") != std::string::npos) {
      EXPECT_EQ(j["level"], "warning") << line;
    }
  }
  EXPECT_GE(n, 3);
  EXPECT_TRUE(serving) << "no \"serving on\" line";
  EXPECT_TRUE(draining) << "no \"received signal\" line";
}

}  // namespace
}  // namespace fleetslam
