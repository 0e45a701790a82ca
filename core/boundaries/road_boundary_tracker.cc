#include "core/boundaries/road_boundary_tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Dense>

#include "core/boundaries/path_frame.h"

namespace fleetslam {
namespace {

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

}  // namespace

bool RoadBoundaryOptions::IsValid(std::string* error) const {
  const auto fail = [&](const char* what) {
    *error = std::string("road boundaries: ") + what;
    return false;
  };
  if (!(frame_interval_s >= 0.0)) return fail("frame_interval_s must be >= 0");
  if (!(behind_m >= 0.0) || !(ahead_m >= 0.0) || !(behind_m + ahead_m > 0.0)) return fail("behind_m and ahead_m must be >= 0, not both 0");
  if (!(path_step_m > 0.0) || !(segment_length_m >= path_step_m)) return fail("path_step_m must be > 0 and <= segment_length_m");
  if ((behind_m + ahead_m) / segment_length_m > 200.0) return fail("(behind_m + ahead_m) / segment_length_m must be <= 200 segments");
  if (!(roi_inner_m >= 0.0) || !(roi_outer_m > roi_inner_m)) return fail("roi_outer_m must be > roi_inner_m >= 0");
  if (!(ransac.band_width_m > 0.0) || !(ransac.cell_m > 0.0) || !(ransac.max_slope > 0.0) || ransac.max_candidates < 1) {
    return fail("ransac: band_width_m, cell_m, max_slope must be > 0 and max_candidates >= 1");
  }
  if (!(full_support_coverage > 0.0 && full_support_coverage <= 1.0)) return fail("full_support_coverage must be in (0, 1]");
  if (!(road_width_m >= 0.0)) return fail("road_width_m must be >= 0 (0: learned)");
  if (!(point_sigma_m > 0.0) || !(points_per_segment > 0.0)) return fail("point_sigma_m and points_per_segment must be > 0");
  if (!(drop_after_m > 0.0)) return fail("drop_after_m must be > 0");
  return true;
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
  const RoadBoundaryOptions& o = options_;
  BoundaryFrameResult frame;
  frame.stamp_ns = node.stamp_ns;
  frame.T_world_vehicle = node.T_world_vehicle;
  ++counters_.frames;
  const double driven = since_frame_m_;
  since_frame_m_ = 0.0;

  // The road ahead: a clothoid through the vehicle's heading over the last curvature_window_m of path, by
  // least squares theta(s) = theta0 + kappa s + kappa' s^2 / 2 (s <= 0 behind the vehicle); a plain arc
  // (kappa' = 0) when that stretch is shorter than half the window.
  double curvature = 0.0, curvature_rate = 0.0;
  {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d y = Eigen::Vector3d::Zero();
    double s = 0.0, unwrapped = 0.0;
    for (std::size_t i = poses_.size(); i-- > 0;) {
      if (i + 1 < poses_.size()) {
        s -= (poses_[i + 1].head<2>() - poses_[i].head<2>()).norm();
        unwrapped -= std::remainder(poses_[i + 1].z() - poses_[i].z(), 2.0 * M_PI);
      }
      if (-s > o.curvature_window_m) break;
      const Eigen::Vector3d row(1.0, s, 0.5 * s * s);
      A += row * row.transpose();
      y += row * unwrapped;
    }
    if (-s > 0.5 * o.curvature_window_m) {
      const Eigen::Vector3d x = A.ldlt().solve(y);
      curvature = x(1);
      curvature_rate = x(2);
    } else if (-s > 2.0 * o.path_step_m) {
      curvature = A.topLeftCorner<2, 2>().ldlt().solve(y.head<2>())(1);
    }
  }
  const std::vector<Eigen::Vector3d> poses(poses_.begin(), poses_.end());
  const auto path = MakePathFrame(poses, curvature, o.behind_m, o.ahead_m, o.path_step_m, curvature_rate);
  if (!path) return frame;

  // Edge points in the path frame, split by side (mirrored: u = sign * d > 0).
  const double radius = std::hypot(std::max(o.behind_m, o.ahead_m), o.roi_outer_m);
  std::vector<Eigen::Vector2d> side_points[2];
  for (const auto& p : EdgePoints(grid, node.T_world_vehicle.translation(), radius, o.edges)) {
    const auto sd = path->ToPath(p);
    if (!sd || sd->x() < path->s_min() || sd->x() > path->s_max()) continue;
    const double d = sd->y();
    const int side = d >= 0.0 ? 0 : 1;
    const double u = std::abs(d);
    if (u < o.roi_inner_m || u > o.roi_outer_m) continue;
    side_points[side].emplace_back(sd->x(), u);
  }

  // Segments along the path.
  std::vector<double> seg_start;
  for (double s = std::max(path->s_min(), -o.behind_m); s < std::min(path->s_max(), o.ahead_m) - 1e-6; s += o.segment_length_m) seg_start.push_back(s);
  const std::size_t n_seg = seg_start.size();
  const auto seg_end = [&](std::size_t k) { return std::min(seg_start[k] + o.segment_length_m, std::min(path->s_max(), o.ahead_m)); };

  // Kalman prediction.
  for (auto& t : tracks_) {
    if (!t) continue;
    t->kf.Predict(driven);
    t->since_evidence_m += driven;
  }

  // Candidates per side and segment.
  std::vector<std::vector<Scored>> cands[2];
  for (int side = 0; side < 2; ++side) {
    cands[side].resize(n_seg);
    const double expected_slope = (o.use_tracking && tracks_[side]) ? tracks_[side]->kf.a() : 0.0;
    for (std::size_t k = 0; k < n_seg; ++k) {
      std::vector<Eigen::Vector2d> roi;
      for (const auto& p : side_points[side]) {
        if (p.x() >= seg_start[k] && p.x() < seg_end(k)) roi.push_back(p);
      }
      BandRansacOptions ro = o.ransac;
      ro.seed = o.ransac.seed + static_cast<uint32_t>(2 * k + side);
      for (auto& c : FindLineCandidates(roi, seg_start[k], seg_end(k), o.roi_inner_m, o.roi_outer_m, expected_slope, ro)) {
        cands[side][k].push_back({std::move(c), BoundaryMass::Vacuous(), false});
      }
    }
  }

  // Evidence and decision.
  std::optional<BoundaryMass> near_mass[2];
  std::vector<int> accepted_at[2] = {std::vector<int>(n_seg, -1), std::vector<int>(n_seg, -1)};  // best per segment
  for (int side = 0; side < 2; ++side) {
    const auto& track = tracks_[side];
    for (std::size_t k = 0; k < n_seg; ++k) {
      const double s_mid = 0.5 * (seg_start[k] + seg_end(k));
      int best = -1;
      for (std::size_t c = 0; c < cands[side][k].size(); ++c) {
        Scored& sc = cands[side][k][c];
        // Seed 002 eq. 22 scales its colour ratio by 0.85; here every source is scaled by that reliability so
        // that no single one is ever certain (a certain source would make all others irrelevant).
        const double rel = o.source_reliability;
        BoundaryMass m = BoundaryMass::Hedged(rel * std::min(1.0, sc.line.coverage / o.full_support_coverage));
        if (o.use_direction) {
          m = Combine(m, BoundaryMass::Hedged(rel * TrapezoidSupport(std::atan(sc.line.a), o.direction_tolerance_rad, o.direction_threshold_rad)));
        }
        if (o.use_width && width_m_) {
          double p = 0.0;
          for (const auto& other : cands[1 - side][k]) {
            p = std::max(p, TrapezoidSupport(UAt(sc.line, s_mid) + UAt(other.line, s_mid) - *width_m_, o.width_tolerance_m, o.width_threshold_m));
          }
          if (!cands[1 - side][k].empty()) m = Combine(m, BoundaryMass::Hedged(rel * p));
        }
        if (o.use_tracking && track) {
          const double tol = DeltaTolerance(o, track->kf, s_mid), thr = DeltaThreshold(o, tol);
          sc.inner = Decide(m) == BoundaryDecision::kBoundary && UAt(sc.line, seg_start[k]) < track->kf.At(seg_start[k]) - thr &&
                     UAt(sc.line, seg_end(k)) < track->kf.At(seg_end(k)) - thr;
          m = Combine(m, BoundaryMass::Decisive(rel * TrapezoidSupport(std::atan(sc.line.a) - std::atan(track->kf.a()),
                                                                 o.delta_direction_tolerance_rad, o.delta_direction_threshold_rad)));
          m = Combine(m, BoundaryMass::Decisive(rel * TrapezoidSupport(Deviation(sc.line, track->kf, seg_start[k], seg_end(k)), tol, thr)));
        }
        sc.mass = m;
        sc.accepted = Decide(m) == BoundaryDecision::kBoundary;
        const auto better = [&](const Scored& x, const Scored& y) {
          return x.mass.boundary > y.mass.boundary + 1e-9 || (x.mass.boundary > y.mass.boundary - 1e-9 && x.line.score > y.line.score);
        };
        if (sc.accepted && (best < 0 || better(sc, cands[side][k][static_cast<std::size_t>(best)]))) {
          best = static_cast<int>(c);
        }
      }
      // The road's own boundary is the innermost structure: an accepted line that runs inside the most
      // believed one along the whole segment (not one crossing it at a slant) replaces it.
      for (bool moved = best >= 0; moved;) {
        moved = false;
        const LineCandidate& b = cands[side][k][static_cast<std::size_t>(best)].line;
        for (std::size_t c = 0; c < cands[side][k].size(); ++c) {
          const Scored& sc = cands[side][k][c];
          if (!sc.accepted || static_cast<int>(c) == best) continue;
          const double gap = o.ransac.band_width_m;
          if (UAt(sc.line, seg_start[k]) < UAt(b, seg_start[k]) - gap && UAt(sc.line, seg_end(k)) < UAt(b, seg_end(k)) - gap) {
            best = static_cast<int>(c);
            moved = true;
            break;
          }
        }
      }
      accepted_at[side][k] = best;
      if (best >= 0) {
        ++counters_.segments_accepted;
        const double dist = std::abs(s_mid);
        if (!near_mass[side] || dist < 0.5 * o.segment_length_m + 1e-9) near_mass[side] = cands[side][k][static_cast<std::size_t>(best)].mass;
      }
    }
  }

  // Width learning from confident pairs.
  if (o.road_width_m <= 0.0) {
    for (std::size_t k = 0; k < n_seg; ++k) {
      if (accepted_at[0][k] < 0 || accepted_at[1][k] < 0) continue;
      const auto& l = cands[0][k][static_cast<std::size_t>(accepted_at[0][k])].line;
      const auto& r = cands[1][k][static_cast<std::size_t>(accepted_at[1][k])].line;
      if (l.coverage < 0.5 * o.full_support_coverage || r.coverage < 0.5 * o.full_support_coverage) continue;
      const double s_mid = 0.5 * (seg_start[k] + seg_end(k));
      const double w = UAt(l, s_mid) + UAt(r, s_mid);
      width_m_ = width_m_ ? 0.95 * *width_m_ + 0.05 * w : w;
    }
  }

  // Tracks: update with the accepted segments inside the track's gate (the delta-distance tolerance: a line
  // that other sources accepted but that lies off the track is output for its segment, not allowed to drag the
  // track away), start or drop.
  for (int side = 0; side < 2; ++side) {
    std::vector<Eigen::Vector2d> pts;
    auto& track = tracks_[side];
    for (std::size_t k = 0; k < n_seg; ++k) {
      if (accepted_at[side][k] < 0) continue;
      const auto& line = cands[side][k][static_cast<std::size_t>(accepted_at[side][k])].line;
      if (track && o.use_tracking &&
          Deviation(line, track->kf, seg_start[k], seg_end(k)) > DeltaTolerance(o, track->kf, 0.5 * (seg_start[k] + seg_end(k)))) {
        continue;
      }
      for (const auto& p : line.inliers) pts.push_back(p);
    }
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
    if (!track && o.use_tracking) {
      // A new track starts on the innermost accepted segment (the road's own boundary is the innermost
      // structure) where the path frame is the path driven (up to one segment ahead), else on the accepted
      // segment nearest the vehicle: ahead, the extrapolated path bends away from a road that bends. It takes
      // the evidence along that line; one line through all segments would mix offsets into a slant.
      const LineCandidate* inner = nullptr;
      double inner_u = 0.0, inner_s = 0.0;
      bool inner_driven = false;
      for (std::size_t k = 0; k < n_seg; ++k) {
        if (accepted_at[side][k] < 0) continue;
        const auto& line = cands[side][k][static_cast<std::size_t>(accepted_at[side][k])].line;
        const double s_mid = 0.5 * (seg_start[k] + seg_end(k)), u = UAt(line, s_mid);
        const bool on_driven = seg_end(k) <= o.segment_length_m + 1e-6;
        const bool better = !inner || (on_driven && !inner_driven) ||
                            (on_driven == inner_driven && (on_driven ? u < inner_u : std::abs(s_mid) < std::abs(inner_s)));
        if (better) {
          inner = &line;
          inner_u = u;
          inner_s = s_mid;
          inner_driven = on_driven;
        }
      }
      // Parallel to the path (a vehicle keeping its lane drives along its boundaries).
      const LineKalman start(o.kalman, 0.0, inner_u);
      std::vector<Eigen::Vector2d> along;
      for (const auto& p : pts) {
        if (std::abs(p.y() - UAt(*inner, p.x())) <= o.delta_distance_tolerance_m) along.push_back(p);
      }
      pts = std::move(along);
      ++counters_.tracks_started;
      track = Track{next_track_id_++, start, 0.0};
    }
    const double sigma = InlierSigma(o, pts.size());
    if (!o.use_tracking) {
      // Without tracking (the ablation), each frame's line is the least-squares line of its accepted evidence.
      double a = 0.0, b = 0.0;
      {
        Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
        Eigen::Vector2d y = Eigen::Vector2d::Zero();
        for (const auto& p : pts) {
          const Eigen::Vector2d h(p.x(), 1.0);
          A += h * h.transpose();
          y += h * p.y();
        }
        A(0, 0) += 1e2;  // weak prior on slope 0 (one post defines no direction)
        const Eigen::Vector2d x = A.ldlt().solve(y);
        a = x(0);
        b = x(1);
      }
      if (!track) ++counters_.tracks_started;
      const uint64_t id = track ? track->id : next_track_id_++;
      track = Track{id, LineKalman(o.kalman, a, b), 0.0};
    }
    track->kf.Update(pts, sigma);
    track->since_evidence_m = 0.0;
    Cover(pts, &*track);
  }

  // Evidence seen for longer than one radar hit stays an edge was seen again.
  const double lone_hit_s = LoneHitEdgeSeconds(grid.options(), o.edges);
  // Challengers: structure that the tracking sources reject because it lies inside the track, but that the
  // other sources accept, is followed by a second filter; once confirmed it replaces the track (the road's
  // own boundary is the innermost structure). A track started on clutter beyond the real boundary (trees
  // behind sparse delineators) does not lock it out for good.
  for (int side = 0; side < 2; ++side) {
    auto& track = tracks_[side];
    auto& ch = challengers_[side];
    if (!track || !o.use_tracking) {
      ch.reset();
      continue;
    }
    if (ch) {
      ch->kf.Predict(driven);
      ch->since_evidence_m += driven;
    }
    const LineCandidate* innermost = nullptr;
    std::vector<Eigen::Vector2d> pts;
    for (std::size_t k = 0; k < n_seg; ++k) {
      for (const Scored& sc : cands[side][k]) {
        if (!sc.inner) continue;
        const double s_mid = 0.5 * (seg_start[k] + seg_end(k));
        if (ch && std::abs(UAt(sc.line, s_mid) - ch->kf.At(s_mid)) <= DeltaTolerance(o, ch->kf, s_mid)) {
          for (const auto& p : sc.line.inliers) pts.push_back(p);
        }
        if (!innermost || sc.line.b < innermost->b) innermost = &sc.line;
      }
    }
    if (!pts.empty()) {
      ch->kf.Update(pts, InlierSigma(o, pts.size()));
      ch->evidence_m += driven;
      ch->since_evidence_m = 0.0;
      Cover(pts, &*ch);
      ch->last_evidence_ns = node.stamp_ns;
    } else if (innermost && (!ch || ch->since_evidence_m > o.segment_length_m)) {
      ch = Track{0, LineKalman(o.kalman, innermost->a, innermost->b), 0.0};
      Cover(innermost->inliers, &*ch);
      ch->first_evidence_ns = ch->last_evidence_ns = node.stamp_ns;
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

  // Output polylines.
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? 1.0 : -1.0;
    const auto& track = tracks_[side];
    bool any_accepted = false;
    for (std::size_t k = 0; k < n_seg; ++k) any_accepted |= accepted_at[side][k] >= 0;
    if (!track && !any_accepted) continue;
    BoundaryEstimate est;
    est.track_id = track ? track->id : 0;
    est.side = side == 0 ? BoundarySideKind::kLeft : BoundarySideKind::kRight;
    est.measured = any_accepted;
    for (std::size_t k = 0; k < n_seg; ++k) {
      const int best = accepted_at[side][k];
      const LineCandidate* line = best >= 0 ? &cands[side][k][static_cast<std::size_t>(best)].line : nullptr;
      if (!line && !track) continue;
      double conf;
      if (line) {
        conf = cands[side][k][static_cast<std::size_t>(best)].mass.boundary;
      } else {
        ++counters_.segments_predicted;
        const double s_mid = 0.5 * (seg_start[k] + seg_end(k));
        const double sig = track->kf.SigmaAt(s_mid);
        conf = 0.5 * std::exp(-0.5 * sig * sig / (o.delta_distance_tolerance_m * o.delta_distance_tolerance_m));
      }
      const auto u_at = [&](double s) { return line ? UAt(*line, s) : track->kf.At(s); };
      for (double s = seg_start[k];; s += o.path_step_m) {
        const double sc = std::min(s, seg_end(k));
        // Segments need not join: each starts where its own line is; a vertex's confidence is that of the
        // polyline segment ending at it.
        if (!est.points_world.empty()) est.segment_confidence.push_back(conf);
        est.points_world.push_back(path->ToWorld(sc, sign * u_at(sc)));
        if (sc >= seg_end(k) - 1e-9) break;
      }
    }
    if (est.points_world.size() < 2) continue;
    est.lateral_distance_m = track ? std::abs(track->kf.At(0.0)) : 0.0;
    est.mass = near_mass[side].value_or(BoundaryMass::Vacuous());
    frame.boundaries.push_back(std::move(est));
  }
  frame.compute_ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return frame;
}

}  // namespace fleetslam
