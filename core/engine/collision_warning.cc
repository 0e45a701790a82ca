#include "core/engine/collision_warning.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/math.h"
#include "core/common/option_checks.h"

namespace fleetslam {
namespace {

constexpr double kStraightCurvature1pm = 1e-4;  // a 10 km radius
constexpr double kMinTurningSpeedMps = 1.0;
constexpr double kMaxLeaderHeadingRad = 0.25 * kPi;  // a leader drives the ego's way: within 45 degrees
constexpr double kMinBendTurnRad = 0.05;             // a leader found by its heading has turned at least ~3 degrees
constexpr std::size_t kMaxLeaders = 8;

// One piece of the corridor's path: the arc of curvature kappa from `start` (ego frame, heading along its x),
// from arc length s0_m of the whole path on, length_m long (infinite for the last piece).
struct Piece {
  Rigid2d start;
  double kappa_1pm = 0.0;
  double s0_m = 0.0;
  double length_m = std::numeric_limits<double>::infinity();
};

struct PathPoint {
  double s_m = 0.0, l_m = 0.0, heading_rad = 0.0;  // heading: the path's tangent, ego frame
};

// The corridor's path: arcs from the ego through each leader's centre, then on at the last turn (header).
class CorridorPath {
 public:
  explicit CorridorPath(std::vector<Piece> pieces) : pieces_(std::move(pieces)) {}

  // The point's path coordinates on the piece whose span holds it, nearest the path (any piece if none does:
  // just outside a kink at a leader).
  PathPoint Locate(const Eigen::Vector2d& p_ego_m) const {
    PathPoint best, fallback;
    bool found = false;
    double best_l = std::numeric_limits<double>::infinity(), fallback_l = best_l;
    for (std::size_t k = 0; k < pieces_.size(); ++k) {
      const Piece& piece = pieces_[k];
      const Eigen::Vector2d c = PathCoordinates(piece.start.inverse() * p_ego_m, piece.kappa_1pm);
      const PathPoint pp{piece.s0_m + c.x(), c.y(), piece.start.yaw_rad() + piece.kappa_1pm * c.x()};
      const bool inside = (k == 0 || c.x() >= 0.0) && c.x() <= piece.length_m;
      if (inside && std::abs(c.y()) < best_l) {
        best = pp;
        best_l = std::abs(c.y());
        found = true;
      }
      if (std::abs(c.y()) < fallback_l) {
        fallback = pp;
        fallback_l = std::abs(c.y());
      }
    }
    return found ? best : fallback;
  }

