#include "core/boundaries/road_boundary_tracker.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <deque>

#include <Eigen/Dense>

#include "core/boundaries/path_frame.h"
#include "core/common/option_checks.h"

namespace fleetslam {
namespace {

// A line candidate of one side and segment and its evidence.
struct Scored {
  LineCandidate line;  // in the side's mirrored frame: u = sign * d
  BoundaryMass mass;
  bool accepted = false;
  bool inner = false;  // accepted without the tracking sources, and inside the track beyond its gate
};

double UAt(const LineCandidate& c, double s) { return c.a * s + c.b; }

// How far a line strays from a track over a segment: its largest deviation at the segment's ends (a line
// crossing the track at a slant differs from it there, not in the middle).
double Deviation(const LineCandidate& line, const LineKalman& kf, double s0, double s1) {
  return std::max(std::abs(UAt(line, s0) - kf.At(s0)), std::abs(UAt(line, s1) - kf.At(s1)));
}

// Eq. 27's tolerance for the distance variation at s: the configured one, widened to 2 sigma of the track.
double DeltaTolerance(const RoadBoundaryOptions& o, const LineKalman& kf, double s) {
  return std::max(o.delta_distance_tolerance_m, 2.0 * kf.SigmaAt(s));
}
// ... and its threshold, the configured margin beyond the tolerance.
double DeltaThreshold(const RoadBoundaryOptions& o, double tolerance) {
  return tolerance + (o.delta_distance_threshold_m - o.delta_distance_tolerance_m);
}

// The inliers of a frame count as about points_per_segment points per segment: their variance is inflated.
double InlierSigma(const RoadBoundaryOptions& o, std::size_t n) {
  return o.point_sigma_m * std::sqrt(std::max(1.0, static_cast<double>(n) / (o.points_per_segment * 2.0)));
}

// Of two accepted candidates, the more believed: larger m(C1) (beyond 1e-9), then the higher RANSAC score.
bool MoreBelieved(const Scored& x, const Scored& y) {
  return x.mass.boundary > y.mass.boundary + 1e-9 || (x.mass.boundary > y.mass.boundary - 1e-9 && x.line.score > y.line.score);
}

// The road's own boundary is the innermost structure: an accepted line that runs inside candidate `best`
// along the whole segment [s0, s1] by more than `gap` (not one crossing it at a slant) replaces it, until
// none does. Returns the index of the boundary (-1 when `best` is -1).
int Innermost(const std::vector<Scored>& cands, int best, double s0, double s1, double gap) {
  for (bool moved = best >= 0; moved;) {
    moved = false;
    const LineCandidate& b = cands[static_cast<std::size_t>(best)].line;
    for (std::size_t c = 0; c < cands.size(); ++c) {
      const Scored& sc = cands[c];
      if (!sc.accepted || static_cast<int>(c) == best) continue;
      if (UAt(sc.line, s0) < UAt(b, s0) - gap && UAt(sc.line, s1) < UAt(b, s1) - gap) {
        best = static_cast<int>(c);
        moved = true;
        break;
      }
    }
  }
  return best;
}

// The road ahead: a clothoid through the vehicle's heading over the last curvature_window_m of path, by
// least squares theta(s) = theta0 + kappa s + kappa' s^2 / 2 (s <= 0 behind the vehicle); a plain arc
// (kappa' = 0) when that stretch is shorter than half the window, straight when shorter than two path steps.
struct Clothoid {
  double curvature_per_m = 0.0, curvature_rate_per_m2 = 0.0;
};
Clothoid FitClothoid(const std::deque<Eigen::Vector3d>& poses, const RoadBoundaryOptions& o) {
  Clothoid ahead;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d y = Eigen::Vector3d::Zero();
  double s = 0.0, unwrapped = 0.0;
  for (std::size_t i = poses.size(); i-- > 0;) {
    if (i + 1 < poses.size()) {
      s -= (poses[i + 1].head<2>() - poses[i].head<2>()).norm();
      unwrapped -= std::remainder(poses[i + 1].z() - poses[i].z(), 2.0 * M_PI);
    }
    if (-s > o.curvature_window_m) break;
    const Eigen::Vector3d row(1.0, s, 0.5 * s * s);
    A += row * row.transpose();
    y += row * unwrapped;
  }
  if (-s > 0.5 * o.curvature_window_m) {
    const Eigen::Vector3d x = A.ldlt().solve(y);
    ahead.curvature_per_m = x(1);
    ahead.curvature_rate_per_m2 = x(2);
  } else if (-s > 2.0 * o.path_step_m) {
    ahead.curvature_per_m = A.topLeftCorner<2, 2>().ldlt().solve(y.head<2>())(1);
  }
  return ahead;
}

// Step 1: the path frame (path_frame.h) along the vehicle's poses (x, y, yaw; newest last) behind it and the
// fitted clothoid ahead; for a straight path the vehicle frame of seed 000 eq. 7.
std::optional<PathFrame> PathAround(const std::deque<Eigen::Vector3d>& poses, const RoadBoundaryOptions& o) {
  const Clothoid ahead = FitClothoid(poses, o);
  const std::vector<Eigen::Vector3d> poses_x_y_yaw(poses.begin(), poses.end());
  return MakePathFrame(poses_x_y_yaw, ahead.curvature_per_m, o.behind_m, o.ahead_m, o.path_step_m,
                       ahead.curvature_rate_per_m2);
}

// Step 1: the edge map M_edge = Gradient(M_occu) of seed 000 Algorithm 2 (edge_map.h) in the path frame, split
// into the regions of interest of the two sides (seed 000 section 3.3: ROI_left, ROI_right), each mirrored to
// u = |d| in [roi_inner_m, roi_outer_m]. Left first.
std::array<std::vector<Eigen::Vector2d>, 2> EdgePointsBySide(const LiveGrid& grid, const Eigen::Vector2d& vehicle_world,
                                                             const PathFrame& path, const RoadBoundaryOptions& o) {
  const double radius = std::hypot(std::max(o.behind_m, o.ahead_m), o.roi_outer_m);
  std::array<std::vector<Eigen::Vector2d>, 2> side_points_su;
  for (const auto& p : EdgePoints(grid, vehicle_world, radius, o.edges)) {
    const auto sd = path.ToPath(p);
    if (!sd || sd->x() < path.s_min() || sd->x() > path.s_max()) continue;
    const double d = sd->y();
    const int side = d >= 0.0 ? 0 : 1;
    const double u = std::abs(d);
    if (u < o.roi_inner_m || u > o.roi_outer_m) continue;
    side_points_su[side].emplace_back(sd->x(), u);
  }
  return side_points_su;
}

// Without tracking (the ablation of seed 002 Table 3), a frame's line d = a s + b is the least-squares line of
// its evidence, with a weak prior on slope 0 (one post defines no direction). Returns (a, b).
Eigen::Vector2d LeastSquaresLine(const std::vector<Eigen::Vector2d>& points_su) {
  Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
  Eigen::Vector2d y = Eigen::Vector2d::Zero();
  for (const auto& p : points_su) {
    const Eigen::Vector2d h(p.x(), 1.0);
    A += h * h.transpose();
    y += h * p.y();
  }
  A(0, 0) += 1e2;
  return A.ldlt().solve(y);
}

}  // namespace

// Step 2: the segments of segment_length_m along the path frame, from behind_m behind the vehicle to ahead_m
// ahead of it (as far as the path reaches); per side (left first) and segment, the line candidates and the
// one accepted as the boundary.
struct RoadBoundaryTracker::Frame {
  Frame(PathFrame path_frame, const RoadBoundaryOptions& o)
      : path(std::move(path_frame)), segment_length_m(o.segment_length_m), s_end(std::min(path.s_max(), o.ahead_m)) {
    for (double s = std::max(path.s_min(), -o.behind_m); s < s_end - 1e-6; s += o.segment_length_m) seg_start.push_back(s);
    for (int side = 0; side < 2; ++side) {
      cands[side].resize(size());
      accepted_at[side].assign(size(), -1);
    }
  }
  std::size_t size() const { return seg_start.size(); }
  double start(std::size_t k) const { return seg_start[k]; }
  double end(std::size_t k) const { return std::min(seg_start[k] + segment_length_m, s_end); }
  double mid(std::size_t k) const { return 0.5 * (seg_start[k] + end(k)); }
  // The candidate accepted as the side's boundary in segment k; nullptr when none was.
  const Scored* accepted(int side, std::size_t k) const {
    const int c = accepted_at[side][k];
    return c < 0 ? nullptr : &cands[side][k][static_cast<std::size_t>(c)];
  }

