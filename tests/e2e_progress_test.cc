// The CLI's progress line (client/progress.h) as a user meets it: drawn on a terminal (a pseudo-terminal made by
// util-linux's `script`), absent when standard error is a file or with --json.
#include <gtest/gtest.h>

#include <string>

#include "tests/server_process.h"

namespace fleetslam {
namespace {

const std::string kSim = std::string(FLEETSLAM_CLI_BIN) + " sim --scenario demo-loop --seed 1 --duration 3";

TEST(ProgressE2eTest, DrawnOnATerminal) {
  if (testing::RunShell("command -v script > /dev/null").exit_code != 0) {
    GTEST_SKIP() << "util-linux's script is not installed: no pseudo-terminal to test on";
  }
  const std::string dir = testing::MakeTempDir();
  const auto run = testing::RunShell("script -qec '" + kSim + " -o " + dir + "/a.log' /dev/null");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  EXPECT_NE(run.out.find("\rsim: simulating demo-loop"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("\rsim: writing " + dir + "/a.log"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("messages 100.0% | data 3.0/3.0 s\x1b[K"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("wrote "), std::string::npos) << run.out;  // the summary after the line
  // --json: the document only, even on a terminal.
  const auto json = testing::RunShell("script -qec '" + kSim + " -o " + dir + "/b.log --json' /dev/null");
  ASSERT_EQ(json.exit_code, 0) << json.out;
  EXPECT_EQ(json.out.find("sim:"), std::string::npos) << json.out;
  EXPECT_EQ(json.out.find('\x1b'), std::string::npos) << json.out;
}

TEST(ProgressE2eTest, QuietWhenStandardErrorIsNotATerminal) {
  const std::string dir = testing::MakeTempDir();
  const auto run = testing::RunShell(kSim + " -o " + dir + "/a.log 2> " + dir + "/err.txt");
  ASSERT_EQ(run.exit_code, 0);
  EXPECT_EQ(testing::ReadFile(dir + "/err.txt"), "");
}

}  // namespace
}  // namespace fleetslam
