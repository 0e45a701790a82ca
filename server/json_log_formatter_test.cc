#include "server/json_log_formatter.h"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

namespace fleetslam {
namespace {

std::vector<nlohmann::json> Lines(const std::string& text) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));  // throws if not JSON
  return lines;
}

TEST(JsonLogFormatterTest, OneObjectPerLineWithTimeLevelLoggerMessage) {
  std::ostringstream out;
  spdlog::logger logger("fleetslam-server", std::make_shared<spdlog::sinks::ostream_sink_mt>(out));
  logger.set_formatter(std::make_unique<JsonLogFormatter>());
  logger.set_level(spdlog::level::debug);
  logger.info("serving on {}", "127.0.0.1:50051");
  logger.warn("a \"quoted\" word,\na second line\tand a tab");
  logger.error("bad byte \xff here");
  logger.trace("below the level: not written");
  const auto lines = Lines(out.str());
  ASSERT_EQ(lines.size(), 3u) << out.str();
  EXPECT_EQ(lines[0]["level"], "info");
  EXPECT_EQ(lines[0]["logger"], "fleetslam-server");
  EXPECT_EQ(lines[0]["message"], "serving on 127.0.0.1:50051");
  EXPECT_TRUE(lines[0]["thread"].is_number_unsigned());
  EXPECT_TRUE(
      std::regex_match(lines[0]["time"].get<std::string>(), std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{6}Z)")))
      << lines[0]["time"];
  EXPECT_EQ(lines[1]["level"], "warning");
  EXPECT_EQ(lines[1]["message"], "a \"quoted\" word,\na second line\tand a tab");
  EXPECT_EQ(lines[2]["level"], "error");
  EXPECT_EQ(lines[2]["message"], "bad byte \xef\xbf\xbd here");  // U+FFFD
  // Keys in a fixed order, so the lines read the same in a terminal.
  EXPECT_EQ(out.str().rfind("{\"time\":\"", 0), 0u) << out.str();
}

TEST(JsonLogFormatterTest, TimeIsUtc) {
  spdlog::details::log_msg msg("fleetslam-server", spdlog::level::info, "x");
  msg.time = spdlog::log_clock::time_point(std::chrono::microseconds(1766400264123456));  // 2025-12-22 10:44:24 UTC
  spdlog::memory_buf_t buf;
  JsonLogFormatter().format(msg, buf);
  const auto j = nlohmann::json::parse(std::string(buf.data(), buf.size()));
  EXPECT_EQ(j["time"], "2025-12-22T10:44:24.123456Z");
}

TEST(JsonLogFormatterTest, ConfigureServerLogNamesTheDefaultLogger) {
  ConfigureServerLog("json", "warn");
  EXPECT_EQ(spdlog::default_logger()->name(), "fleetslam-server");
  EXPECT_EQ(spdlog::default_logger()->level(), spdlog::level::warn);
  ConfigureServerLog("text", "info");
  EXPECT_EQ(spdlog::default_logger()->level(), spdlog::level::info);
}

}  // namespace
}  // namespace fleetslam
