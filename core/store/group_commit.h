// Group commit over a DurableStore: producers (one Ingest stream per vehicle, the registration and
// finish RPCs) queue records without waiting; one committer thread writes everything queued while the
// previous commit synced in a single Append, so the cost is one flush per batch, not per message. A record
// once submitted is never dropped: when the store fails (a full disk, a read-only file) the batch stays queued
// and is retried with exponential backoff, health() says why, and waiters time out naming the reason.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "core/common/mutex.h"
#include "core/common/status.h"
#include "core/store/durable_store.h"

namespace fleetslam {

struct GroupCommitOptions {
  std::size_t max_batch_records = 4096;                 // one Append holds at most this many records
  std::chrono::milliseconds retry_initial{20};          // first wait after a failed commit
  std::chrono::milliseconds retry_max{2000};            // the backoff doubles up to this
};

struct GroupCommitStats {
  uint64_t commits = 0;           // successful Appends
  uint64_t records = 0;           // records made durable
  uint64_t failed_commits = 0;    // Appends that failed (each retried)
  uint64_t pending = 0;           // records queued, not yet durable
  double last_commit_ms = 0.0;    // duration of the latest successful Append
  double max_commit_ms = 0.0;
  uint64_t max_batch = 0;         // the largest batch committed
};

class GroupCommitter {
 public:
  GroupCommitter(DurableStore* store, GroupCommitOptions options);  // `store` outlives this
  // Commits what is queued (while the store accepts it) and stops the thread.
  ~GroupCommitter();
  GroupCommitter(const GroupCommitter&) = delete;
  GroupCommitter& operator=(const GroupCommitter&) = delete;

  // Queues one record and returns its ticket (1, 2, ... in submission order). Never fails and never waits
  // for the disk. Records are committed in ticket order.
  uint64_t Submit(LogRecord record) FLEETSLAM_EXCLUDES(mu_);
  // Waits until every record with a ticket <= `ticket` is durable: OK, or (after `timeout`) DEADLINE_EXCEEDED
  // when the store is merely slow, or the store's failure (RESOURCE_EXHAUSTED / UNAVAILABLE, with its reason)
  // when commits are failing.
  Status WaitDurable(uint64_t ticket, std::chrono::milliseconds timeout) FLEETSLAM_EXCLUDES(mu_);
  // The latest ticket submitted (0 before the first).
  uint64_t last_ticket() const FLEETSLAM_EXCLUDES(mu_);

  // OK while commits succeed; the latest failure from the first failed commit until a retry succeeds.
  Status health() const FLEETSLAM_EXCLUDES(mu_);
  // Highest seq of the vehicle's durable kMessage records (0 when none).
  uint64_t durable_seq(const std::string& vehicle_id) const FLEETSLAM_EXCLUDES(mu_);
  GroupCommitStats stats() const FLEETSLAM_EXCLUDES(mu_);

 private:
  void Run() FLEETSLAM_EXCLUDES(mu_);
  // Records the outcome of one Append of `batch` (taken from the queue's front) that took `duration_ms`.
  void Finish(std::vector<LogRecord>* batch, const Status& status, double duration_ms) FLEETSLAM_REQUIRES(mu_);

  DurableStore* const store_;
  const GroupCommitOptions options_;
  const std::string store_name_;  // store_->Describe(), for messages
  mutable Mutex mu_;
  CondVar work_;     // a record queued, or stopping
  CondVar durable_;  // a commit succeeded or failed
  std::deque<LogRecord> queue_ FLEETSLAM_GUARDED_BY(mu_);  // tickets durable_ticket_ + in_flight_ + 1, ...
  std::size_t in_flight_ FLEETSLAM_GUARDED_BY(mu_) = 0;    // records taken from the queue by the running Append
  uint64_t last_ticket_ FLEETSLAM_GUARDED_BY(mu_) = 0;
  uint64_t durable_ticket_ FLEETSLAM_GUARDED_BY(mu_) = 0;
  Status health_ FLEETSLAM_GUARDED_BY(mu_);
  std::map<std::string, uint64_t> durable_seq_ FLEETSLAM_GUARDED_BY(mu_);
  GroupCommitStats stats_ FLEETSLAM_GUARDED_BY(mu_);
  bool stopping_ FLEETSLAM_GUARDED_BY(mu_) = false;
  std::thread thread_;
};

}  // namespace fleetslam
