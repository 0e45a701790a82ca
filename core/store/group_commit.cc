#include "core/store/group_commit.h"

#include <algorithm>
#include <utility>

namespace fleetslam {

GroupCommitter::GroupCommitter(DurableStore* store, GroupCommitOptions options)
    : store_(store), options_(options), store_name_(store->Describe()), thread_([this] { Run(); }) {}

GroupCommitter::~GroupCommitter() {
  {
    MutexLock lock(&mu_);
    stopping_ = true;
  }
  work_.NotifyAll();
  thread_.join();
}

uint64_t GroupCommitter::Submit(LogRecord record) {
  uint64_t ticket;
  {
    MutexLock lock(&mu_);
    queue_.push_back(std::move(record));
    ticket = ++last_ticket_;
  }
  work_.NotifyOne();
  return ticket;
}

Status GroupCommitter::WaitDurable(uint64_t ticket, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  MutexLock lock(&mu_);
  if (ticket > last_ticket_) {
    return InvalidArgument("store " + store_name_ + ": ticket " + std::to_string(ticket) +
                           " was never issued (the last is " + std::to_string(last_ticket_) + ")");
  }
  while (durable_ticket_ < ticket && std::chrono::steady_clock::now() < deadline) {
    durable_.WaitUntil(&mu_, deadline);
  }
  if (durable_ticket_ >= ticket) return Status::Ok();
  if (!health_.ok()) return health_;
  return Status(StatusCode::kDeadlineExceeded, "store " + store_name_ + ": commit of ticket " +
                                                   std::to_string(ticket) + " not durable after " +
                                                   std::to_string(timeout.count()) + " ms");
}

uint64_t GroupCommitter::last_ticket() const {
  MutexLock lock(&mu_);
  return last_ticket_;
}

Status GroupCommitter::health() const {
  MutexLock lock(&mu_);
  return health_;
}

uint64_t GroupCommitter::durable_seq(const std::string& vehicle_id) const {
  MutexLock lock(&mu_);
  const auto it = durable_seq_.find(vehicle_id);
  return it == durable_seq_.end() ? 0 : it->second;
}

GroupCommitStats GroupCommitter::stats() const {
  MutexLock lock(&mu_);
  GroupCommitStats stats = stats_;
  stats.pending = queue_.size() + in_flight_;
  return stats;
}

void GroupCommitter::Run() {
  const std::size_t max_batch = std::max<std::size_t>(1, options_.max_batch_records);
  std::chrono::milliseconds backoff = options_.retry_initial;
  for (;;) {
    std::vector<LogRecord> batch;
    {
      MutexLock lock(&mu_);
      while (!stopping_ && queue_.empty()) work_.Wait(&mu_);
      if (queue_.empty()) return;  // stopping, and everything is durable
      const std::size_t n = std::min(queue_.size(), max_batch);
      batch.reserve(n);
      for (std::size_t i = 0; i < n; ++i) {
        batch.push_back(std::move(queue_.front()));
        queue_.pop_front();
      }
      in_flight_ = n;
    }
    // Submits go on queueing while this syncs; they form the next batch.
    const auto start = std::chrono::steady_clock::now();
    const Status status = store_->Append(&batch);
    const double duration_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    MutexLock lock(&mu_);
    Finish(&batch, status, duration_ms);
    durable_.NotifyAll();
    if (status.ok()) {
      backoff = options_.retry_initial;
      continue;
    }
    // Stopping while the store fails: this was the one more attempt. The queued records were never
    // acknowledged, so leaving them is no broken promise, and the destructor must not hang on a full disk.
    if (stopping_) return;
    const auto retry_at = std::chrono::steady_clock::now() + backoff;
    while (!stopping_ && std::chrono::steady_clock::now() < retry_at) work_.WaitUntil(&mu_, retry_at);
    backoff = std::min(std::max(backoff * 2, std::chrono::milliseconds(1)), options_.retry_max);
  }
}

void GroupCommitter::Finish(std::vector<LogRecord>* batch, const Status& status, double duration_ms) {
  in_flight_ = 0;
  if (!status.ok()) {
    // Back to the queue's front, ahead of what was submitted meanwhile, so ticket order holds on the retry.
    for (auto it = batch->rbegin(); it != batch->rend(); ++it) {
      it->lsn = 0;
      queue_.push_front(std::move(*it));
    }
    ++stats_.failed_commits;
    health_ = status;
    return;
  }
  durable_ticket_ += batch->size();
  for (const LogRecord& r : *batch) {
    if (r.kind != LogRecordKind::kMessage) continue;
    uint64_t& seq = durable_seq_[r.vehicle_id];
    seq = std::max(seq, r.seq);
  }
  ++stats_.commits;
  stats_.records += batch->size();
  stats_.last_commit_ms = duration_ms;
  stats_.max_commit_ms = std::max(stats_.max_commit_ms, duration_ms);
  stats_.max_batch = std::max<uint64_t>(stats_.max_batch, batch->size());
  health_ = Status::Ok();
}

}  // namespace fleetslam
