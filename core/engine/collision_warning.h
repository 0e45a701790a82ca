// See-through forward collision warning (seed 001 section 5.1): for every object of a merged view ahead of the
// ego in its corridor, whoever sees it (also objects only other vehicles see), the time-based and the
// distance-based criteria of the seed.
//
// Geometry, in the ego vehicle frame at the view's stamp: the corridor is the band of half width w about the
// path the ego drives if it keeps its current turn, an arc of curvature kappa = yaw rate / speed from its rear
// axle (straight below 1 m/s or for |kappa| < 1e-4 1/m). Points are taken to path coordinates (s along the arc,
// l to its left). An object is in the corridor when its box (centre, heading, length x width; its corners'
// path coordinates) overlaps |l| <= w and its centre is ahead of the ego's front bumper (s > ego_front_m, the
// rear axle to the bumper). Its gap g_ij is the arc length from the front bumper to the box's nearest corner (0
// when they overlap), and v_j its velocity along the path's tangent at its centre.
//
//   TTC_ij = g_ij / (v_i - v_j)                          (eq. 13; only while closing, v_i > v_j)
//   r_ij   = (v_i - v_j)^2 / (2 |gamma|) + (v_i - v_j) T_rs   (eq. 15; 0 while not closing)
//
// Eq. 15 as the seed prints it, (v_i - v_j) / 2 gamma^2, is not a length (m/s over m^2/s^4); the braking distance
// v^2 / (2 |gamma|) of its reference [40] is, and is what the seed's example values (gamma = -0.2 g,
// T_rs = 0.5-1.5 s) make sense with, so that is implemented.
//
// Levels: WARNING when TTC < ttc_warning_s or g_ij < r_ij (eq. 14): either criterion of the seed activates the
// warning; CAUTION when TTC < ttc_caution_s (the upper end of the seed's 2-3 s threshold range); NONE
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

  bool IsValid(std::string* error) const;
};

// Path coordinates (s, l) of an ego-frame point for the arc of curvature `kappa_1pm` from the origin along x.
Eigen::Vector2d PathCoordinates(const Eigen::Vector2d& p_ego_m, double kappa_1pm);

// The objects of `objects` ahead in the corridor, soonest first (by TTC, then gap; not closing last).
// `ego_speed_mps`: v_i, the ego's velocity along its x axis; `ego_front_m`: rear axle to front bumper.
std::vector<CollisionWarning> AssessCollisions(double ego_speed_mps, double ego_yaw_rate_radps, double ego_front_m,
                                               const std::vector<MergedObject>& objects,
                                               const CollisionWarningOptions& options);

}  // namespace fleetslam
