// Turns one vehicle's ordered sensor messages into trajectory nodes, the rays to insert into its map and the
// moving objects around it. Single-threaded: the engine runs each vehicle's builder on one worker at a time.
//
// Pipeline per message:
// - wheel speed and IMU go to the CTRA EKF (core/ekf/ctra_ekf.h, seed 003 section 4.3);
// - radar scans are grouped into cycles: scans of different radars of the rig whose stamps lie within
//   max_cycle_span_s of the cycle's first scan. A scan of a radar already in the open cycle, or one beyond the
//   span, closes the cycle, which then runs through the radar front end (core/radar/radar_frontend.h:
//   validity filtering, Doppler ego-velocity of all radars together, static / dynamic split, DBSCAN, tracking);
// - the cycle's Doppler ego-velocity is fused into the EKF at the cycle time; the cycle's pose is the EKF's
//   estimate there, corrected by local SLAM (local_slam.h: scans of several cycles matched against submaps);
//   static detections (and, if insert_unclassified, those the front end cannot label) become rays from their
//   radar to the detection at that pose; dynamic ones never enter the map;
// - every local-SLAM scan becomes a pose-graph node (TakeGraphNodes: with the EKF's relative motion since the
//   previous node and the GNSS fixes since then as priors); the engine's TrajectoryGraph solves it and hands
//   the solution back (SetGraphSnapshot), which places every pose, ray and object the builder returns.
// The EKF integrates in the vehicle's odometry frame (its first pose). GNSS fixes are not fused into it (they
// become position priors of the pose graph, and fusing them in the EKF as well would count them twice in its
// relative-motion factors, ctra_ekf.h); they place the odometry frame in the map's world frame until the
// graph's first solve (gnss_alignment.h). Until that alignment is known, the builder holds its rays back;
// every pose, ray and object it returns is in the world frame.
//
// - point clouds of a sensor whose mount has synthetic_scan options become synthetic 2D scans (seed 001
//   section 3.2, core/pointcloud/synthetic_scan.h: rolling window in the EKF's odometry frame, vertical points
//   by their normals). Each time the window has been renewed (window_scans insertions) its points become one
//   more local-SLAM cycle, rays from the vehicle's base, that completes the scan being accumulated: the radar
//   cycles pending and the synthetic scan are matched together and inserted at one pose. Clouds of other
//   sensors only go into the OctoMap (the engine does that).
// A cycle is processed when the next one starts, so its rays come out one cycle late; Flush() processes
// the open cycle at the end of a trajectory. A synthetic scan taken while a radar cycle is open waits for it,
// so local SLAM sees cycles in time order.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/ekf/ctra_ekf.h"
#include "core/ekf/ekf_options.h"
#include "core/engine/gnss_alignment.h"
#include "core/engine/local_slam.h"
#include "core/engine/trajectory_graph.h"
#include "core/geo/local_enu.h"
#include "core/io/tum_trajectory.h"
#include "core/mapping/ray_insertion.h"
#include "core/pointcloud/synthetic_scan.h"
#include "core/radar/radar_frontend.h"
#include "core/sensor/rig.h"
#include "core/sensor/sensor_data.h"

namespace fleetslam {

// Which motion labels detections static or dynamic.
enum class StaticDynamicSplit : uint8_t {
  kDoppler,   // the cycle's Doppler ego-velocity inliers (the front end's default)
  kOdometry,  // seed 000 eq. 1 with the EKF's velocity and yaw rate (rigs without Doppler, or for comparison)
};

struct TrajectoryBuilderOptions {
  RadarFrontendOptions frontend;
  CtraEkfOptions ekf;
  GnssAlignmentOptions alignment;
  LocalSlamOptions local_slam;
  // Radars of one rig are not synchronous; the ARS 408 cycles in ~72 ms, SRRs in 50-75 ms.
  double max_cycle_span_s = 0.08;
  StaticDynamicSplit split = StaticDynamicSplit::kDoppler;
  // Detections the front end cannot label (sensors without range rate; cycles without ego motion) are
  // inserted when true: a generic range sensor's returns are then mapped, at the risk of mapping movers.
  bool insert_unclassified = true;
  bool fuse_radar_ego_velocity = true;
  // The Doppler yaw rate is fused beside a gyro only on rigs whose radars spread at least this far along the
  // car (RadarLongitudinalSpreadM). The fit sees yaw rate through differences of the radars' velocities, so a
  // systematic velocity error e (calibration, per-radar range-rate offsets; a few cm/s) becomes a yaw-rate
  // error of about e / spread, which is not white noise: fused beside a gyro the EKF learns it as gyro bias.
  // Measured (docs/radar-frontend.md): nuScenes (radars over 3.97 m) fuse it to advantage, RadarScenes (all
  // four at the front corners, 0.2 m) drift 17 % with it and 0.4 % without it. Without a gyro it is fused.
  double doppler_yaw_rate_min_radar_spread_m = 1.0;

