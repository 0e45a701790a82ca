// Progress of a long CLI command on a terminal (`replay`, `run`, `dataset`, `sim`): one line on standard error,
// redrawn in place ("\r", the line, clear to its end) at most every 200 ms and left on screen by Finish():
//   replay: 12,345/40,000 messages 30.9% | data 12.3/40.0 s | 2,345 messages/s | 3.1x real time | ETA 0:12
// Quiet, nothing written at all, with --json or when standard error is not a terminal (TerminalWanted), so pipes,
// logs and scripts see only the command's own output.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace fleetslam {

struct ProgressCounts {
  uint64_t done = 0;
  uint64_t total = 0;          // 0: unknown (no percentage; the ETA from data time if that is known)
  double data_s = -1.0;        // data time reached: seconds since the data's first stamp; < 0 unknown
  double data_total_s = -1.0;  // the data's whole span; < 0 unknown
};

// The line without control characters (pure: for the display and its test). `phase` (may be empty) follows the
// label ("sim: simulating urban-loop"); before anything is done only the phase and the elapsed time are shown.
std::string FormatProgressLine(const std::string& label, const std::string& phase, const std::string& unit,
                               const ProgressCounts& counts, double elapsed_s);
// "0:07", "12:34", "1:02:03".
std::string FormatDuration(double seconds);

class ProgressLine {
 public:
  // Draws only when `enabled` (TerminalWanted is the CLI's rule). `out` is standard error but for tests.
  ProgressLine(std::string label, std::string unit, bool enabled, std::FILE* out = stderr);
  // Without Finish() (a command returning early on an error): the line is erased, not left half-way.
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  // Not --json, and `out` is a terminal.
  static bool TerminalWanted(bool json, std::FILE* out = stderr);
  bool enabled() const { return enabled_; }

  // A new step ("simulating", "writing"): the rate, the ETA and the elapsed time count from here.
  void SetPhase(const std::string& phase);
  // Thread-safe; draws when the last drawing is older than the interval.
  void Update(const ProgressCounts& counts);
  // Draws now, then a thread redraws every interval, with poll()'s counts when given (work running in other
  // threads), else the last Update's (the elapsed time moves on during a long single step).
  void Follow(std::function<ProgressCounts()> poll = {});
  // Stops following, draws the final line (with poll()'s counts once more, when following one) and ends it with
  // a newline (once; nothing when disabled).
  void Finish();
  // Erases the line being drawn, if any, so that a message printed now (cli::Fail's error, a warning) starts at
  // the beginning of its own line; the progress is drawn again below it at its next update.
  static void ClearForMessage();

 private:
  void DrawLocked(const ProgressCounts& counts);  // mu_ held
  void StopFollowing();
  void EraseLocked();  // mu_ held

  const std::string label_, unit_;
  const bool enabled_;
  std::FILE* const out_;
  std::chrono::steady_clock::time_point phase_start_ = std::chrono::steady_clock::now();
  static constexpr std::chrono::milliseconds kInterval{200};
  std::mutex mu_;
  std::condition_variable wake_;
  std::string phase_;
  ProgressCounts last_;
  std::chrono::steady_clock::time_point last_draw_{};
  bool finished_ = false;
  bool drawn_ = false;  // a line is on screen
  bool stop_following_ = false;
  std::function<ProgressCounts()> poll_;
  std::thread follower_;
};

}  // namespace fleetslam