 private:
  std::vector<Piece> pieces_;
};

// The arc from the origin along x through `q` (x > 0): its curvature and length.
Piece ArcThrough(const Rigid2d& start, const Eigen::Vector2d& q, double s0_m) {
  Piece piece;
  piece.start = start;
  piece.s0_m = s0_m;
  const double d2 = q.squaredNorm();
  piece.kappa_1pm = 2.0 * q.y() / d2;
  const double turn_rad = 2.0 * std::atan2(q.y(), q.x());
  piece.length_m = std::abs(piece.kappa_1pm) < kStraightCurvature1pm ? q.norm() : turn_rad / piece.kappa_1pm;
  return piece;
}

// The next leader ahead of `node` (a pose on the path, its tail turning at `kappa_1pm`): the index of a fleet
// vehicle not yet in the string, or objects.size(). A candidate is off the path it would continue by:
// (a) its centre's distance from the tail's arc, when within the corridor's half width;
// (b) in a bend the tail misses (the tail's turn is only the average turn from the node behind): when its bearing
//     phi from the node lies between the node's heading and its own psi (a path of one-signed curvature between
//     them; a car beside it in the next lane is off that by the lane's width), within the corridor's half width,
//     its distance from the arc its heading implies (phi = psi / 2);
// the smaller; the string takes the candidate least off the path, a metre per kLeaderDistanceWeight metres of
// distance added (the nearer of two on the path).
constexpr double kLeaderDistanceWeight = 50.0;

std::size_t NextLeader(const Rigid2d& node, double kappa_1pm, double min_x_m, const std::vector<MergedObject>& objects,
                       const std::vector<bool>& used, const CollisionWarningOptions& options) {
  std::size_t best = objects.size();
  double best_score = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const MergedObject& o = objects[k];
    if (!o.is_vehicle || used[k]) continue;
    const Rigid2d T_node_o = node.inverse() * o.T_ego_object;
    const Eigen::Vector2d q = T_node_o.translation();
    const double psi = T_node_o.yaw_rad(), distance_m = q.norm();
    if (q.x() <= min_x_m || distance_m > options.leader_max_distance_m || std::abs(psi) > kMaxLeaderHeadingRad) continue;
    const Eigen::Vector2d v_node = node.rotation().transpose() * o.velocity_ego_mps;
    if (v_node.dot(Eigen::Vector2d(std::cos(psi), std::sin(psi))) < -options.oncoming_speed_mps) continue;
    double off_m = std::numeric_limits<double>::infinity();
    const Eigen::Vector2d c = PathCoordinates(q, kappa_1pm);
    if (c.x() > 0.0 && std::abs(c.y()) <= options.corridor_half_width_m) off_m = std::abs(c.y());  // (a)
    const double phi = std::atan2(q.y(), q.x()), tol = std::atan2(options.corridor_half_width_m, distance_m);
    if (std::abs(psi) >= kMinBendTurnRad && phi >= std::min(0.0, psi) - tol && phi <= std::max(0.0, psi) + tol) {
      off_m = std::min(off_m, std::abs(phi - 0.5 * psi) * distance_m);  // (b)
    }
    const double score = off_m + distance_m / kLeaderDistanceWeight;
    if (score < best_score) {
      best = k;
      best_score = score;
    }
  }
  return best;
}

// The leader string (seed 001 section 4.1) as the view shows it, and the corridor's path along it.
CorridorPath LeaderStringPath(double kappa_ego_1pm, double ego_front_m, const std::vector<MergedObject>& objects,
                              const CollisionWarningOptions& options) {
  std::vector<Piece> pieces;
  std::vector<bool> used(objects.size(), false);
  Rigid2d node;  // the ego's rear axle
  double kappa_1pm = kappa_ego_1pm, s_m = 0.0, min_x_m = ego_front_m;
  for (std::size_t n = 0; n < kMaxLeaders && options.leader_max_distance_m > 0.0; ++n) {
    const std::size_t k = NextLeader(node, kappa_1pm, min_x_m, objects, used, options);
    if (k == objects.size()) break;
    used[k] = true;
    const Rigid2d& leader = objects[k].T_ego_object;
    const Piece piece = ArcThrough(node, (node.inverse() * leader).translation(), s_m);
    pieces.push_back(piece);
    // On from the leader at its own heading, turning as the string turned from the node to it.
    kappa_1pm = NormalizeAngle(leader.yaw_rad() - node.yaw_rad()) / piece.length_m;
    s_m += piece.length_m;
    node = leader;
    min_x_m = 0.0;
  }
  Piece tail;
  tail.start = node;
  tail.kappa_1pm = kappa_1pm;
  tail.s0_m = s_m;
  pieces.push_back(tail);
  return CorridorPath(std::move(pieces));
}

}  // namespace

const char* WarningLevelName(WarningLevel level) {
  switch (level) {
    case WarningLevel::kNone: return "none";
    case WarningLevel::kCaution: return "caution";
    case WarningLevel::kWarning: return "warning";
  }
  return "none";
}

// On the arc the point at length s is (sin(k s), 1 - cos(k s)) / k, centred at (0, 1 / k): a point's offset from
// the centre, times k, is (sin(k s), -cos(k s)) scaled by k |v|; its distance from the arc is |1 / k| - |v| inward.
Eigen::Vector2d PathCoordinates(const Eigen::Vector2d& p_ego_m, double kappa_1pm) {
  if (std::abs(kappa_1pm) < kStraightCurvature1pm) return p_ego_m;
  const Eigen::Vector2d v = p_ego_m - Eigen::Vector2d(0.0, 1.0 / kappa_1pm);
  const double s_m = std::atan2(kappa_1pm * v.x(), -kappa_1pm * v.y()) / kappa_1pm;
  const double l_m = 1.0 / kappa_1pm - std::copysign(v.norm(), kappa_1pm);
  return {s_m, l_m};
}

