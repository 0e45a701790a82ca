// One vehicle's pose graph (trajectory_graph.h) as the engine runs it: fed with the pipeline's new nodes and
// submaps, solved when due or to convergence, its counters published for status queries.
//
// Locking: the graph's lock is held across a solve. Only the vehicle's own worker, RunFinalOptimization,
// ExportPoseGraph and CaptureState take it (the latter two wait for a running solve, so what they save is a
// solved graph); status reads the counters published after each step without it.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "core/common/mutex.h"
#include "core/common/status.h"
#include "core/engine/fleet_map.h"
#include "core/engine/map_assembly.h"
#include "core/engine/trajectory_graph.h"
#include "core/engine/vehicle_pipeline.h"
#include "core/optimization/pose_graph_data.h"

namespace fleetslam {

class TrajectoryOptimizer {
 public:
  explicit TrajectoryOptimizer(std::unique_ptr<TrajectoryGraph> graph);
  TrajectoryOptimizer(const TrajectoryOptimizer&) = delete;
  TrajectoryOptimizer& operator=(const TrajectoryOptimizer&) = delete;

  // What one step did.
  struct Step {
    std::vector<TrajectoryGraphNodeInput> nodes;  // the input, for the map's share
    std::vector<std::shared_ptr<const Submap2d>> finished;
    TrajectoryGraphSnapshot snapshot;
    bool solved = false;
    int64_t newest_node_ns = 0;  // 0 without nodes
  };
  // The other vehicles' finished submaps in the map frame (fleet closures), asked for only before a solve.
  using PeerSource = std::function<std::vector<VehicleSubmap>()>;

  // Takes the pipeline's new graph input, adds it to the graph (starting it at input.T_world_local once known)
  // and solves when due, or to convergence with `full`; a solution goes back to the pipeline, and the input and
  // the solution to the vehicle's share of `map` (null: the vehicle has no share, localisation). Before a solve,
  // `peers` (when set) updates the graph's peer submaps (TrajectoryGraph::UpdatePeerSubmaps), brought from the
  // map frame into the graph's own. All under the graph's lock, so that concurrent steps (the worker's and
  // RunFinalOptimization's) apply in order. nullopt when there was nothing to do.
  std::optional<Step> Advance(VehiclePipeline* pipeline, FleetMap* map, const std::string& vehicle_id, bool full,
                              const PeerSource& peers = nullptr) FLEETSLAM_EXCLUDES(mu_, counters_mu_);

  // Places the vehicle's own frame in the map frame (a merge, vehicle_merge.h): from now on every solution the
  // pipeline and the map's share receive is T_map_frame * (the graph's own-frame solution); the latest one is
  // handed to both at once. The graph itself stays in its own frame.
  void PlaceInMap(const Rigid2d& T_map_frame, VehiclePipeline* pipeline, FleetMap* map, const std::string& vehicle_id)
      FLEETSLAM_EXCLUDES(mu_, counters_mu_);

  // Map assembly pacing (engine.pose_graph.map_rebuild_interval_s): whether `step`'s data time since the last
  // assembly this vehicle caused is at least `interval_s`; RecordAssembly once the assembly ran.
  bool AssemblyDue(const Step& step, double interval_s) const FLEETSLAM_EXCLUDES(mu_);
  void RecordAssembly(const Step& step) FLEETSLAM_EXCLUDES(mu_);

  TrajectoryGraphCounters counters() const FLEETSLAM_EXCLUDES(counters_mu_);
  // Nodes, submaps and factors (empty before the graph started), in the map frame (poses placed by PlaceInMap's
  // T_map_frame; the peers' submaps the graph holds constant are in it too); waits for a running solve.
  PoseGraphData ToPoseGraphData() const FLEETSLAM_EXCLUDES(mu_);
  // Nodes, submaps and closures for pictures (TrajectoryGraph::Diagnostics); waits for a running solve.
  TrajectoryGraphDiagnostics Diagnostics() const FLEETSLAM_EXCLUDES(mu_);

 private:
  void PublishCounters() FLEETSLAM_REQUIRES(mu_) FLEETSLAM_EXCLUDES(counters_mu_);

  mutable Mutex mu_ FLEETSLAM_ACQUIRED_BEFORE(counters_mu_);
  const std::unique_ptr<TrajectoryGraph> graph_ FLEETSLAM_PT_GUARDED_BY(mu_);
  int64_t last_rebuild_stamp_ns_ FLEETSLAM_GUARDED_BY(mu_) = 0;  // newest node stamp at the last assembly
  Rigid2d T_map_frame_ FLEETSLAM_GUARDED_BY(mu_);                 // PlaceInMap's; identity before

  mutable Mutex counters_mu_;
  TrajectoryGraphCounters counters_ FLEETSLAM_GUARDED_BY(counters_mu_);
};

}  // namespace fleetslam
