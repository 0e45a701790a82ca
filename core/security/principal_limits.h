// What one caller may take of the server (issue "Limits"; docs/security.md "Limits"): concurrent Ingest streams
// in total and per principal, and each principal's message rate (a token bucket: max_messages_per_s refilled
// continuously, up to one second of it in hand). A refusal is RESOURCE_EXHAUSTED naming the `server.limits` key,
// so a flooding client is cut off at its own budget and the others' streams are not starved. The principal is
// the name AccessGuard authenticated (core/security/principal.h); without a tokens file every caller is the one
// operator "anonymous", and the per-principal limits are then the server's.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <string>

#include "core/common/mutex.h"
#include "core/common/status.h"

namespace fleetslam {

struct PrincipalLimitOptions {
  int max_streams = 1000;                     // Ingest streams open at once, all callers together
  int max_streams_per_principal = 256;        // ... of one principal
  double max_messages_per_s_per_principal = 50000.0;  // sensor messages per second of one principal; 0: no limit

  bool IsValid(std::string* error) const;
};

class PrincipalLimits {
 public:
  using Clock = std::chrono::steady_clock;

  explicit PrincipalLimits(const PrincipalLimitOptions& options) : options_(options) {}
  PrincipalLimits(const PrincipalLimits&) = delete;
  PrincipalLimits& operator=(const PrincipalLimits&) = delete;

  // An open stream's place, given back when destroyed.
  class StreamSlot {
   public:
    StreamSlot() = default;
    StreamSlot(StreamSlot&& other) noexcept : limits_(other.limits_), principal_(std::move(other.principal_)) {
      other.limits_ = nullptr;
    }
    StreamSlot& operator=(StreamSlot&&) = delete;
    StreamSlot(const StreamSlot&) = delete;
    ~StreamSlot();

   private:
    friend class PrincipalLimits;
    StreamSlot(PrincipalLimits* limits, std::string principal) : limits_(limits), principal_(std::move(principal)) {}
    PrincipalLimits* limits_ = nullptr;
    std::string principal_;
  };

  // A stream of `principal`, or RESOURCE_EXHAUSTED naming server.limits.max_streams[_per_principal].
  StatusOr<StreamSlot> OpenStream(const std::string& principal) FLEETSLAM_EXCLUDES(mu_);
  // One message of `principal` at `now`, or RESOURCE_EXHAUSTED naming server.limits.max_messages_per_s_per_principal.
  Status AdmitMessage(const std::string& principal, Clock::time_point now = Clock::now()) FLEETSLAM_EXCLUDES(mu_);

  int open_streams() const FLEETSLAM_EXCLUDES(mu_);
  uint64_t refusals() const FLEETSLAM_EXCLUDES(mu_);

 private:
  void CloseStream(const std::string& principal) FLEETSLAM_EXCLUDES(mu_);

  struct Budget {
    int streams = 0;
    double tokens = 0.0;
    Clock::time_point refilled{};
    bool started = false;
  };
  const PrincipalLimitOptions options_;
  mutable Mutex mu_;
  std::map<std::string, Budget> budgets_ FLEETSLAM_GUARDED_BY(mu_);
  int streams_ FLEETSLAM_GUARDED_BY(mu_) = 0;
  uint64_t refusals_ FLEETSLAM_GUARDED_BY(mu_) = 0;
};

}  // namespace fleetslam
