#include "core/config/server_config.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace fleetslam {
namespace {

TEST(ServerConfigTest, EveryShippedConfigFileLoads) {
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator("config")) {
    if (entry.path().extension() != ".yaml") continue;
    if (entry.path().filename().string().rfind("server", 0) != 0) continue;
    const auto config = LoadServerConfig(entry.path().string());
    EXPECT_TRUE(config.ok()) << entry.path() << ": " << config.status().ToString();
    ++loaded;
  }
  EXPECT_GE(loaded, 1) << "no config/server*.yaml found (tests run from the repository root)";
}

TEST(ServerConfigTest, EmptyFileGivesTheDocumentedDefaults) {
  const auto config = ParseServerConfig("", "empty.yaml");
  ASSERT_TRUE(config.ok());
  EXPECT_EQ(config->server.listen_address, "127.0.0.1:50051");
  EXPECT_DOUBLE_EQ(config->engine.grid.resolution_m, 0.2);
}

TEST(ServerConfigTest, ReadsValues) {
  const auto config = ParseServerConfig(
      "server:\n  listen: 0.0.0.0:6000\n  ack_every: 4\nengine:\n  worker_threads: 3\n  grid:\n    resolution_m: 0.5\n"
      "  world:\n    geodetic_origin: {latitude_deg: 57.7, longitude_deg: 11.9}\n",
      "x.yaml");
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  EXPECT_EQ(config->server.listen_address, "0.0.0.0:6000");
  EXPECT_EQ(config->server.ack_every, 4);
  EXPECT_EQ(config->engine.worker_threads, 3);
  EXPECT_DOUBLE_EQ(config->engine.grid.resolution_m, 0.5);
  EXPECT_DOUBLE_EQ(config->engine.default_origin.latitude_deg, 57.7);
}

TEST(ServerConfigTest, UnknownKeysAreErrorsWithFileKeyAndLine) {
  const auto config = ParseServerConfig("server:\n  ack_every: 4\nengine:\n  grid:\n    resolutoin_m: 0.5\n", "my.yaml");
  ASSERT_FALSE(config.ok());
  EXPECT_EQ(config.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(config.status().message().find("my.yaml:5: engine.grid.resolutoin_m: unknown key"), std::string::npos)
      << config.status().message();
}

TEST(ServerConfigTest, TypeAndRangeErrorsNameTheKey) {
  auto c = ParseServerConfig("engine:\n  worker_threads: many\n", "t.yaml");
  EXPECT_NE(c.status().message().find("t.yaml:2: engine.worker_threads"), std::string::npos) << c.status().message();
  c = ParseServerConfig("engine:\n  grid:\n    resolution_m: -1\n", "t.yaml");
  EXPECT_NE(c.status().message().find("engine.grid.resolution_m: -1 outside"), std::string::npos) << c.status().message();
  c = ParseServerConfig("server: [1, 2]\n", "t.yaml");
  EXPECT_FALSE(c.ok());
  c = ParseServerConfig("server:\n  log_level: loud\n", "t.yaml");
  EXPECT_NE(c.status().message().find("log_level"), std::string::npos);
  c = ParseServerConfig("server: {listen: [\n", "t.yaml");
  EXPECT_NE(c.status().message().find("YAML syntax error"), std::string::npos);
}

}  // namespace
}  // namespace fleetslam
