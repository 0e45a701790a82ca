// Test helpers that run the real binaries: fleetslam-server on a free loopback port, and the fleetslam CLI.
#pragma once

#include <string>
#include <sys/types.h>
#include <vector>

namespace fleetslam::testing {

// Starts fleetslam-server with `config` (and `extra_args`) on 127.0.0.1:0 (unless they name a --listen) and
// waits for its ready file (up to 60 s; not ready() if it exits or takes longer). Unless
// `extra_args` name a --state-dir, the server's state (its durable store included) goes to a fresh temporary
// directory, so tests never share a store or write into the source tree. Unless `extra_args` name --tls-cert or
// --insecure (or a test's own config says tls: or insecure:), --insecure is passed: plain text on loopback.
class ServerProcess {
 public:
  explicit ServerProcess(const std::string& config = "config/server.yaml", const std::vector<std::string>& extra_args = {});
  ~ServerProcess();  // SIGTERM if still running
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  bool ready() const { return !address_.empty(); }
  const std::string& address() const { return address_; }
  // Sends SIGTERM and returns the exit status (or -1 if it did not exit within `timeout_s`).
  int Terminate(double timeout_s = 30.0);
  // SIGKILL, as a crash or an OOM kill would: no shutdown code runs. Returns once the process is gone.
  void Kill();
  // Sends `sig` (e.g. SIGHUP: reload the tokens file) to the running server.
  void Signal(int sig);
  const std::string& state_dir() const { return state_dir_; }

 private:
  pid_t pid_ = -1;
  std::string address_;
  std::string dir_;
  std::string state_dir_;
};

struct CommandResult {
  int exit_code = -1;
  std::string out;  // standard output (standard error goes to the test's log)
};

// Runs a shell command line (from the working directory) and returns its exit code and standard output.
CommandResult RunShell(const std::string& command);

// Runs the fleetslam CLI with `args` and returns its exit code and standard output.
CommandResult RunCli(const std::vector<std::string>& args);

// The whole file (empty when it cannot be read).
std::string ReadFile(const std::string& path);

// A fresh temporary directory for one test.
std::string MakeTempDir();

}  // namespace fleetslam::testing
