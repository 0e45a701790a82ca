#include "api/durable_ingest.h"

#include <spdlog/spdlog.h>

#include "api/state_file.h"

namespace fleetslam {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int64_t UnixMillisNow() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Settled: every vehicle of the map is finished, so nothing can change it but a new vehicle.
bool Settled(const EngineState& state) {
  for (const SavedVehicle& v : state.vehicles) {
    if (!v.finished) return false;
  }
  return true;
}

}  // namespace

DurableIngest::DurableIngest(DurableStore* store, Status store_error, GroupCommitOptions options)
    : store_(store),
      store_error_(std::move(store_error)),
      committer_(store ? std::make_unique<GroupCommitter>(store, options) : nullptr) {}

DurableIngest::~DurableIngest() { StopCheckpoints(); }

Status DurableIngest::health() const {
  if (!committer_) return store_error_;
  return committer_->health();
}

uint64_t DurableIngest::Submit(LogRecord record) {
  if (!committer_) return 0;
  {
    MutexLock lock(&mu_);
    ++map_generation_[record.map_id];
  }
  return committer_->Submit(std::move(record));
}

uint64_t DurableIngest::LogRegistration(const v1::RegisterVehicleRequest& request, const std::string& map_id) {
  LogRecord r;
  r.kind = LogRecordKind::kRegistration;
  r.map_id = map_id;
  r.vehicle_id = request.vehicle().vehicle_id();
  r.payload = request.SerializeAsString();
  return Submit(std::move(r));
}

uint64_t DurableIngest::LogMessage(const std::string& vehicle_id, const std::string& map_id,
                                   const v1::SensorMessage& message) {
  LogRecord r;
  r.kind = LogRecordKind::kMessage;
  r.map_id = map_id;
  r.vehicle_id = vehicle_id;
  r.seq = message.seq();
  r.payload = message.SerializeAsString();
  return Submit(std::move(r));
}

uint64_t DurableIngest::LogFinish(const std::string& vehicle_id, const std::string& map_id) {
  LogRecord r;
  r.kind = LogRecordKind::kFinish;
  r.map_id = map_id;
  r.vehicle_id = vehicle_id;
  return Submit(std::move(r));
}

uint64_t DurableIngest::LogFinalOptimization(const std::string& map_id) {
  LogRecord r;
  r.kind = LogRecordKind::kMapEvent;
  r.map_id = map_id;
  r.payload = kFinalOptimizationEvent;
  return Submit(std::move(r));
}

Status DurableIngest::WaitDurable(uint64_t ticket, std::chrono::milliseconds timeout) {
  if (!committer_) return store_error_;
  return committer_->WaitDurable(ticket, timeout);
}

Status DurableIngest::Flush(std::chrono::milliseconds timeout) {
  if (!committer_) return store_error_;
  return committer_->WaitDurable(committer_->last_ticket(), timeout);
}

uint64_t DurableIngest::stored_seq(const std::string& vehicle_id) const {
  uint64_t seq = committer_ ? committer_->durable_seq(vehicle_id) : 0;
  MutexLock lock(&mu_);
  if (const auto it = recovered_seq_.find(vehicle_id); it != recovered_seq_.end()) seq = std::max(seq, it->second);
  return seq;
}

void DurableIngest::SetRecovered(const std::string& vehicle_id, uint64_t seq) {
  MutexLock lock(&mu_);
  recovered_seq_[vehicle_id] = seq;
}

void DurableIngest::SetCheckpointCurrent(const std::string& map_id) {
  MutexLock lock(&mu_);
  checkpointed_generation_[map_id] = map_generation_[map_id];
}

