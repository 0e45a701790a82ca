// See-through forward collision warning (seed 001 section 5.1): for every object of a merged view ahead of the
// ego in its corridor, whoever sees it (also objects only other vehicles see), the time-based and the
// distance-based criteria of the seed.
//
// Geometry, in the ego vehicle frame at the view's stamp. The corridor is the band of half width w about a path
// that follows the leader string (seed 001 section 4.1: the fleet vehicles ahead of the ego one after another,
// each placed by its own pose). From the ego's rear axle, turning at its current curvature kappa = yaw rate /
// speed (straight below 1 m/s or for |kappa| < 1e-4 1/m), the next leader is a fleet vehicle ahead, at most
// leader_max_distance_m on, heading within 45 degrees of the node's way and not oncoming, that is either
//   (a) with its centre within w of the node's onward arc, or
//   (b) in a bend that arc misses: turned at least 0.05 rad from the node, its bearing from the node between the
//       node's heading and its own (a bend of one-signed curvature; a car in the next lane is off that by the
//       lane's width), within the angle w subtends at its distance;
// the one least off the path (a: its distance from the arc; b: from the arc its heading implies, bearing = half
// the turn), a metre per 50 m of distance added. The path runs on the arc from the node (at its heading) through
// that leader's centre, and so on from the leader at its own heading, turning as the string turned from the node
// to it (the heading change over the arc's length); after the last leader it goes on at that turn. With no leader
// it is the ego's current turn; leader_max_distance_m = 0 keeps it so. Why the string and not the ego's turn: at
// a bend's entry the ego still drives straight while the car it follows, or the one hidden ahead of that, is
// already in the bend (the convoy of seed 001 section 5.5.1); only fleet vehicles are followed, because their
// own poses give their headings (a radar track's heading is its velocity's, noisy at low speed). What it cannot
// tell: in a bend, a fleet vehicle in the next lane whose bearing fits a bend as well as the one in the ego's
// lane (there is no lane map); on straights (turn < 0.05 rad) one in the next lane is never followed.
//
// Points are taken to path coordinates (s along the path from the rear axle, l to its left; on the piece whose
// span holds them, nearest the path). An object is in the corridor when its box (centre, heading, length x width;
// its corners' path coordinates) overlaps |l| <= w and its centre is ahead of the ego's front bumper
// (s > ego_front_m, the rear axle to the bumper). Its gap g_ij is the path length from the front bumper to the
// box's nearest corner (0 when they overlap), and v_j its velocity along the path's tangent at its centre.
//
//   TTC_ij = g_ij / (v_i - v_j)                          (eq. 13; only while closing, v_i > v_j)
//   r_ij   = (v_i - v_j)^2 / (2 |gamma|) + (v_i - v_j) T_rs   (eq. 15; 0 while not closing)
//
// Eq. 15 as the seed prints it, (v_i - v_j) / 2 gamma^2, is not a length (m/s over m^2/s^4); the braking distance
// v^2 / (2 |gamma|) of its reference [40] is, and is what the seed's example values (gamma = -0.2 g,
// T_rs = 0.5-1.5 s) make sense with, so that is implemented.
//
// Levels: WARNING when TTC < ttc_warning_s or g_ij < r_ij (eq. 14): either criterion of the seed activates the
// warning; for an object only other vehicles see, the time threshold is see_through_ttc_warning_s when set (seed
// 001 section 5.5.1 warned at a TTC of 15 s: eq. 13 has no lead on a hidden car that has just begun to brake,
// whose closing speed is still small; docs/fleet.md "See-through lead" gives the numbers); CAUTION when TTC < ttc_caution_s (the upper end of the seed's 2-3 s threshold range); NONE
// otherwise (reported too: the TTC of the car ahead is useful while nothing is due). Closing slower than
// min_closing_speed_mps counts as not closing (the noise of two velocity estimates gives TTCs of minutes), and
// objects coming towards the ego faster than oncoming_speed_mps along its path (v_j < -oncoming_speed_mps) are
// oncoming traffic, not a forward-collision target: in the next lane they brush the corridor at every bend and
// would warn falsely; a head-on threat in the ego's own lane is not assessed here.
#pragma once

#include <string>
#include <vector>

#include "core/engine/merged_view_types.h"

namespace fleetslam {

struct CollisionWarningOptions {
  double corridor_half_width_m = 1.5;
  double deceleration_mps2 = 2.0;       // |gamma|: seed 001 section 5.1, -0.2 g ~ -2 m/s^2
  double driver_response_time_s = 1.0;  // T_rs: seed 001 section 5.1, 0.5-1.5 s
  double ttc_warning_s = 2.0;           // seed 001 section 5.1: "typically 2-3 s"
  double ttc_caution_s = 3.0;           // >= ttc_warning_s
  double min_closing_speed_mps = 0.5;   // slower: not closing
  double oncoming_speed_mps = 1.0;      // objects coming towards the ego faster than this are not assessed
  double leader_max_distance_m = 60.0;  // leaders further than this from the one behind are not followed; 0: none
  // Objects only other vehicles see warn below this TTC (seed 001 section 5.5.1 set 15 s); 0: ttc_warning_s.
  double see_through_ttc_warning_s = 0.0;

  bool IsValid(std::string* error) const;
};

// Path coordinates (s, l) of a point for the arc of curvature `kappa_1pm` from the origin along x.
Eigen::Vector2d PathCoordinates(const Eigen::Vector2d& p_ego_m, double kappa_1pm);

// The objects of `objects` ahead in the corridor, soonest first (by TTC, then gap; not closing last).
// `ego_speed_mps`: v_i, the ego's velocity along its x axis; `ego_front_m`: rear axle to front bumper.
std::vector<CollisionWarning> AssessCollisions(double ego_speed_mps, double ego_yaw_rate_radps, double ego_front_m,
                                               const std::vector<MergedObject>& objects,
                                               const CollisionWarningOptions& options);

}  // namespace fleetslam