  const PathFrame path;
  const double segment_length_m, s_end;
  std::vector<double> seg_start;
  std::vector<std::vector<Scored>> cands[2];  // per side and segment
  std::vector<int> accepted_at[2];            // per side and segment: index into cands, -1 for none
  std::optional<BoundaryMass> near_mass[2];   // per side: of the accepted evidence nearest the vehicle
};

bool RoadBoundaryOptions::IsValid(std::string* error) const {
  return OptionChecks(error)
      .NonNegative("frame_interval_s", frame_interval_s)
      .NonNegative("behind_m", behind_m)
      .NonNegative("ahead_m", ahead_m)
      .Require(behind_m + ahead_m > 0.0, "ahead_m", "must be > 0 when behind_m is 0")
      .Positive("path_step_m", path_step_m)
      .NonNegative("curvature_window_m", curvature_window_m)
      .AtLeast("segment_length_m", segment_length_m, "path_step_m", path_step_m)
      .AtLeast("segment_length_m", segment_length_m, "(behind_m + ahead_m) / 200",
               (behind_m + ahead_m) / 200.0)
      .NonNegative("roi_inner_m", roi_inner_m)
      .Above("roi_outer_m", roi_outer_m, "roi_inner_m", roi_inner_m)
      .Member("edges", edges)
      .Member("ransac", ransac)
      .InLeftOpen("full_support_coverage", full_support_coverage, 0.0, 1.0)
      .InLeftOpen("source_reliability", source_reliability, 0.0, 1.0)
      .NonNegative("direction_tolerance_rad", direction_tolerance_rad)
      .AtLeast("direction_threshold_rad", direction_threshold_rad, "direction_tolerance_rad", direction_tolerance_rad)
      .NonNegative("road_width_m", road_width_m)
      .NonNegative("width_tolerance_m", width_tolerance_m)
      .AtLeast("width_threshold_m", width_threshold_m, "width_tolerance_m", width_tolerance_m)
      .NonNegative("delta_direction_tolerance_rad", delta_direction_tolerance_rad)
      .AtLeast("delta_direction_threshold_rad", delta_direction_threshold_rad, "delta_direction_tolerance_rad",
               delta_direction_tolerance_rad)
      .Positive("delta_distance_tolerance_m", delta_distance_tolerance_m)
      .AtLeast("delta_distance_threshold_m", delta_distance_threshold_m, "delta_distance_tolerance_m",
               delta_distance_tolerance_m)
      .Member("kalman", kalman)
      .Positive("point_sigma_m", point_sigma_m)
      .Positive("points_per_segment", points_per_segment)
      .Positive("drop_after_m", drop_after_m)
      .Positive("challenge_after_m", challenge_after_m)
      .ok();
}

RoadBoundaryTracker::RoadBoundaryTracker(const RoadBoundaryOptions& options) : options_(options) {
  if (options.road_width_m > 0.0) width_m_ = options.road_width_m;
}

void RoadBoundaryTracker::Cover(const std::vector<Eigen::Vector2d>& points_sd, Track* track) const {
  for (const auto& p : points_sd) {
    track->evidence_from_m = std::min(track->evidence_from_m, odometer_m_ + p.x());
    track->evidence_to_m = std::max(track->evidence_to_m, odometer_m_ + p.x());
  }
}

std::optional<BoundaryFrameResult> RoadBoundaryTracker::AddNode(const StampedPose2d& node, const LiveGrid& grid) {
  const Eigen::Vector3d pose(node.T_world_vehicle.x_m(), node.T_world_vehicle.y_m(), node.T_world_vehicle.yaw_rad());
  if (!poses_.empty()) {
    const double step = (pose.head<2>() - poses_.back().head<2>()).norm();
    path_length_m_ += step;
    odometer_m_ += step;
    since_frame_m_ += step;
  }
  poses_.push_back(pose);
  // Keep a little more than behind_m of path (and at least the curvature window).
  const double keep_m = std::max(options_.behind_m, options_.curvature_window_m) + 2.0 * options_.path_step_m;
  while (poses_.size() > 2 && path_length_m_ - (poses_[1].head<2>() - poses_[0].head<2>()).norm() > keep_m) {
    path_length_m_ -= (poses_[1].head<2>() - poses_[0].head<2>()).norm();
    poses_.pop_front();
  }
  if (last_frame_ns_ && 1e-9 * static_cast<double>(node.stamp_ns - *last_frame_ns_) < options_.frame_interval_s) return std::nullopt;
  last_frame_ns_ = node.stamp_ns;
  return RunFrame(node, grid);
}

BoundaryFrameResult RoadBoundaryTracker::RunFrame(const StampedPose2d& node, const LiveGrid& grid) {
  const auto t0 = std::chrono::steady_clock::now();
  BoundaryFrameResult frame;
  frame.stamp_ns = node.stamp_ns;
  frame.T_world_vehicle = node.T_world_vehicle;
  ++counters_.frames;
  const double driven = since_frame_m_;
  since_frame_m_ = 0.0;

  // 1. The path frame and the edge points in it, per side.
  auto path = PathAround(poses_, options_);
  if (!path) return frame;
  const auto side_points = EdgePointsBySide(grid, node.T_world_vehicle.translation(), *path, options_);
  // 2. Segments along the path; the tracks predicted to this frame (step 4); per side and segment, the line
  //    candidates of seed 000 Algorithm 2.
  Frame f(std::move(*path), options_);
  PredictTracks(driven);
  FindCandidates(side_points, &f);
  // 3. Each candidate's evidence, combined and decided (seed 002 section 5); the road's width learned.
  WeighCandidates(&f);
  LearnRoadWidth(f);
  // 4. The Kalman tracks (seed 002 section 4.4) and their challengers.
  UpdateTracks(f);
  FollowChallengers(f, driven, node.stamp_ns, LoneHitEdgeSeconds(grid.options(), options_.edges));
  // Output.
  for (int side = 0; side < 2; ++side) {
    if (auto estimate = Estimate(f, side)) frame.boundaries.push_back(std::move(*estimate));
  }
  frame.compute_ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return frame;
}

// Step 4, prediction (seed 002 section 4.4, eq. 20): the tracks move with the distance driven since the last frame.
void RoadBoundaryTracker::PredictTracks(double driven_m) {
  for (auto& t : tracks_) {
    if (!t) continue;
    t->kf.Predict(driven_m);
    t->since_evidence_m += driven_m;
  }
}

// Step 2: per side and segment, the line candidates of the modified RANSAC of seed 000 section 3.3, Algorithm 2
// (band_ransac.h), in the segment's region of interest; single points propose lines of the track's slope
// (parallel to the path without a track).
void RoadBoundaryTracker::FindCandidates(const std::array<std::vector<Eigen::Vector2d>, 2>& side_points_su, Frame* f) const {
  const RoadBoundaryOptions& o = options_;
  for (int side = 0; side < 2; ++side) {
    const double expected_slope = (o.use_tracking && tracks_[side]) ? tracks_[side]->kf.a() : 0.0;
    for (std::size_t k = 0; k < f->size(); ++k) {
      std::vector<Eigen::Vector2d> roi;
      for (const auto& p : side_points_su[side]) {
        if (p.x() >= f->start(k) && p.x() < f->end(k)) roi.push_back(p);
      }
      BandRansacOptions ro = o.ransac;
      ro.seed = o.ransac.seed + static_cast<uint32_t>(2 * k + side);
      for (auto& c : FindLineCandidates(roi, f->start(k), f->end(k), o.roi_inner_m, o.roi_outer_m, expected_slope, ro)) {
        f->cands[side][k].push_back({std::move(c), BoundaryMass::Vacuous(), false});
      }
    }
  }
}

// Step 3: every candidate's evidence (Weigh), decided by seed 002 eq. 6; per side and segment the boundary is
// the innermost of the accepted candidates, starting from the most believed one.
void RoadBoundaryTracker::WeighCandidates(Frame* f) {
  const RoadBoundaryOptions& o = options_;
  for (int side = 0; side < 2; ++side) {
    for (std::size_t k = 0; k < f->size(); ++k) {
      std::vector<Scored>& cands = f->cands[side][k];
      int best = -1;
      for (std::size_t c = 0; c < cands.size(); ++c) {
        Scored& sc = cands[c];
        sc.mass = Weigh(*f, side, k, sc.line, &sc.inner);
        sc.accepted = Decide(sc.mass) == BoundaryDecision::kBoundary;
        if (sc.accepted && (best < 0 || MoreBelieved(sc, cands[static_cast<std::size_t>(best)]))) best = static_cast<int>(c);
      }
      best = Innermost(cands, best, f->start(k), f->end(k), o.ransac.band_width_m);
      f->accepted_at[side][k] = best;
      if (best >= 0) {
        ++counters_.segments_accepted;
        const double dist = std::abs(f->mid(k));
        if (!f->near_mass[side] || dist < 0.5 * o.segment_length_m + 1e-9) {
          f->near_mass[side] = cands[static_cast<std::size_t>(best)].mass;
        }
      }
    }
  }
}

// Step 3, seed 002 section 5: the masses of one candidate of segment k from the sources of Table 1 in the
// order of eq. 22-27, combined by Dempster's rule (eq. 4-5). *inner: accepted by the other sources, but inside
// the track beyond its gate (a challenger's evidence); left unchanged without a track.
BoundaryMass RoadBoundaryTracker::Weigh(const Frame& f, int side, std::size_t k, const LineCandidate& line,
                                        bool* inner) const {
  const RoadBoundaryOptions& o = options_;
  const auto& track = tracks_[side];
  const double s0 = f.start(k), s1 = f.end(k), s_mid = f.mid(k);
  // Seed 002 eq. 22 scales its colour ratio by 0.85; here every source is scaled by that reliability so that
  // no single one is ever certain (a certain source would make all others irrelevant).
  const double rel = o.source_reliability;
  // Support: the segment's coverage by inliers, radar's stand-in for the colour of eq. 22.
  BoundaryMass m = BoundaryMass::Hedged(rel * std::min(1.0, line.coverage / o.full_support_coverage));
  if (o.use_direction) {  // eq. 24: against the path's direction
    m = Combine(m, BoundaryMass::Hedged(rel * TrapezoidSupport(std::atan(line.a), o.direction_tolerance_rad, o.direction_threshold_rad)));
  }
  if (o.use_width && width_m_) {  // eq. 23: against the other side's candidates
    double p = 0.0;
    for (const auto& other : f.cands[1 - side][k]) {
      p = std::max(p, TrapezoidSupport(UAt(line, s_mid) + UAt(other.line, s_mid) - *width_m_, o.width_tolerance_m, o.width_threshold_m));
    }
    if (!f.cands[1 - side][k].empty()) m = Combine(m, BoundaryMass::Hedged(rel * p));
  }
  if (o.use_tracking && track) {  // eq. 25 and 27: against the Kalman prediction
    const double tol = DeltaTolerance(o, track->kf, s_mid), thr = DeltaThreshold(o, tol);
    *inner = Decide(m) == BoundaryDecision::kBoundary && UAt(line, s0) < track->kf.At(s0) - thr &&
             UAt(line, s1) < track->kf.At(s1) - thr;
    m = Combine(m, BoundaryMass::Decisive(rel * TrapezoidSupport(std::atan(line.a) - std::atan(track->kf.a()),
                                                           o.delta_direction_tolerance_rad, o.delta_direction_threshold_rad)));
    m = Combine(m, BoundaryMass::Decisive(rel * TrapezoidSupport(Deviation(line, track->kf, s0, s1), tol, thr)));
  }
  return m;
}

// Seed 002 section 4.1 clue 3 ("the road width is similar to the predefined one", eq. 23's W_design), without a
// configured width: learned from the segments where both sides accepted a well-covered line.
void RoadBoundaryTracker::LearnRoadWidth(const Frame& f) {
  const RoadBoundaryOptions& o = options_;
  if (o.road_width_m > 0.0) return;
  for (std::size_t k = 0; k < f.size(); ++k) {
    const Scored* left = f.accepted(0, k);
    const Scored* right = f.accepted(1, k);
    if (!left || !right) continue;
    const LineCandidate& l = left->line;
    const LineCandidate& r = right->line;
    if (l.coverage < 0.5 * o.full_support_coverage || r.coverage < 0.5 * o.full_support_coverage) continue;
    const double s_mid = f.mid(k);
    const double w = UAt(l, s_mid) + UAt(r, s_mid);
    width_m_ = width_m_ ? 0.95 * *width_m_ + 0.05 * w : w;
  }
}

// Step 4, update (seed 002 section 4.4, eq. 19-21): each side's track fuses the accepted evidence inside its
// gate; it is dropped when it has come inside roi_inner_m or gone drop_after_m without evidence, and started
// where there is evidence but no track.
void RoadBoundaryTracker::UpdateTracks(const Frame& f) {
  const RoadBoundaryOptions& o = options_;
  for (int side = 0; side < 2; ++side) {
    std::vector<Eigen::Vector2d> pts = GatedEvidence(f, side);
    auto& track = tracks_[side];
    // A track that has come inside the region of interest at the vehicle describes no boundary of its road.
    if (track && track->kf.b() < o.roi_inner_m) {
      track.reset();
      ++counters_.tracks_dropped;
    }
    if (pts.empty()) {
      if (track && track->since_evidence_m > o.drop_after_m) {
        track.reset();
        ++counters_.tracks_dropped;
      }
      continue;
    }
    if (!track && o.use_tracking) track = StartTrack(f, side, &pts);
    const double sigma = InlierSigma(o, pts.size());
    if (!o.use_tracking) {
      const Eigen::Vector2d line = LeastSquaresLine(pts);
      if (!track) ++counters_.tracks_started;
      const uint64_t id = track ? track->id : next_track_id_++;
      track = Track{id, LineKalman(o.kalman, line(0), line(1)), 0.0};
    }
    track->kf.Update(pts, sigma);
    track->since_evidence_m = 0.0;
    Cover(pts, &*track);
  }
}

// The inliers of the side's accepted segments inside the track's gate (the delta-distance tolerance): a line
// that other sources accepted but that lies off the track is output for its segment, not allowed to drag the
// track away. Without a track, or without tracking, all of them.
std::vector<Eigen::Vector2d> RoadBoundaryTracker::GatedEvidence(const Frame& f, int side) const {
  const RoadBoundaryOptions& o = options_;
  const auto& track = tracks_[side];
  std::vector<Eigen::Vector2d> pts;
  for (std::size_t k = 0; k < f.size(); ++k) {
    const Scored* accepted = f.accepted(side, k);
    if (!accepted) continue;
    const LineCandidate& line = accepted->line;
    if (track && o.use_tracking &&
        Deviation(line, track->kf, f.start(k), f.end(k)) > DeltaTolerance(o, track->kf, f.mid(k))) {
      continue;
    }
    for (const auto& p : line.inliers) pts.push_back(p);
  }
  return pts;
}

// A new track starts on the innermost accepted segment (the road's own boundary is the innermost structure)
// where the path frame is the path driven (up to one segment ahead), else on the accepted segment nearest the
// vehicle: ahead, the extrapolated path bends away from a road that bends. It is parallel to the path (a
// vehicle keeping its lane drives along its boundaries) and keeps, of *points_su, the evidence along that
// line; one line through all segments would mix offsets into a slant.
RoadBoundaryTracker::Track RoadBoundaryTracker::StartTrack(const Frame& f, int side,
                                                           std::vector<Eigen::Vector2d>* points_su) {
  const RoadBoundaryOptions& o = options_;
  const LineCandidate* inner = nullptr;
  double inner_u = 0.0, inner_s = 0.0;
  bool inner_driven = false;
  for (std::size_t k = 0; k < f.size(); ++k) {
    const Scored* accepted = f.accepted(side, k);
    if (!accepted) continue;
    const LineCandidate& line = accepted->line;
    const double s_mid = f.mid(k), u = UAt(line, s_mid);
    const bool on_driven = f.end(k) <= o.segment_length_m + 1e-6;
    const bool better = !inner || (on_driven && !inner_driven) ||
                        (on_driven == inner_driven && (on_driven ? u < inner_u : std::abs(s_mid) < std::abs(inner_s)));
    if (better) {
      inner = &line;
      inner_u = u;
      inner_s = s_mid;
      inner_driven = on_driven;
    }
  }
  const LineKalman start(o.kalman, 0.0, inner_u);
  std::vector<Eigen::Vector2d> along;
  for (const auto& p : *points_su) {
    if (std::abs(p.y() - UAt(*inner, p.x())) <= o.delta_distance_tolerance_m) along.push_back(p);
  }
  *points_su = std::move(along);
  ++counters_.tracks_started;
  return Track{next_track_id_++, start, 0.0};
}

// Step 4's challengers (not in the seeds): structure that the tracking sources reject because it lies inside
// the track, but that the other sources accept, is followed by a second filter; once confirmed it replaces the
// track (the road's own boundary is the innermost structure). A track started on clutter beyond the real
// boundary (trees behind sparse delineators) does not lock it out for good. `lone_hit_s`: how long one radar
// hit stays an edge (evidence seen for longer was seen again).
void RoadBoundaryTracker::FollowChallengers(const Frame& f, double driven_m, int64_t stamp_ns, double lone_hit_s) {
  const RoadBoundaryOptions& o = options_;
  for (int side = 0; side < 2; ++side) {
    auto& track = tracks_[side];
    auto& ch = challengers_[side];
    if (!track || !o.use_tracking) {
      ch.reset();
      continue;
    }
    if (ch) {
      ch->kf.Predict(driven_m);
      ch->since_evidence_m += driven_m;
    }
    const LineCandidate* innermost = nullptr;
    std::vector<Eigen::Vector2d> pts;
    for (std::size_t k = 0; k < f.size(); ++k) {
      for (const Scored& sc : f.cands[side][k]) {
        if (!sc.inner) continue;
        const double s_mid = f.mid(k);
        if (ch && std::abs(UAt(sc.line, s_mid) - ch->kf.At(s_mid)) <= DeltaTolerance(o, ch->kf, s_mid)) {
          for (const auto& p : sc.line.inliers) pts.push_back(p);
        }
        if (!innermost || sc.line.b < innermost->b) innermost = &sc.line;
      }
    }
    if (!pts.empty()) {
      ch->kf.Update(pts, InlierSigma(o, pts.size()));
      ch->evidence_m += driven_m;
      ch->since_evidence_m = 0.0;
      Cover(pts, &*ch);
      ch->last_evidence_ns = stamp_ns;
    } else if (innermost && (!ch || ch->since_evidence_m > o.segment_length_m)) {
      ch = Track{0, LineKalman(o.kalman, innermost->a, innermost->b), 0.0};
      Cover(innermost->inliers, &*ch);
      ch->first_evidence_ns = ch->last_evidence_ns = stamp_ns;
      ch->kf.Update(innermost->inliers, o.point_sigma_m);
    } else if (ch && ch->since_evidence_m > o.drop_after_m) {
      ch.reset();
    }
    // Confirmed: seen over challenge_after_m of driving and either along as much road as the track (up to
    // challenge_after_m), or - while the track itself goes unseen - for more than twice as long as a lone
    // hit lasts (a mover passing beside the vehicle, static-looking for a moment, leaves hits that last
    // one lifetime after the pass).
    const auto confirmed = [&] {
      if (ch->evidence_m < o.challenge_after_m) return false;
      if (track->covered_m() < o.challenge_after_m || ch->covered_m() >= o.challenge_after_m) return true;
      const double seen_s = 1e-9 * static_cast<double>(ch->last_evidence_ns - ch->first_evidence_ns);
      return track->since_evidence_m > 0.0 && seen_s > 2.0 * lone_hit_s;
    };
    if (ch && confirmed()) {
      track = *ch;
      track->id = next_track_id_++;
      track->since_evidence_m = track->evidence_m = 0.0;
      ch.reset();
      ++counters_.tracks_started;
      ++counters_.tracks_dropped;
    }
  }
}

// Output: the side's polyline in the world frame, segment by segment: the accepted line where there is one
// (its confidence: m(C1)), else the track's prediction (confidence falling with the track's sigma); nullopt
// when the side has neither.
std::optional<BoundaryEstimate> RoadBoundaryTracker::Estimate(const Frame& f, int side) {
  const RoadBoundaryOptions& o = options_;
  const double sign = side == 0 ? 1.0 : -1.0;
  const auto& track = tracks_[side];
  bool any_accepted = false;
  for (std::size_t k = 0; k < f.size(); ++k) any_accepted |= f.accepted_at[side][k] >= 0;
  if (!track && !any_accepted) return std::nullopt;
  BoundaryEstimate est;
  est.track_id = track ? track->id : 0;
  est.side = side == 0 ? BoundarySideKind::kLeft : BoundarySideKind::kRight;
  est.measured = any_accepted;
  for (std::size_t k = 0; k < f.size(); ++k) {
    const Scored* accepted = f.accepted(side, k);
    const LineCandidate* line = accepted ? &accepted->line : nullptr;
    if (!line && !track) continue;
    double conf;
    if (line) {
      conf = accepted->mass.boundary;
    } else {
      ++counters_.segments_predicted;
      const double sig = track->kf.SigmaAt(f.mid(k));
      conf = 0.5 * std::exp(-0.5 * sig * sig / (o.delta_distance_tolerance_m * o.delta_distance_tolerance_m));
    }
    const auto u_at = [&](double s) { return line ? UAt(*line, s) : track->kf.At(s); };
    for (double s = f.start(k);; s += o.path_step_m) {
      const double sc = std::min(s, f.end(k));
      // Segments need not join: each starts where its own line is; a vertex's confidence is that of the
      // polyline segment ending at it.
      if (!est.points_world.empty()) est.segment_confidence.push_back(conf);
      est.points_world.push_back(f.path.ToWorld(sc, sign * u_at(sc)));
      if (sc >= f.end(k) - 1e-9) break;
    }
  }
  if (est.points_world.size() < 2) return std::nullopt;
  est.lateral_distance_m = track ? std::abs(track->kf.At(0.0)) : 0.0;
  est.mass = f.near_mass[side].value_or(BoundaryMass::Vacuous());
  return est;
}

}  // namespace fleetslam
