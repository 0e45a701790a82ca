#include "client/progress.h"

#include <unistd.h>

#include <cmath>

namespace fleetslam {
namespace {

// The latest enabled line (a command draws one at a time), for ClearForMessage. Lock order: active_mu, then a
// line's mu_.
std::mutex active_mu;
ProgressLine* active = nullptr;

// 1234567 -> "1,234,567".
std::string Grouped(uint64_t n) {
  std::string digits = std::to_string(n), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

std::string Fixed(double v, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

}  // namespace

std::string FormatDuration(double seconds) {
  const long long s = static_cast<long long>(std::llround(std::max(0.0, seconds)));
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof text, "%lld:%02lld:%02lld", s / 3600, s / 60 % 60, s % 60);
  } else {
    std::snprintf(text, sizeof text, "%lld:%02lld", s / 60, s % 60);
  }
  return text;
}

std::string FormatProgressLine(const std::string& label, const std::string& phase, const std::string& unit,
                               const ProgressCounts& c, double elapsed_s) {
  std::string line = label + ":" + (phase.empty() ? "" : " " + phase);
  if (c.done == 0 && c.total == 0 && c.data_s < 0.0) return line + " " + FormatDuration(elapsed_s);
  line += " " + Grouped(c.done) + (c.total > 0 ? "/" + Grouped(c.total) : "") + " " + unit;
  if (c.total > 0) line += " " + Fixed(100.0 * static_cast<double>(c.done) / static_cast<double>(c.total), 1) + "%";
  if (c.data_s >= 0.0) {
    line += " | data " + Fixed(c.data_s, 1) + (c.data_total_s >= 0.0 ? "/" + Fixed(c.data_total_s, 1) : "") + " s";
  }
  if (elapsed_s < 0.5 || c.done == 0) return line;  // no rate from a first moment
  const double rate = static_cast<double>(c.done) / elapsed_s;
  line += " | " + Grouped(static_cast<uint64_t>(std::llround(rate))) + " " + unit + "/s";
  if (c.data_s > 0.0) line += " | " + Fixed(c.data_s / elapsed_s, 1) + "x real time";
  if (c.total > 0 && c.done < c.total) {
    line += " | ETA " + FormatDuration(static_cast<double>(c.total - c.done) / rate);
  } else if (c.total == 0 && c.data_s > 0.0 && c.data_total_s > c.data_s) {
    line += " | ETA " + FormatDuration((c.data_total_s - c.data_s) / (c.data_s / elapsed_s));
  }
  return line;
}

ProgressLine::ProgressLine(std::string label, std::string unit, bool enabled, std::FILE* out)
    : label_(std::move(label)), unit_(std::move(unit)), enabled_(enabled), out_(out) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> registry(active_mu);
  active = this;
}

ProgressLine::~ProgressLine() {
  StopFollowing();
  std::lock_guard<std::mutex> registry(active_mu);
  std::lock_guard<std::mutex> lock(mu_);
  if (!finished_) EraseLocked();
  if (active == this) active = nullptr;
}

void ProgressLine::ClearForMessage() {
  std::lock_guard<std::mutex> registry(active_mu);
  if (active == nullptr) return;
  std::lock_guard<std::mutex> lock(active->mu_);
  active->EraseLocked();
}

void ProgressLine::EraseLocked() {
  if (!drawn_) return;
  std::fputs("\r\x1b[K", out_);
  std::fflush(out_);
  drawn_ = false;
  last_draw_ = {};
}

void ProgressLine::StopFollowing() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_following_ = true;
  }
  wake_.notify_all();
  if (follower_.joinable()) follower_.join();
}

bool ProgressLine::TerminalWanted(bool json, std::FILE* out) { return !json && isatty(fileno(out)) == 1; }

void ProgressLine::SetPhase(const std::string& phase) {
  std::lock_guard<std::mutex> lock(mu_);
  phase_ = phase;
  phase_start_ = std::chrono::steady_clock::now();
  last_ = {};
  last_draw_ = {};  // shown at the next update
}

void ProgressLine::Update(const ProgressCounts& counts) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mu_);
  last_ = counts;
  if (finished_ || std::chrono::steady_clock::now() - last_draw_ < kInterval) return;
  DrawLocked(counts);
}

void ProgressLine::Follow(std::function<ProgressCounts()> poll) {
  if (!enabled_ || follower_.joinable()) return;
  poll_ = std::move(poll);
  const ProgressCounts first = poll_ ? poll_() : ProgressCounts{};
  {
    std::lock_guard<std::mutex> lock(mu_);  // the line appears at once, not when the thread first runs
    if (poll_) last_ = first;
    if (!finished_) DrawLocked(last_);
  }
  follower_ = std::thread([this, poll = poll_] {
    std::unique_lock<std::mutex> lock(mu_);
    while (!wake_.wait_for(lock, kInterval, [this] { return stop_following_; })) {
      if (poll) {
        lock.unlock();
        const ProgressCounts counts = poll();
        lock.lock();
        last_ = counts;
      }
      if (!finished_) DrawLocked(last_);
    }
  });
}

void ProgressLine::Finish() {
  StopFollowing();
  if (!enabled_) return;
  const ProgressCounts final_counts = poll_ && !finished_ ? poll_() : ProgressCounts{};
  std::lock_guard<std::mutex> lock(mu_);
  if (finished_) return;
  if (poll_) last_ = final_counts;
  DrawLocked(last_);
  std::fputc('\n', out_);
  std::fflush(out_);
  finished_ = true;
  drawn_ = false;
}

void ProgressLine::DrawLocked(const ProgressCounts& counts) {
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - phase_start_).count();
  const std::string line = FormatProgressLine(label_, phase_, unit_, counts, elapsed_s);
  // "\r", the line, then erase what a longer previous line left (ESC [ K: clear to the end of the line).
  std::fprintf(out_, "\r%s\x1b[K", line.c_str());
  std::fflush(out_);
  last_draw_ = std::chrono::steady_clock::now();
  drawn_ = true;
}

}  // namespace fleetslam
