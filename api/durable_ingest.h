// Durable ingest (server.durability: log; docs/durability.md): what the server writes to the durable store
// (core/store/durable_store.h) and when, in the API's encoding. Protobuf only, no gRPC: the service calls it,
// and tests drive it with an engine and a store directly.
//
// Records, one per accepted input, in the order the engine accepted them per vehicle:
//   kRegistration  a new vehicle's RegisterVehicleRequest (an idempotent repeat is not logged again)
//   kMessage       one accepted v1::SensorMessage (seq = its seq)
//   kFinish        FinishTrajectory succeeded (no payload)
//   kMapEvent      RunFinalOptimization succeeded on the map (payload "run_final_optimization")
// Every record is submitted after the engine accepted it, so the log never holds what the engine refused; an
// acknowledgement reports only what is committed (last_stored_seq), and a message the engine accepted but the
// process lost before its commit was never acknowledged: the client sends it again.
//
// Checkpoints: a map is *settled* when every one of its vehicles is finished. A settled map's state
// (CaptureMapState, as a StateFile) is written as its checkpoint, which deletes the map's log records up to
// the log position the capture covers. A live trajectory is not checkpointed: what it needs to continue (EKF,
// front-end tracks, active submaps, live grid, boundary tracker; engine_state.h) is not in the saved state, so
// recovery replays it from its first message. docs/durability.md has the cost.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "core/common/mutex.h"
#include "core/common/status.h"
#include "core/engine/engine_interface.h"
#include "core/store/durable_store.h"
#include "core/store/group_commit.h"
#include "fleetslam/v1/service.pb.h"

namespace fleetslam {

inline constexpr char kFinalOptimizationEvent[] = "run_final_optimization";

struct CheckpointRound {
  int maps_written = 0;
  int maps_skipped_live = 0;  // maps with a vehicle still taking data
  uint64_t bytes = 0;
  double duration_s = 0.0;
  double write_s = 0.0;  // of which writing to the store (commits wait meanwhile; capturing does not stop them)
};

class DurableIngest {
 public:
  // `store` outlives this (null: the store could not be opened; every write then answers `store_error`).
  DurableIngest(DurableStore* store, Status store_error, GroupCommitOptions options);
  ~DurableIngest();  // stops the checkpointer, commits what is queued
  DurableIngest(const DurableIngest&) = delete;
  DurableIngest& operator=(const DurableIngest&) = delete;

  // OK while the store takes commits; else why not (UNAVAILABLE, RESOURCE_EXHAUSTED), naming the store. The
  // service checks it before the engine takes anything in, so no data is accepted that cannot be made durable.
  Status health() const;

  // Producers (each returns the record's ticket for WaitDurable; 0 without a store).
  uint64_t LogRegistration(const v1::RegisterVehicleRequest& request, const std::string& map_id);
  uint64_t LogMessage(const std::string& vehicle_id, const std::string& map_id, const v1::SensorMessage& message);
  uint64_t LogFinish(const std::string& vehicle_id, const std::string& map_id);
  uint64_t LogFinalOptimization(const std::string& map_id);
  Status WaitDurable(uint64_t ticket, std::chrono::milliseconds timeout);
  // Waits for everything submitted so far.
  Status Flush(std::chrono::milliseconds timeout);

  // The highest seq of the vehicle that survives a crash (committed now, or recovered at the start).
  uint64_t stored_seq(const std::string& vehicle_id) const FLEETSLAM_EXCLUDES(mu_);
  void SetRecovered(const std::string& vehicle_id, uint64_t seq) FLEETSLAM_EXCLUDES(mu_);
  // The map's checkpoint in the store is current (restored at start, no record since): not written again.
  void SetCheckpointCurrent(const std::string& map_id) FLEETSLAM_EXCLUDES(mu_);

  // One checkpoint round over the engine's maps: every settled map with records since its last checkpoint
  // (or never checkpointed) is captured and written, which truncates its log. StartCheckpoints runs a round
  // every `interval` in the background; StopCheckpoints ends that and runs one more (shutdown).
  StatusOr<CheckpointRound> CheckpointSettledMaps(const EngineInterface& engine) FLEETSLAM_EXCLUDES(round_mu_, mu_);
  void StartCheckpoints(const EngineInterface* engine, std::chrono::seconds interval) FLEETSLAM_EXCLUDES(thread_mu_);
  void StopCheckpoints() FLEETSLAM_EXCLUDES(thread_mu_);

  // GetStatus' durability part (the caller adds the recovery report).
  v1::DurabilityStatus ToStatusProto() const FLEETSLAM_EXCLUDES(mu_);

 private:
  uint64_t Submit(LogRecord record) FLEETSLAM_EXCLUDES(mu_);

  DurableStore* const store_;
  const Status store_error_;
  const std::unique_ptr<GroupCommitter> committer_;  // null without a store

  mutable Mutex mu_;
  std::map<std::string, uint64_t> map_generation_ FLEETSLAM_GUARDED_BY(mu_);  // records submitted per map
  std::map<std::string, uint64_t> checkpointed_generation_ FLEETSLAM_GUARDED_BY(mu_);
  std::map<std::string, uint64_t> recovered_seq_ FLEETSLAM_GUARDED_BY(mu_);
  std::optional<std::chrono::steady_clock::time_point> last_checkpoint_ FLEETSLAM_GUARDED_BY(mu_);
  Mutex round_mu_;  // one checkpoint round at a time

  Mutex thread_mu_;
  CondVar stop_;
  bool stopping_ FLEETSLAM_GUARDED_BY(thread_mu_) = false;
  const EngineInterface* checkpoint_engine_ FLEETSLAM_GUARDED_BY(thread_mu_) = nullptr;
  std::thread checkpointer_;
};

}  // namespace fleetslam
