#include "core/engine/ingest_queue.h"

#include <utility>

namespace fleetslam {

IngestQueue::IngestQueue(std::string vehicle_id, std::size_t capacity, std::chrono::milliseconds enqueue_timeout,
                         uint64_t max_seq_gap)
    : vehicle_id_(std::move(vehicle_id)),
      capacity_(capacity),
      enqueue_timeout_(enqueue_timeout),
      max_seq_gap_(max_seq_gap) {}

StatusOr<uint64_t> IngestQueue::OpenStream() {
  MutexLock lock(&mu_);
  if (finished_) return FailedPrecondition(Where() + ": trajectory is finished");
  if (streaming_) return AlreadyExists(Where() + " already has an open Ingest stream");
  streaming_ = true;
  return counters_.last_accepted_seq;
}

void IngestQueue::CloseStream() {
  MutexLock lock(&mu_);
  streaming_ = false;
}

IngestQueue::Offered IngestQueue::Offer(SensorMessage message,
                                        const std::function<Status(const SensorMessage&)>& validate,
                                        Backpressure backpressure) {
  using Kind = AcceptOutcome::Kind;
  MutexLock lock(&mu_);
  if (finished_) return {{Kind::kStreamError, FailedPrecondition(Where() + ": trajectory is finished")}};
  if (message.seq != 0 && message.seq <= counters_.last_accepted_seq) return {{Kind::kDuplicate, Status::Ok()}};
  if (max_seq_gap_ > 0 && message.seq != 0 && message.seq - counters_.last_accepted_seq > max_seq_gap_) {
    ++counters_.messages_rejected;
    return {{Kind::kRejected,
             InvalidArgument("seq " + std::to_string(message.seq) + ": more than engine.limits.max_seq_gap (" +
                             std::to_string(max_seq_gap_) + ") ahead of the vehicle's last accepted seq " +
                             std::to_string(counters_.last_accepted_seq))}};
  }
  Status valid = validate(message);
  const std::string key = SensorKey(message);
  if (valid.ok()) {
    const auto it = last_stamp_ns_by_sensor_.find(key);
    if (it != last_stamp_ns_by_sensor_.end() && message.stamp_ns < it->second) {
      valid = InvalidArgument("stamp_ns: " + std::to_string(message.stamp_ns) + " is before the previous " + key +
                              " message's " + std::to_string(it->second) + " (time went backwards)");
    }
  }
  if (!valid.ok()) {
    ++counters_.messages_rejected;
    return {{Kind::kRejected, valid.WithContext("seq " + std::to_string(message.seq))}};
  }
  const auto deadline = std::chrono::steady_clock::now() + enqueue_timeout_;
  while (queue_.size() >= capacity_) {
    if (backpressure == Backpressure::kNone) {
      return {{Kind::kQueueFull,
               ResourceExhausted(Where() + ": processing queue full (" + std::to_string(capacity_) + " messages)")}};
    }
    if (backpressure == Backpressure::kWait) {
      changed_.Wait(&mu_);
    } else if (!changed_.WaitUntil(&mu_, deadline) && queue_.size() >= capacity_) {
      return {{Kind::kStreamError,
               ResourceExhausted(Where() + ": processing queue full (" + std::to_string(capacity_) + " messages) for " +
                                 std::to_string(enqueue_timeout_.count()) +
                                 " ms; resume from the last acknowledged seq")}};
    }
  }
  last_stamp_ns_by_sensor_[key] = message.stamp_ns;
  counters_.last_accepted_seq = message.seq;
  ++counters_.messages_accepted;
  queue_.push_back(std::move(message));
  const bool schedule = !scheduled_;
  scheduled_ = true;
  return {{Kind::kAccepted, Status::Ok()}, schedule};
}

void IngestQueue::CountRejected() {
  MutexLock lock(&mu_);
  ++counters_.messages_rejected;
}

std::optional<SensorMessage> IngestQueue::Pop() {
  std::optional<SensorMessage> message;
  {
    MutexLock lock(&mu_);
    if (queue_.empty()) return std::nullopt;
    message = std::move(queue_.front());
    queue_.pop_front();
  }
  changed_.NotifyAll();
  return message;
}

void IngestQueue::MarkProcessed(uint64_t seq) {
  {
    MutexLock lock(&mu_);
    counters_.last_processed_seq = seq;
    ++counters_.messages_processed;
  }
  changed_.NotifyAll();
}

bool IngestQueue::EndBatch() {
  MutexLock lock(&mu_);
  if (!queue_.empty()) return true;
  scheduled_ = false;
  return false;
}

void IngestQueue::Finish() {
  MutexLock lock(&mu_);
  finished_ = true;
}

void IngestQueue::Restore(const SessionCounters& counters) {
  MutexLock lock(&mu_);
  finished_ = true;
  counters_ = counters;
}

StatusOr<SessionCounters> IngestQueue::WaitProcessed(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  MutexLock lock(&mu_);
  const uint64_t target = counters_.messages_accepted;
  while (counters_.messages_processed < target) {
    if (!changed_.WaitUntil(&mu_, deadline) && counters_.messages_processed < target) {
      return Status(StatusCode::kDeadlineExceeded, Where() + ": processing did not finish within " +
                                                       std::to_string(timeout.count()) + " ms");
    }
  }
  return counters_;
}

IngestQueue::State IngestQueue::state() const {
  MutexLock lock(&mu_);
  return {counters_, finished_, streaming_, queue_.size()};
}

SessionCounters IngestQueue::counters() const {
  MutexLock lock(&mu_);
  return counters_;
}

bool IngestQueue::finished() const {
  MutexLock lock(&mu_);
  return finished_;
}

}  // namespace fleetslam
