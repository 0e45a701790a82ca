// Road boundaries around one vehicle, frame by frame, from its live grid (core/mapping/live_grid.h):
//
// 1. The path frame (path_frame.h) along the vehicle's own poses behind it and a constant-curvature arc
//    ahead; the grid's edge points (edge_map.h) in that frame (seed 000 eq. 7 for a straight path).
// 2. Per side and per segment of segment_length_m along the path: line candidates by the modified RANSAC of
//    seed 000 Algorithm 2 (band_ransac.h) in the side's region of interest.
// 3. Each candidate's evidence from five sources, combined by Dempster's rule (seed 002 section 5,
//    dempster_shafer.h), decided by eq. 6:
//      support    coverage of the segment by inliers           Hedged   (radar's stand-in for seed 002's colour)
//      direction  slope against the path's direction           Hedged   (eq. 24)
//      width      against the other side's candidates          Hedged   (eq. 23; configured or learned width)
//      delta dir  slope against the Kalman prediction          Decisive (eq. 25)
//      delta dist distance against the Kalman prediction       Decisive (eq. 27; tolerance widens with sigma)
//    The boundary of the road the vehicle is on is the innermost accepted candidate.
// 4. A Kalman filter per side (line_kalman.h, seed 002 section 4.4) fuses the accepted segments, predicts
//    segments without evidence (so a frame with weak evidence still has a boundary, with its uncertainty) and
//    is dropped after drop_after_m of driving without evidence, or when it comes inside roi_inner_m. A track
//    starts parallel to the path on the innermost accepted segment of the path driven. An inner structure
//    the tracking sources reject is followed by a challenger, which replaces the track once it has been seen
//    over challenge_after_m of driving and either along as much road as the track (at most
//    challenge_after_m) or, while the track goes unseen, for twice as long as one radar hit stays in the grid:
//    one clutter hit lingering there neither covers road nor is seen again; a post bridged between trees is.
// Output: per side, a polyline in the world frame with one confidence per segment and the combined masses.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "core/boundaries/band_ransac.h"
#include "core/boundaries/dempster_shafer.h"
#include "core/boundaries/edge_map.h"
#include "core/boundaries/line_kalman.h"
#include "core/io/tum_trajectory.h"
#include "core/mapping/live_grid.h"

namespace fleetslam {

struct RoadBoundaryOptions {
  double frame_interval_s = 0.2;
  double behind_m = 30.0, ahead_m = 30.0;  // along the path
  double path_step_m = 2.0;
  double curvature_window_m = 30.0;        // path behind the vehicle the clothoid ahead is fitted to
  double segment_length_m = 10.0;
  // Lateral region of interest on each side of the path. Inside 1.8 m (0.9 m beside a car's flank) radar
  // clutter, denser near each sensor, outnumbers any real boundary.
  double roi_inner_m = 1.8, roi_outer_m = 20.0;
  EdgeMapOptions edges;
  BandRansacOptions ransac;
  double full_support_coverage = 0.5;  // coverage at which the support source is at its maximum
  double source_reliability = 0.85;    // every source's largest m(C1) (seed 002 eq. 22's coefficient)
  double direction_tolerance_rad = 0.035, direction_threshold_rad = 0.14;
  double road_width_m = 0.0;           // between the two boundaries; 0: learned from confident pairs
  double width_tolerance_m = 0.5, width_threshold_m = 2.0;
  double delta_direction_tolerance_rad = 0.035, delta_direction_threshold_rad = 0.14;
  double delta_distance_tolerance_m = 0.4, delta_distance_threshold_m = 1.5;
  LineKalmanOptions kalman;
  double point_sigma_m = 0.3;          // per inlier, with at most points_per_segment effective points
  double points_per_segment = 5.0;
  // Long enough to bridge the gaps of sparse evidence (posts 50 m apart with some missing): a track dropped
  // there restarts on whatever lies beyond (bushes, trees) until a challenger brings it back.
  double drop_after_m = 300.0;
  // An inner structure confirmed over this much driving, and along as much road as the track it replaces
  // (at most this much) or seen again while the track is not, replaces the track.
  double challenge_after_m = 20.0;
  // Ablations (seed 002 Table 3).
  bool use_tracking = true, use_width = true, use_direction = true;

