// One vehicle's ingest queue: the messages accepted and not yet processed, in acceptance order, with the
// checks that decide acceptance (duplicate sequence numbers, time going backwards per sensor, a full queue),
// the stream slot and the counters an acknowledgement reports. Producers are the vehicle's Ingest stream (or
// `fleetslam run`'s reader); the consumer is the one worker task that owns the vehicle's processing.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "core/common/mutex.h"
#include "core/common/status.h"
#include "core/engine/engine_types.h"
#include "core/sensor/sensor_data.h"

namespace fleetslam {

class IngestQueue {
 public:
  // `max_seq_gap` (engine.limits.max_seq_gap): how far a message's seq may lie ahead of the last accepted one
  // (of 0 for the vehicle's first message); 0 = no limit.
  IngestQueue(std::string vehicle_id, std::size_t capacity, std::chrono::milliseconds enqueue_timeout,
              uint64_t max_seq_gap = 0);
  IngestQueue(const IngestQueue&) = delete;
  IngestQueue& operator=(const IngestQueue&) = delete;

  // A vehicle has at most one open stream; OpenStream returns its last accepted seq (where to resume).
  StatusOr<uint64_t> OpenStream() FLEETSLAM_EXCLUDES(mu_);
  void CloseStream() FLEETSLAM_EXCLUDES(mu_);

  struct Offered {
    AcceptOutcome outcome;
    bool schedule = false;  // accepted into an idle queue: the caller schedules a worker task, which owns it
  };
  // Duplicate check, then the seq gap (a seq more than max_seq_gap ahead is rejected: one bad seq must not make
  // every later message a "duplicate"), then `validate` (content, called with the queue's lock held: keep it
  // pure and cheap), then time order per sensor (SensorKey), then waiting for space as `backpressure` says.
  Offered Offer(SensorMessage message, const std::function<Status(const SensorMessage&)>& validate,
                Backpressure backpressure) FLEETSLAM_EXCLUDES(mu_);
  void CountRejected() FLEETSLAM_EXCLUDES(mu_);

  // Consumer side (the worker task that owns the queue). Pop takes the oldest message, nullopt when empty.
  std::optional<SensorMessage> Pop() FLEETSLAM_EXCLUDES(mu_);
  void MarkProcessed(uint64_t seq) FLEETSLAM_EXCLUDES(mu_);
  // Ends the worker task's batch: true when messages are waiting (the caller schedules the next task), false
  // when the queue is empty (the task gives the queue up; the next Offer schedules a new one).
  bool EndBatch() FLEETSLAM_EXCLUDES(mu_);

  // Closes the queue for further data (a finished trajectory, or one restored with `counters`).
  void Finish() FLEETSLAM_EXCLUDES(mu_);
  void Restore(const SessionCounters& counters) FLEETSLAM_EXCLUDES(mu_);
  // Waits until every message accepted before the call is processed; DEADLINE_EXCEEDED after `timeout`.
  StatusOr<SessionCounters> WaitProcessed(std::chrono::milliseconds timeout) FLEETSLAM_EXCLUDES(mu_);

  struct State {
    SessionCounters counters;
    bool finished = false;
    bool streaming = false;
    std::size_t depth = 0;
  };
  State state() const FLEETSLAM_EXCLUDES(mu_);
  SessionCounters counters() const FLEETSLAM_EXCLUDES(mu_);
  bool finished() const FLEETSLAM_EXCLUDES(mu_);

 private:
  std::string Where() const { return "vehicle \"" + vehicle_id_ + "\""; }

  const std::string vehicle_id_;
  const std::size_t capacity_;
  const std::chrono::milliseconds enqueue_timeout_;
  const uint64_t max_seq_gap_;
  mutable Mutex mu_;
  CondVar changed_;  // space freed or a message processed
  std::deque<SensorMessage> queue_ FLEETSLAM_GUARDED_BY(mu_);
  bool scheduled_ FLEETSLAM_GUARDED_BY(mu_) = false;
  bool finished_ FLEETSLAM_GUARDED_BY(mu_) = false;
  bool streaming_ FLEETSLAM_GUARDED_BY(mu_) = false;
  SessionCounters counters_ FLEETSLAM_GUARDED_BY(mu_);
  std::map<std::string, int64_t> last_stamp_ns_by_sensor_ FLEETSLAM_GUARDED_BY(mu_);
};

}  // namespace fleetslam
