#include "core/boundaries/road_boundary_tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/common/testing/invalid_options.h"

namespace fleetslam {
namespace {

constexpr int64_t kMs = 1'000'000;

struct Drive {
  // Vehicle pose at arc length s; a boundary point at arc length s, side (+1 left), offset.
  std::function<Rigid2d(double)> pose;
  std::function<Eigen::Vector2d(double, int, double)> boundary;
};

Drive Straight() {
  return {[](double s) { return Rigid2d({s, 0.0}, 0.0); },
          [](double s, int side, double off) { return Eigen::Vector2d(s, side * off); }};
}

Drive Bend(double radius) {
  // Left bend around (0, radius).
  return {[radius](double s) {
            const double t = s / radius;
            return Rigid2d({radius * std::sin(t), radius * (1 - std::cos(t))}, t);
          },
          [radius](double s, int side, double off) {
            const double t = s / radius, r = radius - side * off;
            return Eigen::Vector2d(r * std::sin(t), radius - r * std::cos(t));
          }};
}

// Drives at 15 m/s for `seconds`, seeing the boundary objects (every `spacing_m` on each side) within 40 m as
// static detections, 10 cycles per second. Returns the frames.
std::vector<BoundaryFrameResult> DriveAndTrack(const Drive& drive, double left_m, double right_m, double spacing_m, double seconds,
                                     const RoadBoundaryOptions& options = {}) {
  LiveGrid grid(LiveGridOptions{});
  RoadBoundaryTracker tracker(options);
  std::vector<BoundaryFrameResult> frames;
  for (int k = 0; k * 0.1 <= seconds; ++k) {
    const double s = 15.0 * 0.1 * k;
    const Rigid2d T = drive.pose(s);
    std::vector<Ray> rays;
    for (double b = std::floor((s - 40.0) / spacing_m) * spacing_m; b <= s + 40.0; b += spacing_m) {
      if (b < 0.0) continue;
      rays.push_back({T.translation(), drive.boundary(b, +1, left_m), 0.1});
      rays.push_back({T.translation(), drive.boundary(b, -1, right_m), 0.1});
    }
    const int64_t stamp = (k + 1) * 100 * kMs;
    grid.Update(stamp, T.translation(), rays);
    if (auto f = tracker.AddNode({stamp, T}, grid)) frames.push_back(std::move(*f));
  }
  return frames;
}

// Largest distance from the estimated polyline's vertices to the true boundary near the vehicle.
double WorstError(const Drive& drive, const BoundaryEstimate& b, double s_vehicle, double offset) {
  double worst = 0.0;
  const int side = b.side == BoundarySideKind::kLeft ? +1 : -1;
  for (const auto& p : b.points_world) {
    double best = INFINITY;
    for (double s = s_vehicle - 40.0; s <= s_vehicle + 40.0; s += 0.05) best = std::min(best, (drive.boundary(s, side, offset) - p).norm());
    worst = std::max(worst, best);
  }
  return worst;
}

TEST(RoadBoundaryTrackerTest, OptionsAreValidated) {
  testing::ExpectErrorsNameTheirKeys<RoadBoundaryOptions>({
      FLEETSLAM_SPOIL(frame_interval_s, -0.2),
      FLEETSLAM_SPOIL(behind_m, -1.0),
      FLEETSLAM_SPOIL(ahead_m, -1.0),
      {"ahead_m", [](RoadBoundaryOptions* o) { o->behind_m = o->ahead_m = 0.0; }},
      FLEETSLAM_SPOIL(path_step_m, 0.0),
      FLEETSLAM_SPOIL(curvature_window_m, -1.0),
      FLEETSLAM_SPOIL(segment_length_m, 1.0),  // shorter than path_step_m
      {"segment_length_m",  // 300 segments
       [](RoadBoundaryOptions* o) {
         o->segment_length_m = 0.2;
         o->path_step_m = 0.1;
       }},
      FLEETSLAM_SPOIL(roi_inner_m, -0.1),
      FLEETSLAM_SPOIL(roi_outer_m, 0.5),  // inside roi_inner_m
      FLEETSLAM_SPOIL(edges.occupied_probability, 0.4),
      FLEETSLAM_SPOIL(ransac.band_width_m, 0.0),
      FLEETSLAM_SPOIL(ransac.max_candidates, 0),
      FLEETSLAM_SPOIL(full_support_coverage, 0.0),
      FLEETSLAM_SPOIL(full_support_coverage, 1.5),
      FLEETSLAM_SPOIL(source_reliability, 0.0),
      FLEETSLAM_SPOIL(source_reliability, 1.1),
      FLEETSLAM_SPOIL(direction_tolerance_rad, -0.1),
      FLEETSLAM_SPOIL(direction_threshold_rad, 0.01),  // below its tolerance
      FLEETSLAM_SPOIL(road_width_m, -1.0),
      FLEETSLAM_SPOIL(width_tolerance_m, -0.5),
      FLEETSLAM_SPOIL(width_threshold_m, 0.1),
      FLEETSLAM_SPOIL(delta_direction_tolerance_rad, -0.1),
      FLEETSLAM_SPOIL(delta_direction_threshold_rad, 0.01),
      FLEETSLAM_SPOIL(delta_distance_tolerance_m, 0.0),  // divides the predicted segments' confidence
      FLEETSLAM_SPOIL(delta_distance_threshold_m, 0.1),
      FLEETSLAM_SPOIL(kalman.initial_sigma_b, 0.0),
      FLEETSLAM_SPOIL(point_sigma_m, 0.0),
      FLEETSLAM_SPOIL(points_per_segment, -5.0),
      FLEETSLAM_SPOIL(drop_after_m, 0.0),
      FLEETSLAM_SPOIL(challenge_after_m, -1.0),
      FLEETSLAM_SPOIL(challenge_after_m, std::nan("")),
  });
  RoadBoundaryOptions o;
  o.challenge_after_m = -1.0;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "challenge_after_m: must be > 0, got -1");
}

TEST(RoadBoundaryTrackerTest, GuardrailsOnAStraightRoad) {
  const auto frames = DriveAndTrack(Straight(), 4.0, 7.0, 0.5, 8.0);
  ASSERT_GE(frames.size(), 35u);
  const auto& last = frames.back();
  ASSERT_EQ(last.boundaries.size(), 2u);
  const double s = last.T_world_vehicle.x_m();
  for (const auto& b : last.boundaries) {
    const double off = b.side == BoundarySideKind::kLeft ? 4.0 : 7.0;
    EXPECT_NEAR(b.lateral_distance_m, off, 0.15);
    EXPECT_LT(WorstError(Straight(), b, s, off), 0.3);
    EXPECT_TRUE(b.measured);
    EXPECT_GT(b.mass.boundary, b.mass.not_boundary);
    EXPECT_EQ(b.segment_confidence.size() + 1, b.points_world.size());
  }
  EXPECT_GT(last.compute_ms, 0.0);
}

TEST(RoadBoundaryTrackerTest, FollowsABend) {
  const Drive bend = Bend(60.0);
  const auto frames = DriveAndTrack(bend, 4.0, 3.0, 1.0, 10.0);
  const auto& last = frames.back();
  ASSERT_EQ(last.boundaries.size(), 2u);
  // Where it was after 150 m on the bend.
  const double s = 150.0;
  for (const auto& b : last.boundaries) {
    const double off = b.side == BoundarySideKind::kLeft ? 4.0 : 3.0;
    EXPECT_LT(WorstError(bend, b, s, off), 0.5) << (b.side == BoundarySideKind::kLeft ? "left" : "right");
  }
}

TEST(RoadBoundaryTrackerTest, SparsePostsAreBridgedByTracking) {
  // A post every 20 m on each side: most segments have no evidence, yet every frame after the first
  // seconds reports both boundaries near the truth.
  const auto frames = DriveAndTrack(Straight(), 5.0, 2.5, 20.0, 12.0);
  int with_both = 0, checked = 0;
  for (const auto& f : frames) {
    if (f.stamp_ns < 3000 * kMs) continue;
    ++checked;
    if (f.boundaries.size() != 2) continue;
    ++with_both;
    for (const auto& b : f.boundaries) {
      EXPECT_NEAR(b.lateral_distance_m, b.side == BoundarySideKind::kLeft ? 5.0 : 2.5, 0.3);
    }
  }
  EXPECT_GT(checked, 30);
  EXPECT_EQ(with_both, checked);
}

using Seen = std::function<std::vector<Eigen::Vector2d>(double)>;

// The objects at x = k * spacing_m (k >= 0), `left_m` left of the x axis, within 30 m of s.
std::vector<Eigen::Vector2d> Every(double spacing_m, double from_m, double left_m, double s) {
  std::vector<Eigen::Vector2d> p;
  for (double b = from_m; b <= s + 30.0; b += spacing_m) {
    if (b >= s - 30.0) p.emplace_back(b, left_m);
  }
  return p;
}

// Drives along x at 15 m/s, 10 cycles per second, seeing `seen(s)`'s world points as static detections.
// Returns the left boundary's lateral distance in the last frame.
double LeftAfter(const Seen& seen, double seconds) {
  LiveGrid grid(LiveGridOptions{});
  RoadBoundaryTracker tracker(RoadBoundaryOptions{});
  std::optional<BoundaryFrameResult> last;
  for (int k = 0; k * 0.1 <= seconds; ++k) {
    const double s = 1.5 * k;
    std::vector<Ray> rays;
    for (const auto& p : seen(s)) rays.push_back({{s, 0.0}, p, 0.1});
    const int64_t stamp = (k + 1) * 100 * kMs;
    grid.Update(stamp, {s, 0.0}, rays);
    if (auto f = tracker.AddNode({stamp, Rigid2d({s, 0.0}, 0.0)}, grid)) last = f;
  }
  for (const auto& b : last->boundaries) {
    if (b.side == BoundarySideKind::kLeft) return b.lateral_distance_m;
  }
  return 0.0;
}

TEST(RoadBoundaryTrackerTest, AnInnerStructureAlongTheRoadReplacesTheTrackALoneObjectDoesNot) {
  // A rail 4 m left; from s = 100 m on, a second rail 2 m left of the path: the road's own boundary is the
  // innermost.
  const Seen rails = [](double s) {
    auto p = Every(1.0, 0.0, 4.0, s);
    for (const auto& q : Every(1.0, 100.0, 2.0, s)) p.push_back(q);
    return p;
  };
  EXPECT_NEAR(LeftAfter(rails, 12.0), 2.0, 0.2);
  // One object 2 m left at s = 100 m, seen in every cycle while it is within 30 m: it stays in the window
  // for 60 m of driving, but covers no road, and the rail's track is seen all along. It stays on the rail.
  const Seen rail_and_object = [](double s) {
    auto p = Every(1.0, 0.0, 4.0, s);
    if (std::abs(s - 100.0) <= 30.0) p.emplace_back(100.0, 2.0);
    return p;
  };
  EXPECT_NEAR(LeftAfter(rail_and_object, 9.0), 4.0, 0.2);
}

TEST(RoadBoundaryTrackerTest, ATrackStartsOnTheInnermostStructureParallelToThePath) {
  // In the first frame, a hedge 9 m left all along and a rail 4 m left beside the vehicle (s <= 12 m) only:
  // the left boundary starts on the rail, not on a line through the rail and the hedge farther ahead.
  const Seen hedge_and_rail = [](double s) {
    auto p = Every(1.0, 0.0, 9.0, s);
    for (const auto& q : Every(1.0, 0.0, 4.0, std::min(s, -18.0))) p.push_back(q);
    return p;
  };
  EXPECT_NEAR(LeftAfter(hedge_and_rail, 0.0), 4.0, 0.2);
}

TEST(RoadBoundaryTrackerTest, APostSeenAgainReplacesATrackBridgingAGap) {
  // Trees 8 m left every 100 m start the track; posts 4 m left every 80 m from s = 130 m. From s = 130 m the
  // track has no evidence (the tree at 100 m has left the window, the next is in view from s = 170 m), and
  // the post at 130 m, in view from s = 100 m, is seen for more than twice as long as one radar hit stays
  // in the live grid (3.6 s) by s = 155 m: at s = 175 m the post's line is the boundary, before a second
  // post (in view from s = 180 m) would cover road.
  const Seen trees_and_posts = [](double s) {
    auto p = Every(100.0, 0.0, 8.0, s);
    for (const auto& q : Every(80.0, 130.0, 4.0, s)) p.push_back(q);
    return p;
  };
  EXPECT_NEAR(LeftAfter(trees_and_posts, 175.0 / 15.0), 4.0, 0.2);
}

TEST(RoadBoundaryTrackerTest, AMoverPassingBesideTheVehicleDoesNotReplaceATrackBridgingAGap) {
  // Posts 4 m left every 100 m; the track goes unseen from s = 130 m to 170 m. Meanwhile an oncoming
  // vehicle passes 2 m left (s = 132-138 m) and its static-looking detections are mapped: hits along 4 m
  // for 0.4 s, which stay edges for one lone-hit lifetime (1.8 s) after. At s = 168 m the track is still
  // the posts' line.
  const Seen posts_and_pass = [](double s) {
    auto p = Every(100.0, 0.0, 4.0, s);
    if (s >= 132.0 && s <= 138.0) {
      for (double d = -2.0; d <= 2.0; d += 0.5) p.emplace_back(s + d, 2.0);
    }
    return p;
  };
  EXPECT_NEAR(LeftAfter(posts_and_pass, 168.0 / 15.0), 4.0, 0.2);
}

TEST(RoadBoundaryTrackerTest, TrackIsDroppedWhenEvidenceStaysAbsent) {
  RoadBoundaryOptions o;
  o.drop_after_m = 30.0;
  LiveGrid grid(LiveGridOptions{});
  RoadBoundaryTracker tracker(o);
  std::optional<BoundaryFrameResult> last;
  for (int k = 0; k < 100; ++k) {
    const double s = 1.5 * k;
    std::vector<Ray> rays;
    if (k < 30) {
      for (double b = std::max(0.0, std::floor(s) - 30.0); b <= s + 30.0; b += 1.0) rays.push_back({{s, 0.0}, {b, 4.0}, 0.1});
    }
    grid.Update((k + 1) * 100 * kMs, {s, 0.0}, rays);
    if (auto f = tracker.AddNode({(k + 1) * 100 * kMs, Rigid2d({s, 0.0}, 0.0)}, grid)) last = f;
  }
  ASSERT_TRUE(last);
  EXPECT_TRUE(last->boundaries.empty());
  EXPECT_EQ(tracker.counters().tracks_dropped, 1u);
}

}  // namespace
}  // namespace fleetslam
