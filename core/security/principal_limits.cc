#include "core/security/principal_limits.h"

#include <algorithm>
#include <cstdio>

#include "core/common/option_checks.h"

namespace fleetslam {

bool PrincipalLimitOptions::IsValid(std::string* error) const {
  return OptionChecks(error)
      .AtLeast("max_streams", max_streams, 1)
      .AtLeast("max_streams_per_principal", max_streams_per_principal, 1)
      .AtMost("max_streams_per_principal", max_streams_per_principal, "max_streams", max_streams)
      .NonNegative("max_messages_per_s_per_principal", max_messages_per_s_per_principal)
      .ok();
}

PrincipalLimits::StreamSlot::~StreamSlot() {
  if (limits_) limits_->CloseStream(principal_);
}

StatusOr<PrincipalLimits::StreamSlot> PrincipalLimits::OpenStream(const std::string& principal) {
  MutexLock lock(&mu_);
  if (streams_ >= options_.max_streams) {
    ++refusals_;
    return ResourceExhausted("server.limits.max_streams: the server already serves " +
                             std::to_string(options_.max_streams) + " Ingest streams");
  }
  Budget& b = budgets_[principal];
  if (b.streams >= options_.max_streams_per_principal) {
    ++refusals_;
    return ResourceExhausted("server.limits.max_streams_per_principal: principal \"" + principal + "\" already has " +
                             std::to_string(options_.max_streams_per_principal) + " Ingest streams open");
  }
  ++b.streams;
  ++streams_;
  return StreamSlot(this, principal);
}

void PrincipalLimits::CloseStream(const std::string& principal) {
  MutexLock lock(&mu_);
  --streams_;
  const auto it = budgets_.find(principal);
  if (it != budgets_.end()) --it->second.streams;
}

Status PrincipalLimits::AdmitMessage(const std::string& principal, Clock::time_point now) {
  const double rate = options_.max_messages_per_s_per_principal;
  if (rate <= 0.0) return Status::Ok();
  MutexLock lock(&mu_);
  Budget& b = budgets_[principal];
  if (!b.started) {  // a principal starts with one second of messages in hand
    b.started = true;
    b.tokens = rate;
    b.refilled = now;
  } else if (now > b.refilled) {
    b.tokens = std::min(rate, b.tokens + rate * std::chrono::duration<double>(now - b.refilled).count());
    b.refilled = now;
  }
  if (b.tokens < 1.0) {
    ++refusals_;
    char text[64];
    std::snprintf(text, sizeof(text), "%g", rate);
    return ResourceExhausted("server.limits.max_messages_per_s_per_principal: principal \"" + principal +
                             "\" sends more than " + text + " messages/s; resume after a pause (the last acknowledged "
                             "seq is kept)");
  }
  b.tokens -= 1.0;
  return Status::Ok();
}

int PrincipalLimits::open_streams() const {
  MutexLock lock(&mu_);
  return streams_;
}

uint64_t PrincipalLimits::refusals() const {
  MutexLock lock(&mu_);
  return refusals_;
}

}  // namespace fleetslam
