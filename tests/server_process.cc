#include "tests/server_process.h"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace fleetslam::testing {
namespace {

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string MakeTempDir() {
  char tmpl[] = "/tmp/fleetslam_test_XXXXXX";
  const char* dir = mkdtemp(tmpl);
  return dir ? dir : "/tmp";
}

ServerProcess::ServerProcess(const std::string& config, const std::vector<std::string>& extra_args)
    : dir_(MakeTempDir()) {
  const std::string ready = dir_ + "/ready";
  std::vector<std::string> args = {FLEETSLAM_SERVER_BIN, "--config", config, "--ready-file", ready};
  if (std::find(extra_args.begin(), extra_args.end(), "--listen") == extra_args.end()) {
    args.insert(args.end(), {"--listen", "127.0.0.1:0"});
  }
  state_dir_ = dir_ + "/state";
  for (std::size_t i = 0; i + 1 < extra_args.size(); ++i) {
    if (extra_args[i] == "--state-dir") state_dir_ = extra_args[i + 1];
  }
  bool config_names_state_dir = false;
  if (config.rfind("config/", 0) != 0) {  // a test's own config may set server.state_dir itself
    config_names_state_dir = ReadFile(config).find("state_dir:") != std::string::npos;
  }
  if (std::find(extra_args.begin(), extra_args.end(), "--state-dir") == extra_args.end() && !config_names_state_dir) {
    args.insert(args.end(), {"--state-dir", state_dir_});
  }
  // Plain text on loopback unless the test secures the server itself (--tls-cert, or its own config's tls /
  // insecure keys): the shipped configs say neither, and a server with neither does not start (docs/security.md).
  const auto has = [&](const char* flag) {
    return std::find(extra_args.begin(), extra_args.end(), flag) != extra_args.end();
  };
  bool config_names_transport = false;
  if (config.rfind("config/", 0) != 0) {
    const std::string text = ReadFile(config);
    config_names_transport = text.find("tls:") != std::string::npos || text.find("insecure:") != std::string::npos;
  }
  if (!has("--tls-cert") && !has("--insecure") && !config_names_transport) args.push_back("--insecure");
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  if (posix_spawn(&pid_, FLEETSLAM_SERVER_BIN, nullptr, nullptr, argv.data(), environ) != 0) {
    pid_ = -1;
    return;
  }
  // Up to 60 s: a server recovering a large durable store on a loaded 2-core machine took 18-19 s (the crash
  // test); a server that exits is noticed at once.
  for (int i = 0; i < 1200; ++i) {
    std::ifstream f(ready);
    std::string address;
    if (f >> address && !address.empty()) {
      address_ = address;
      return;
    }
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

int ServerProcess::Terminate(double timeout_s) {
  if (pid_ <= 0) return -1;
  kill(pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return -1;
}

void ServerProcess::Kill() {
  if (pid_ <= 0) return;
  kill(pid_, SIGKILL);
  waitpid(pid_, nullptr, 0);
  pid_ = -1;
}

void ServerProcess::Signal(int sig) {
  if (pid_ > 0) kill(pid_, sig);
}

ServerProcess::~ServerProcess() {
  if (pid_ > 0 && Terminate(30.0) < 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
}

CommandResult RunCli(const std::vector<std::string>& args) {
  std::string cmd = Quote(FLEETSLAM_CLI_BIN);
  for (const auto& a : args) cmd += " " + Quote(a);
  return RunShell(cmd);
}

CommandResult RunShell(const std::string& command) {
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  char buffer[4096];
  std::size_t n;
  while ((n = fread(buffer, 1, sizeof(buffer), pipe)) > 0) result.out.append(buffer, n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

}  // namespace fleetslam::testing