  bool IsValid(std::string* error) const;
};

// The spread of the rig's radars along the vehicle's x axis (max - min of their mount x), metres.
double RadarLongitudinalSpreadM(const SensorRig& rig);

struct TrajectoryBuilderCounters {
  uint64_t scans = 0;
  uint64_t cycles = 0;
  uint64_t cycles_with_ego_velocity = 0;
  uint64_t detections_in = 0;
  uint64_t detections_rejected = 0;  // by the validity filter (incl. ghosts and interference)
  uint64_t detections_static = 0;
  uint64_t detections_dynamic = 0;
  uint64_t detections_unclassified = 0;
  uint64_t detections_inserted = 0;
  uint64_t wheel_speeds = 0;
  uint64_t imus = 0;
  uint64_t gnss_fixes = 0;
  uint64_t point_clouds = 0;       // accepted (the engine casts them into the map's OctoMap)
  uint64_t ekf_refused = 0;        // messages the EKF refused (older than its replay window)
  uint64_t ekf_gated = 0;          // measurements the EKF rejected by innovation gating
  uint64_t detections_held_back = 0;  // rays waiting for the GNSS alignment (inserted once it is decided)
};

// A moving object of the latest cycle, in the world frame.
struct WorldObject {
  int64_t stamp_ns = 0;
  uint64_t id = 0;
  Rigid2d T_world_object;  // heading = direction of motion (or principal axis when slow)
  double length_m = 0.0, width_m = 0.0;
  Eigen::Vector2d velocity_world_mps = Eigen::Vector2d::Zero();
  // The tracker's state covariance (object_tracker.h) of (x, y, v_x, v_y) in world axes, at stamp_ns.
  Eigen::Matrix4d covariance_world = Eigen::Matrix4d::Zero();
  int num_detections = 0;
};

// The vehicle's own motion at CurrentPose()'s stamp: the EKF's velocity over ground and its covariance.
struct VehicleMotion {
  Eigen::Vector2d velocity_vehicle_mps = Eigen::Vector2d::Zero();  // vehicle axes
  Eigen::Matrix2d velocity_covariance = Eigen::Matrix2d::Zero();
  double yaw_rate_radps = 0.0;
};

class TrajectoryBuilder {
 public:
  // INVALID_ARGUMENT for invalid options or a rig the front end cannot use.
  // `world_origin`: the geodetic origin of the map's world frame (GNSS fixes are converted to it); without
  // it, the odometry frame is the world frame.
  // `insertion`: the sensor model of the local SLAM map.
  static StatusOr<TrajectoryBuilder> Create(const VehicleDescription& vehicle, const TrajectoryBuilderOptions& options,
                                            const std::optional<GeodeticPoint>& world_origin = std::nullopt,
                                            const RayInsertionOptions& insertion = {});

  // Applies one message (already validated); returns the rays a closed radar cycle produces (empty otherwise).
  std::vector<Ray> AddMessage(const SensorMessage& message);
  // Processes the open radar cycle, if any (end of the trajectory).
  std::vector<Ray> Flush();

  // One node per radar cycle, at the cycle time, in the world frame.
  std::vector<StampedPose2d> trajectory() const;
  std::size_t trajectory_size() const { return trajectory_odom_.size(); }
  // The newest node in the world frame before pose-graph optimisation (nullopt before the first radar cycle):
  // continuous in time, for the live grid and the road-boundary tracker, which must not jump when the graph
  // moves the trajectory.
  std::optional<StampedPose2d> LatestNode() const;

  // Pose graph: the nodes local SLAM produced since the last call, with their EKF relative motion and GNSS
  // priors (trajectory_graph.h), and the frame to start the graph in once the world alignment is decided.
  std::vector<TrajectoryGraphNodeInput> TakeGraphNodes();
  // Submaps Flush() finished after every node had been taken (they are normally in the last node's
  // `finished`).
  std::vector<std::shared_ptr<const Submap2d>> TakeFinishedSubmaps();
  std::optional<Rigid2d> GraphWorldFromLocal() const;
  // The graph's latest solution: trajectory(), CurrentPose(), objects and the rays for the map follow it.
  void SetGraphSnapshot(TrajectoryGraphSnapshot snapshot);
  bool optimized() const { return snapshot_.optimizations > 0; }
  // The optimised world frame from LatestNode()'s (identity until the first solve).
  Rigid2d T_world_continuous() const;
  const GnssAlignment& alignment() const { return alignment_; }
  // Local scan matching's counts; zero when it is disabled.
  LocalSlamCounters local_slam_counters() const { return local_slam_ ? local_slam_->counters() : LocalSlamCounters{}; }
  // The latest pose: the EKF at the newest message time seen, or at its own latest time when that is beyond
  // its extrapolation limit (identity before any motion message).
  StampedPose2d CurrentPose() const;
  // The EKF's motion at CurrentPose()'s stamp (zero before any motion message).
  VehicleMotion CurrentMotion() const;
  std::vector<WorldObject> objects() const;
  const TrajectoryBuilderCounters& counters() const { return counters_; }
  // Synthetic scans handed to local SLAM and their points (not part of the API's counters).
  uint64_t synthetic_scans() const { return synthetic_scans_; }
  uint64_t synthetic_scan_points() const { return synthetic_scan_points_; }
  double distance_travelled_m() const { return distance_travelled_m_; }