  bool IsValid(std::string* error) const;
};

enum class BoundarySideKind { kLeft, kRight };

struct BoundaryEstimate {
  uint64_t track_id = 0;
  BoundarySideKind side = BoundarySideKind::kLeft;
  std::vector<Eigen::Vector2d> points_world;  // polyline
  std::vector<double> segment_confidence;     // one per polyline segment, [0, 1]
  BoundaryMass mass;                          // combined masses of the evidence nearest the vehicle
  double lateral_distance_m = 0.0;            // from the vehicle, at s = 0
  bool measured = false;                      // some segment had accepted evidence this frame
};

struct BoundaryFrameResult {
  int64_t stamp_ns = 0;
  Rigid2d T_world_vehicle;
  std::vector<BoundaryEstimate> boundaries;
  double compute_ms = 0.0;
};

struct RoadBoundaryCounters {
  uint64_t frames = 0;
  uint64_t segments_accepted = 0;
  uint64_t segments_predicted = 0;
  uint64_t tracks_started = 0;
  uint64_t tracks_dropped = 0;
};

class RoadBoundaryTracker {
 public:
  explicit RoadBoundaryTracker(const RoadBoundaryOptions& options);  // options must be valid

  // The vehicle's newest trajectory node (world frame). Returns a frame when frame_interval_s has passed
  // since the previous one.
  std::optional<BoundaryFrameResult> AddNode(const StampedPose2d& node, const LiveGrid& grid);
  const RoadBoundaryCounters& counters() const { return counters_; }
  std::optional<double> learned_road_width_m() const { return width_m_; }

 private:
  struct Track {
    uint64_t id = 0;
    LineKalman kf;
    double since_evidence_m = 0.0;
    double evidence_m = 0.0;  // challengers: distance driven while confirmed
    // The stretch of road (odometer_m_ + s) the track's evidence has covered. One object seen frame after
    // frame (a post, a clutter blob lingering in the live grid) covers almost none.
    double evidence_from_m = INFINITY, evidence_to_m = -INFINITY;
    double covered_m() const { return std::max(0.0, evidence_to_m - evidence_from_m); }
    int64_t first_evidence_ns = 0, last_evidence_ns = 0;  // challengers
  };
  struct Frame;  // one frame's segments, line candidates and decisions (road_boundary_tracker.cc)

  // One frame: the steps of the comment above, each a function below.
  BoundaryFrameResult RunFrame(const StampedPose2d& node, const LiveGrid& grid);
  void PredictTracks(double driven_m);
  void FindCandidates(const std::array<std::vector<Eigen::Vector2d>, 2>& side_points_su, Frame* f) const;
  void WeighCandidates(Frame* f);
  void LearnRoadWidth(const Frame& f);
  void UpdateTracks(const Frame& f);
  void FollowChallengers(const Frame& f, double driven_m, int64_t stamp_ns, double lone_hit_s);
  std::optional<BoundaryEstimate> Estimate(const Frame& f, int side);
  // Parts of those steps.
  BoundaryMass Weigh(const Frame& f, int side, std::size_t k, const LineCandidate& line, bool* inner) const;
  std::vector<Eigen::Vector2d> GatedEvidence(const Frame& f, int side) const;
  Track StartTrack(const Frame& f, int side, std::vector<Eigen::Vector2d>* points_su);
  void Cover(const std::vector<Eigen::Vector2d>& points_sd, Track* track) const;

  RoadBoundaryOptions options_;
  std::deque<Eigen::Vector3d> poses_;  // x, y, yaw; newest last; about behind_m of path
  double path_length_m_ = 0.0;
  double odometer_m_ = 0.0;  // distance driven since the first node
  double since_frame_m_ = 0.0;
  std::optional<int64_t> last_frame_ns_;
  std::optional<Track> tracks_[2];       // left, right
  std::optional<Track> challengers_[2];  // an inner structure that may replace the track
  std::optional<double> width_m_;
  uint64_t next_track_id_ = 1;
  RoadBoundaryCounters counters_;
};

}  // namespace fleetslam
