// Recovery from the durable store at the server's start (docs/durability.md): every map's checkpoint is
// restored, then every log record not absorbed by a checkpoint is applied through the same engine calls the
// service makes (RegisterVehicle, Accept, FinishTrajectory, RunFinalOptimization), in log order. Each
// vehicle's messages are therefore processed in the order they were first accepted, which is what its
// trajectory depends on.
//
// Damage never stops the start and never empties the store: a checkpoint that cannot be read or restored is
// reported (its map's later records are then replayed onto whatever remains); a record that fails its
// integrity check is reported and its vehicle's later records are not applied (a trajectory with a hole
// would be silently wrong), while every other vehicle recovers.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/engine/engine_interface.h"
#include "core/store/durable_store.h"
#include "fleetslam/v1/service.pb.h"

namespace fleetslam {

struct RecoveryResult {
  v1::RecoveryReport report;
  std::map<std::string, uint64_t> stored_seq;  // per vehicle: the last seq recovered (what survives)
  // Maps restored from a checkpoint that no later log record touches: their checkpoint is current.
  std::set<std::string> maps_checkpoint_current;
};

// `engine` is empty (no vehicle registered yet). `timeout` bounds each wait for a vehicle's processing.
// `damage_at_open`: what opening the store found and salvaged, reported with the recovery's own problems.
RecoveryResult Recover(const DurableStore& store, EngineInterface* engine, std::chrono::milliseconds timeout,
                       const std::vector<StoreCorruption>& damage_at_open = {});

}  // namespace fleetslam