 private:
  TrajectoryBuilder(const VehicleDescription& vehicle, const TrajectoryBuilderOptions& options, RadarFrontend frontend,
                    CtraEkf ekf, std::optional<LocalEnuConverter> enu);

  void CountEkf(const StatusOr<UpdateOutcome>& outcome);
  std::vector<Ray> ProcessCycle();
  // One cycle's rays (vehicle frame) through local SLAM at the EKF's pose at `stamp_ns`; returns them in
  // the world frame (none while the alignment is waiting: they are held back). `synthetic`: a synthetic scan,
  // which completes the local-SLAM scan and is not counted as radar detections.
  std::vector<Ray> InsertCycle(int64_t stamp_ns, const std::vector<Ray>& rays_vehicle, bool synthetic);
  std::vector<Ray> AddPointCloud(int64_t stamp_ns, const PointCloud& cloud);
  std::vector<Ray> InsertPendingSynthetic();
  std::optional<EgoVelocity> EkfVelocityAt(int64_t stamp_ns) const;
  void AddGnss(int64_t stamp_ns, const GnssFix& fix);
  // Rays held back while the alignment was unknown, moved to the world frame, once it is decided.
  void ReleasePending(std::vector<Ray>* rays);
  // The EKF's pose (odometry frame) at `stamp_ns`, or at the nearest time it can answer for (the stamp says which).
  StampedPose2d EkfPoseAt(int64_t stamp_ns) const;
  // Local SLAM frame -> world: the graph's solution once it has one, the GNSS alignment before.
  Rigid2d T_world_local() const;
  void AddGraphNode(LocalSlamNode node);

  VehicleDescription vehicle_;
  TrajectoryBuilderOptions options_;
  RadarFrontend frontend_;
  CtraEkf ekf_;
  std::optional<LocalEnuConverter> enu_;
  GnssAlignment alignment_;
  std::unique_ptr<LocalSlam> local_slam_;  // null when disabled
  struct SyntheticSensor {
    std::string sensor_id;
    Eigen::Isometry3d T_vehicle_sensor;
    SyntheticScanner scanner;
    int inserted_since_scan = 0;
  };
  std::vector<SyntheticSensor> synthetic_;  // the rig's point-cloud sensors with synthetic_scan options
  struct SyntheticScanCycle {
    int64_t stamp_ns;
    std::vector<Ray> rays_vehicle;
  };
  std::vector<SyntheticScanCycle> pending_synthetic_;  // waiting for the open radar cycle
  uint64_t synthetic_scans_ = 0;
  uint64_t synthetic_scan_points_ = 0;
  std::size_t synthetic_rays_held_back_ = 0;  // of pending_rays_odom_
  Rigid2d T_local_ekf_;                    // local scan matching's correction of the EKF's odometry frame
  std::vector<Ray> pending_rays_odom_;  // while the alignment is unknown
  std::vector<RadarScan> open_cycle_;
  std::vector<int64_t> open_cycle_stamps_ns_;
  std::vector<StampedPose2d> trajectory_odom_;
  std::vector<int> trajectory_node_index_;  // per cycle: the newest graph node at or before it (-1: none)
  std::vector<Rigid2d> node_T_local_;       // by graph node index
  std::vector<int64_t> node_stamps_ns_;
  std::vector<TrajectoryGraphNodeInput> graph_nodes_out_;
  std::vector<std::shared_ptr<const Submap2d>> finished_submaps_out_;
  struct PendingFix {
    int64_t stamp_ns;
    Eigen::Vector2d antenna_world_m;
    double stddev_m;
  };
  std::vector<PendingFix> pending_fixes_;  // GNSS fixes waiting for the next node
  TrajectoryGraphSnapshot snapshot_;
  std::vector<WorldObject> objects_odom_;
  int64_t latest_stamp_ns_ = 0;
  int64_t last_wheel_speed_ns_ = 0;
  double distance_travelled_m_ = 0.0;
  TrajectoryBuilderCounters counters_;
};

}  // namespace fleetslam
