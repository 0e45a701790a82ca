// Moving objects from DBSCAN clusters (seed 000 section 3.1), with ids that stay stable across scan cycles.
//
// Each track is a constant-velocity Kalman filter in a frame where the ground is static (odometry frame):
// state (p_x, p_y, v_x, v_y). A cluster updates it with its centroid and with the Doppler of every member:
// a detection's range rate minus the static prediction (seed 003 eq. 4.14) is the target's velocity over
// ground along the line of sight, u . v_target, a scalar measurement. Clusters are associated to predicted
// tracks by nearest Mahalanobis distance of the centroid (greedy, closest pair first, within a chi-square
// gate); unassociated clusters start tracks, tracks unseen for max_coast_s end.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/transform/rigid2.h"

namespace fleetslam {

// One cluster of moving detections, vehicle frame at the cycle time.
struct ObjectMeasurement {
  Eigen::Vector2d centroid_vehicle_m = Eigen::Vector2d::Zero();
  double heading_vehicle_rad = 0.0;  // principal axis of the member points
  Eigen::Vector2d extent_m = Eigen::Vector2d::Zero();  // along / across the principal axis
  std::vector<Eigen::Vector2d> directions_vehicle;  // unit line of sight per member
  std::vector<double> radial_speeds_mps;            // range rate minus static range rate, per member
  double radial_speed_stddev_mps = 0.1;
};

// Builds the measurement of one cluster: centroid, principal axis and extent of `points_vehicle_m`.
ObjectMeasurement MakeObjectMeasurement(const std::vector<Eigen::Vector2d>& points_vehicle_m,
                                        std::vector<Eigen::Vector2d> directions_vehicle,
                                        std::vector<double> radial_speeds_mps, double radial_speed_stddev_mps);

struct DynamicObject {
  uint64_t id = 0;  // stable across cycles while the track lives; never reused
  Eigen::Vector2d position_vehicle_m = Eigen::Vector2d::Zero();
  double heading_vehicle_rad = 0.0;  // direction of motion when faster than 1 m/s, else the principal axis
  Eigen::Vector2d extent_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_vehicle_mps = Eigen::Vector2d::Zero();  // over ground, in vehicle axes
  Eigen::Matrix2d velocity_covariance = Eigen::Matrix2d::Zero();
  // The track's whole state covariance, of (p_x, p_y, v_x, v_y) in vehicle axes (velocity_covariance is its
  // lower right block).
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();
  int num_detections = 0;
  int num_updates = 0;  // cycles in which the track was seen
};

struct ObjectTrackerOptions {
  double initial_velocity_stddev_mps = 10.0;  // prior on a new track's velocity (the across-LOS part stays vague)
  double acceleration_stddev_mps2 = 3.0;      // white-noise acceleration of the constant-velocity model
  double position_stddev_m = 0.8;             // centroid of a few reflections vs. the object's reference point
  double gate_chi2 = 9.21;                    // 2 degrees of freedom, 99 %
  double max_coast_s = 1.5;

  bool IsValid(std::string* error) const;
};

class ObjectTracker {
 public:
  explicit ObjectTracker(const ObjectTrackerOptions& options) : options_(options) {}

  // `T_odom_vehicle`: the vehicle's pose at `stamp_ns` in a frame fixed to the ground. Returns the objects
  // seen in this cycle, in the vehicle frame at `stamp_ns`, in the order of `measurements`.
  std::vector<DynamicObject> Update(int64_t stamp_ns, const Rigid2d& T_odom_vehicle,
                                    const std::vector<ObjectMeasurement>& measurements);

  size_t num_tracks() const { return tracks_.size(); }

  // Whether `p_odom` (odometry frame, at the time of the last Update) lies in the box of a track moving faster
  // than `min_speed_mps` and seen at least twice: the box of its largest measured extent, oriented along its
  // velocity, grown by the margins. A mover passing beside the vehicle, its line of sight perpendicular to
  // its motion, has the range rate of a static object (seed 000 eq. 1 cannot tell them apart); its track,
  // coasting from where it was still seen moving, can.
  bool InsideMovingTrack(const Eigen::Vector2d& p_odom, double min_speed_mps, double margin_along_m,
                         double margin_across_m) const;

 private:
  struct Track {
    uint64_t id = 0;
    int64_t stamp_ns = 0;      // time of x, P
    int64_t last_seen_ns = 0;  // last cycle with a measurement
    Eigen::Vector4d x = Eigen::Vector4d::Zero();  // odometry frame
    Eigen::Matrix4d P = Eigen::Matrix4d::Identity();
    int num_updates = 0;
    Eigen::Vector2d max_extent_m = Eigen::Vector2d::Zero();  // largest measured length, width
  };

  void Predict(int64_t stamp_ns, Track* track) const;
  void Correct(const Rigid2d& T_odom_vehicle, const ObjectMeasurement& m, Track* track) const;

  ObjectTrackerOptions options_;
  std::vector<Track> tracks_;
  uint64_t next_id_ = 1;
};

}  // namespace fleetslam