StatusOr<CheckpointRound> DurableIngest::CheckpointSettledMaps(const EngineInterface& engine) {
  if (!committer_) return store_error_;
  MutexLock round(&round_mu_);
  const auto start = std::chrono::steady_clock::now();
  CheckpointRound result;
  for (const MapStatusInfo& info : engine.GetMapStatus()) {
    const std::string& map_id = info.map_id;
    uint64_t generation = 0;
    {
      MutexLock lock(&mu_);
      generation = map_generation_[map_id];
      const auto done = checkpointed_generation_.find(map_id);
      if (done != checkpointed_generation_.end() && done->second == generation) continue;
    }
    // Everything submitted so far is committed first, so the log position read next covers every record of
    // a vehicle the capture will contain (a vehicle is in the engine before its registration is logged).
    FLEETSLAM_RETURN_IF_ERROR(Flush(std::chrono::seconds(30)));
    FLEETSLAM_ASSIGN_OR_RETURN(const StoreStats stats, store_->Stats());
    auto state = engine.CaptureMapState(map_id);
    if (!state.ok()) continue;  // removed meanwhile
    if (!Settled(*state)) {
      ++result.maps_skipped_live;
      continue;
    }
    StoreCheckpoint checkpoint;
    checkpoint.map_id = map_id;
    checkpoint.lsn = stats.last_lsn;
    checkpoint.created_unix_ms = UnixMillisNow();
    checkpoint.payload = ToProto(*state, FLEETSLAM_VERSION).SerializeAsString();
    const auto write_start = std::chrono::steady_clock::now();
    FLEETSLAM_RETURN_IF_ERROR(store_->WriteCheckpoint(checkpoint).WithContext("checkpoint of map \"" + map_id + "\""));
    result.write_s += SecondsSince(write_start);
    ++result.maps_written;
    result.bytes += checkpoint.payload.size();
    MutexLock lock(&mu_);
    checkpointed_generation_[map_id] = generation;
    last_checkpoint_ = std::chrono::steady_clock::now();
  }
  result.duration_s = SecondsSince(start);
  if (result.maps_written > 0) {
    spdlog::info("checkpoint: {} settled map(s), {} bytes, {:.3f} s of which {:.3f} s writing ({} map(s) still live)",
                 result.maps_written, result.bytes, result.duration_s, result.write_s, result.maps_skipped_live);
  }
  return result;
}

void DurableIngest::StartCheckpoints(const EngineInterface* engine, std::chrono::seconds interval) {
  if (!committer_) return;
  MutexLock lock(&thread_mu_);
  checkpoint_engine_ = engine;
  checkpointer_ = std::thread([this, interval] {
    for (;;) {
      const EngineInterface* e = nullptr;
      {
        MutexLock held(&thread_mu_);
        const auto next = std::chrono::steady_clock::now() + interval;
        while (!stopping_ && std::chrono::steady_clock::now() < next) stop_.WaitUntil(&thread_mu_, next);
        if (stopping_) return;
        e = checkpoint_engine_;
      }
      const auto round = CheckpointSettledMaps(*e);
      if (!round.ok()) spdlog::warn("checkpoint: {}", round.status().ToString());
    }
  });
}

void DurableIngest::StopCheckpoints() {
  const EngineInterface* engine = nullptr;
  {
    MutexLock lock(&thread_mu_);
    stopping_ = true;
    engine = checkpoint_engine_;
    checkpoint_engine_ = nullptr;
  }
  stop_.NotifyAll();
  if (checkpointer_.joinable()) checkpointer_.join();
  if (engine) {
    const auto round = CheckpointSettledMaps(*engine);
    if (!round.ok()) spdlog::warn("checkpoint on shutdown: {}", round.status().ToString());
  }
}

v1::DurabilityStatus DurableIngest::ToStatusProto() const {
  v1::DurabilityStatus s;
  const Status h = health();
  s.set_healthy(h.ok());
  if (!h.ok()) s.set_error(h.ToString());
  if (!committer_) return s;
  s.set_store(store_->Describe());
  if (const auto stats = store_->Stats(); stats.ok()) {
    s.set_log_records(stats->log_records);
    s.set_log_bytes(stats->log_bytes);
    s.set_checkpoints(stats->checkpoints);
    s.set_file_bytes(stats->file_bytes);
  }
  const GroupCommitStats c = committer_->stats();
  s.set_commits(c.commits);
  s.set_records_committed(c.records);
  s.set_max_batch(c.max_batch);
  s.set_pending(c.pending);
  s.set_max_commit_ms(c.max_commit_ms);
  MutexLock lock(&mu_);
  s.set_last_checkpoint_age_s(last_checkpoint_ ? SecondsSince(*last_checkpoint_) : -1.0);
  return s;
}

}  // namespace fleetslam