bool CollisionWarningOptions::IsValid(std::string* error) const {
  return OptionChecks(error)
      .Positive("corridor_half_width_m", corridor_half_width_m)
      .Positive("deceleration_mps2", deceleration_mps2)
      .NonNegative("driver_response_time_s", driver_response_time_s)
      .Positive("ttc_warning_s", ttc_warning_s)
      .AtLeast("ttc_caution_s", ttc_caution_s, "ttc_warning_s", ttc_warning_s)
      .NonNegative("min_closing_speed_mps", min_closing_speed_mps)
      .NonNegative("oncoming_speed_mps", oncoming_speed_mps)
      .NonNegative("leader_max_distance_m", leader_max_distance_m)
      .ok() &&
         (see_through_ttc_warning_s == 0.0 ||
          OptionChecks(error).AtLeast("see_through_ttc_warning_s", see_through_ttc_warning_s, "ttc_warning_s", ttc_warning_s).ok());
}

std::vector<CollisionWarning> AssessCollisions(double ego_speed_mps, double ego_yaw_rate_radps, double ego_front_m,
                                               const std::vector<MergedObject>& objects,
                                               const CollisionWarningOptions& options) {
  const double kappa_1pm = ego_speed_mps > kMinTurningSpeedMps ? ego_yaw_rate_radps / ego_speed_mps : 0.0;
  const CorridorPath path = LeaderStringPath(kappa_1pm, ego_front_m, objects, options);
  std::vector<CollisionWarning> out;
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const MergedObject& o = objects[k];
    const PathPoint center = path.Locate(o.T_ego_object.translation());
    if (center.s_m <= ego_front_m) continue;  // beside or behind the ego
    double min_s = std::numeric_limits<double>::infinity(), min_l = min_s, max_l = -min_s;
    for (const double a : {-0.5, 0.5}) {
      for (const double b : {-0.5, 0.5}) {
        const PathPoint c = path.Locate(o.T_ego_object * Eigen::Vector2d(a * o.length_m, b * o.width_m));
        min_s = std::min(min_s, c.s_m);
        min_l = std::min(min_l, c.l_m);
        max_l = std::max(max_l, c.l_m);
      }
    }
    if (max_l < -options.corridor_half_width_m || min_l > options.corridor_half_width_m) continue;
    const double v_j = o.velocity_ego_mps.dot(Eigen::Vector2d(std::cos(center.heading_rad), std::sin(center.heading_rad)));
    if (v_j < -options.oncoming_speed_mps) continue;  // oncoming traffic
    CollisionWarning w;
    w.object_index = k;
    w.source_vehicle_id = o.source_vehicle_id;
    w.object_id = o.object_id;
    w.occluded_from_ego = !o.seen_by_ego;
    w.gap_m = std::max(0.0, min_s - ego_front_m);
    w.closing_speed_mps = ego_speed_mps - v_j;
    if (w.closing_speed_mps >= options.min_closing_speed_mps && w.closing_speed_mps > 0.0) {
      const double dv = w.closing_speed_mps;
      w.time_to_collision_s = w.gap_m / dv;                                                              // eq. 13
      w.safe_gap_m = dv * dv / (2.0 * options.deceleration_mps2) + dv * options.driver_response_time_s;  // eq. 15
      const double warn_s = w.occluded_from_ego && options.see_through_ttc_warning_s > 0.0
                                ? options.see_through_ttc_warning_s
                                : options.ttc_warning_s;
      if (*w.time_to_collision_s < warn_s || w.gap_m < w.safe_gap_m) {  // eq. 14
        w.level = WarningLevel::kWarning;
      } else if (*w.time_to_collision_s < options.ttc_caution_s) {
        w.level = WarningLevel::kCaution;
      }
    }
    out.push_back(std::move(w));
  }
  std::stable_sort(out.begin(), out.end(), [](const CollisionWarning& a, const CollisionWarning& b) {
    const double ta = a.time_to_collision_s.value_or(std::numeric_limits<double>::infinity());
    const double tb = b.time_to_collision_s.value_or(std::numeric_limits<double>::infinity());
    if (ta != tb) return ta < tb;
    return a.gap_m < b.gap_m;
  });
  return out;
}

}  // namespace fleetslam
