// One vehicle inside the engine: its description, its map, and the pieces that own its state, each behind
// its own lock (ingest_queue.h, vehicle_pipeline.h, trajectory_optimizer.h, fleet_map.h). The session itself
// holds no mutable state of its own, so it needs no lock; its methods are the steps of the vehicle's worker.
//
// Lock order (checked by Clang's analysis where it can be): optimizer, then pipeline, then map; the queue's
// lock is never held while another is taken.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "core/engine/engine_listener.h"
#include "core/engine/engine_options.h"
#include "core/engine/engine_state.h"
#include "core/engine/fleet_map.h"
#include "core/engine/ingest_queue.h"
#include "core/engine/trajectory_builder.h"
#include "core/engine/trajectory_graph.h"
#include "core/engine/trajectory_optimizer.h"
#include "core/engine/vehicle_merge.h"
#include "core/engine/vehicle_pipeline.h"

namespace fleetslam {

class VehicleSession {
 public:
  // `graph`: null when the pose graph is disabled.
  VehicleSession(const VehicleDescription& vehicle, std::shared_ptr<FleetMap> map, TrajectoryBuilder builder,
                 std::unique_ptr<TrajectoryGraph> graph, const EngineOptions& options);
  // A trajectory restored from a saved state: finished, it answers queries from `record` and takes no data.
  VehicleSession(const VehicleDescription& vehicle, std::shared_ptr<FleetMap> map, TrajectoryBuilder builder,
                 const EngineOptions& options, TrajectoryRecord record, const SessionCounters& counters);
  VehicleSession(const VehicleSession&) = delete;
  VehicleSession& operator=(const VehicleSession&) = delete;

  const VehicleDescription& vehicle() const { return vehicle_; }
  const std::string& id() const { return vehicle_.vehicle_id; }
  FleetMap& map() const { return *map_; }
  // Localisation-only (SessionMode::kLocalization): the vehicle's data never changes its map.
  bool localization() const { return vehicle_.mode == SessionMode::kLocalization; }
  const std::optional<TrajectoryRecord>& restored() const { return restored_; }

  IngestQueue& queue() { return queue_; }
  const IngestQueue& queue() const { return queue_; }
  const VehiclePipeline& pipeline() const { return pipeline_; }
  // Null when the pose graph is disabled.
  const TrajectoryOptimizer* optimizer() const { return optimizer_.get(); }
  // Which frame the vehicle is in, and its merge (vehicle_merge.h).
  MergeStatusInfo merge_status() const { return merge_.Status(); }

  // The worker's step for one message: the pipeline, the map, the pose graph when due, the OctoMap; then the
  // view is published and the message counted as processed. Returns what the listeners are told.
  EngineEvents Process(const SensorMessage& message);
  // The end of the trajectory (its queue is processed): the open radar cycle, then a pose-graph step.
  EngineEvents FinishOpenCycle();
  // A pose-graph step (to convergence with `full`); the map event of an assembly it caused (never after
  // `full`: RunFinalOptimization assembles the map once for all its vehicles).
  std::optional<MapEvent> AdvanceGraph(bool full);

  // What a saved state keeps of the vehicle (without its share of the map, which the map captures).
  SavedVehicle Capture() const;

 private:
  OctoInsertCounts InsertIntoOctoMap(const PointCloud& cloud, const Rigid2d& T_world_vehicle);

  const VehicleDescription vehicle_;
  const std::shared_ptr<FleetMap> map_;
  const EngineOptions& options_;  // the engine's, which outlives its sessions
  const std::optional<TrajectoryRecord> restored_;
  IngestQueue queue_;
  VehiclePipeline pipeline_;
  const std::unique_ptr<TrajectoryOptimizer> optimizer_;
  VehicleMerge merge_;
};

}  // namespace fleetslam
