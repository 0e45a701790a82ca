#include "tools/sim/radar_model.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include "core/common/math.h"

namespace fleetslam::sim {
namespace {

// Tall, solid things hide what is behind them; curbs, guardrails and fences are low or open, so a radar
// mounted at about 0.5 m sees both them and what lies beyond.
bool Occludes(ObjectKind kind) {
  return kind == ObjectKind::kBuilding || kind == ObjectKind::kParkedVehicle || kind == ObjectKind::kBarrier;
}
// Poles this thick (bridge piers) also hide what is behind them.
constexpr double kOccludingPoleRadiusM = 0.4;

// What is left of the detection probability for a weak reflector: the returned power scales with RCS (radar
// equation), normalised to 1 for a 5 dBsm target (a light post, a car's corner) and stronger.
double RcsFactor(double rcs_dbsm) { return std::min(1.0, std::pow(10.0, (rcs_dbsm - 5.0) / 10.0)); }

struct SegmentHit {
  double t = 0.0;
  double incidence_cos = 1.0;
};

std::optional<SegmentHit> Intersect(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const Eigen::Vector2d& a,
                                    const Eigen::Vector2d& b, double max_range_m) {
  const Eigen::Vector2d e = b - a;
  const double denom = d.x() * e.y() - d.y() * e.x();
  if (std::abs(denom) < 1e-12) return std::nullopt;
  const Eigen::Vector2d ao = a - o;
  const double t = (ao.x() * e.y() - ao.y() * e.x()) / denom;
  const double u = (ao.x() * d.y() - ao.y() * d.x()) / denom;
  if (t <= 0.0 || t > max_range_m || u < 0.0 || u > 1.0) return std::nullopt;
  return SegmentHit{t, std::abs(Eigen::Vector2d(-e.y(), e.x()).normalized().dot(d))};
}

std::optional<double> IntersectCircle(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const Eigen::Vector2d& c,
                                      double radius) {
  const Eigen::Vector2d oc = o - c;
  const double b = oc.dot(d);
  const double disc = b * b - (oc.squaredNorm() - radius * radius);
  if (disc < 0.0) return std::nullopt;
  const double t = -b - std::sqrt(disc);
  if (t <= 0.0) return std::nullopt;
  return t;
}

enum class Kind { kReal, kGhost, kClutter, kInterference };

class ScanBuilder {
 public:
  ScanBuilder(const RadarMount& mount, const Rigid2d& T_world_sensor, const Eigen::Vector2d& v_sensor,
              const RadarView& view, Random* random)
      : mount_(mount), T_(T_world_sensor), o_(T_world_sensor.translation()), v_sensor_(v_sensor), view_(view),
        random_(*random), half_fov_(0.5 * mount.azimuth_fov_rad),
        is_ars_(mount.model == RadarModel::kContinentalArs408) {}

  RadarScan Build() {
    CastBeams();
    AddPointTargets();
    AddVegetation();
    AddClutterAndInterference();
    RadarScan scan;
    scan.sensor_id = mount_.sensor_id;
    KeepStrongest(&scan);
    return scan;
  }

 private:
  struct Scored {
    double snr_db;
    RadarDetection detection;
  };

  // Range to the first thing on the ray that hides what is behind it (max range if none).
  double OccluderRange(const Eigen::Vector2d& d, double max_range_m, const Pole* skip) const {
    double best = max_range_m;
    for (const Wall& w : view_.world->walls) {
      if (!Occludes(w.kind)) continue;
      if (const auto h = Intersect(o_, d, w.a_m, w.b_m, best)) best = h->t;
    }
    for (const MovingBox& m : view_.movers) {
      for (int i = 0; i < 4; ++i) {
        if (const auto h = Intersect(o_, d, m.corners_m[i], m.corners_m[(i + 1) % 4], best)) best = h->t;
      }
    }
    for (const Pole& p : view_.world->poles) {
      if (&p == skip || p.radius_m < kOccludingPoleRadiusM) continue;
      if (const auto t = IntersectCircle(o_, d, p.center_m, p.radius_m); t && *t < best) best = *t;
    }
    return best;
  }

  double RangeFactor(double range_m) const { return std::max(0.0, 1.0 - range_m / mount_.max_range_m); }

  // Beams across the field of view against extended surfaces: every low structure before the first solid
  // surface, and that surface, may return a detection.
  void CastBeams() {
    const double beam_step_rad = (is_ars_ ? 0.25 : 1.0) * kPi / 180.0;
    struct BeamHit {
      double t, incidence_cos, rcs;
      Eigen::Vector2d velocity;
      bool moving;
    };
    std::vector<BeamHit> hits;
    for (double az = -half_fov_; az <= half_fov_; az += beam_step_rad) {
      const Eigen::Vector2d d = T_.rotation() * Eigen::Vector2d(std::cos(az), std::sin(az));
      hits.clear();
      std::optional<BeamHit> solid;
      const double max_range = mount_.max_range_m;
      for (const Wall& w : view_.world->walls) {
        const auto h = Intersect(o_, d, w.a_m, w.b_m, solid ? solid->t : max_range);
        if (!h) continue;
        const BeamHit hit{h->t, h->incidence_cos, w.rcs_dbsm, Eigen::Vector2d::Zero(), false};
        if (Occludes(w.kind)) solid = hit;
        else hits.push_back(hit);
      }
      for (const MovingBox& m : view_.movers) {
        for (int i = 0; i < 4; ++i) {
          const auto h = Intersect(o_, d, m.corners_m[i], m.corners_m[(i + 1) % 4], solid ? solid->t : max_range);
          if (h) solid = BeamHit{h->t, h->incidence_cos, m.rcs_dbsm, m.velocity_mps, m.velocity_mps.norm() > 0.05};
        }
      }
      double stop_t = solid ? solid->t : max_range;
      for (const Pole& p : view_.world->poles) {
        if (p.radius_m < kOccludingPoleRadiusM) continue;
        const auto t = IntersectCircle(o_, d, p.center_m, p.radius_m);
        if (t && *t < stop_t) {
          stop_t = *t;  // a pier: it answers as a point target (AddPointTargets), and hides what is behind
          solid.reset();
        }
      }
      if (solid) hits.push_back(*solid);
      for (const BeamHit& h : hits) {
        if (h.t > stop_t || h.t < mount_.min_range_m) continue;
        // Detection probability falls with range and grazing incidence (flat walls return sparsely) and RCS.
        const double pd = (h.moving ? 0.6 : 0.35) * RangeFactor(h.t) * std::sqrt(h.incidence_cos) * RcsFactor(h.rcs);
        if (random_.Uniform() > pd) continue;
        // Range rate of a target moving with v_t seen from a sensor moving with v_s: -(v_s - v_t) . u.
        AddWithGhost(h.t, az, h.rcs, -(v_sensor_ - h.velocity).dot(d), h.moving);
      }
    }
  }

  // Poles: a radar resolves a point target at its bearing whatever the beam spacing, if nothing hides it.
  void AddPointTargets() {
    const Rigid2d T_sensor_world = T_.inverse();
    for (const Pole& p : view_.world->poles) {
      const Eigen::Vector2d to = p.center_m - o_;
      const double dist = to.norm();
      const double range = dist - p.radius_m;
      if (range < mount_.min_range_m || range > mount_.max_range_m) continue;
      const Eigen::Vector2d in_sensor = T_sensor_world * p.center_m;
      const double az = std::atan2(in_sensor.y(), in_sensor.x());
      if (std::abs(az) > half_fov_) continue;
      const Eigen::Vector2d u = to / dist;
      // Walls right at the pole (a guardrail's rail in front of its posts) do not hide it.
      if (OccluderRange(u, range, &p) < range - 0.3) continue;
      const double pd = 0.7 * RangeFactor(range) * RcsFactor(p.rcs_dbsm);
      if (random_.Uniform() > pd) continue;
      AddWithGhost(range, az, p.rcs_dbsm, -v_sensor_.dot(u), false);
    }
  }

  // Bushes and tree crowns: a few weak returns from random points inside, flickering from scan to scan.
  void AddVegetation() {
    const Rigid2d T_sensor_world = T_.inverse();
    for (const Vegetation& v : view_.world->vegetation) {
      const double dist = (v.center_m - o_).norm();
      if (dist - v.radius_m > mount_.max_range_m) continue;
      const int n = random_.Poisson(v.detections_per_scan * RangeFactor(std::max(0.0, dist - v.radius_m)));
      for (int i = 0; i < n; ++i) {
        const double r = v.radius_m * std::sqrt(random_.Uniform()), phi = 2.0 * kPi * random_.Uniform();
        const Eigen::Vector2d p = v.center_m + r * Eigen::Vector2d(std::cos(phi), std::sin(phi));
        const Eigen::Vector2d to = p - o_;
        const double range = to.norm();
        const Eigen::Vector2d in_sensor = T_sensor_world * p;
        const double az = std::atan2(in_sensor.y(), in_sensor.x());
        if (range < mount_.min_range_m || range > mount_.max_range_m || std::abs(az) > half_fov_) continue;
        if (OccluderRange(to / range, range, nullptr) < range - 0.05) continue;
        Add(range, az, v.rcs_dbsm, -v_sensor_.dot(to / range), Kind::kReal, false);
      }
    }
  }

  void AddClutterAndInterference() {
    // Clutter: a few false detections anywhere in the field of view, with unrelated range rates.
    const int clutter = static_cast<int>(std::floor(random_.Uniform() * 3.0));
    for (int i = 0; i < clutter; ++i) {
      const double range = mount_.min_range_m + random_.Uniform() * (mount_.max_range_m - mount_.min_range_m);
      // One draw per statement, here and below: the order of a call's arguments is unspecified, so draws made
      // inside one call would give gcc and clang different worlds from the same seed (the order is gcc's).
      const double range_rate = random_.Normal(8.0);
      const double rcs = -5.0 + random_.Normal(5.0);
      const double az = (2.0 * random_.Uniform() - 1.0) * half_fov_;
      Add(range, az, rcs, range_rate, Kind::kClutter, false);
    }
    // Interference from another radar: now and then a burst of detections with implausible range rates.
    if (random_.Uniform() < 0.01) {
      const int burst = 5 + static_cast<int>(random_.Uniform() * 10.0);
      for (int i = 0; i < burst; ++i) {
        const double range = mount_.min_range_m + random_.Uniform() * (mount_.max_range_m - mount_.min_range_m);
        const double sign = random_.Uniform() < 0.5 ? -1.0 : 1.0;
        const double range_rate = sign * (40.0 + 40.0 * random_.Uniform());
        const double az = (2.0 * random_.Uniform() - 1.0) * half_fov_;
        Add(range, az, 0.0, range_rate, Kind::kInterference, false);
      }
    }
  }

  void AddWithGhost(double range_m, double az, double rcs, double range_rate, bool moving) {
    Add(range_m, az, rcs, range_rate, Kind::kReal, moving);
    // Double bounce (target -> own vehicle -> target): a ghost at twice the range and range rate.
    if (rcs >= 10.0 && 2.0 * range_m < mount_.max_range_m && random_.Uniform() < 0.03) {
      Add(2.0 * range_m, az, rcs - 10.0, 2.0 * range_rate, Kind::kGhost, moving);
    }
  }

  void Add(double range_m, double az, double rcs, double range_rate, Kind kind, bool moving) {
    RadarDetection d;
    d.range_m = std::clamp(range_m + random_.Normal(mount_.range_rms_m), mount_.min_range_m, mount_.max_range_m);
    d.azimuth_rad = std::clamp(az + random_.Normal(mount_.azimuth_rms_rad), -half_fov_, half_fov_);
    d.range_rate_mps = std::clamp(range_rate + random_.Normal(mount_.range_rate_rms_mps), -199.0, 199.0);
    d.rcs_dbsm = std::clamp(rcs + random_.Normal(2.0), -99.0, 99.0);
    if (is_ars_) d.ars408 = Ars408States(kind, moving);
    detections_.push_back({d.rcs_dbsm - 40.0 * std::log10(std::max(1.0, d.range_m)), d});
  }

  // ClusterAmbigState: 1 ambiguous, 3 unambiguous, 4 stationary candidate; ClusterInvalidState: 0 valid,
  // 1 low RCS, 4 valid with low RCS, 6 high mirror probability, 14 high multi-target probability.
  Ars408Cluster Ars408States(Kind kind, bool moving) {
    Ars408Cluster a;
    switch (kind) {
      case Kind::kReal:
        a.ambig_state = moving ? 3u : (random_.Uniform() < 0.9 ? 4u : 3u);
        a.invalid_state = random_.Uniform() < 0.93 ? 0u : (random_.Uniform() < 0.5 ? 4u : 14u);
        break;
      case Kind::kGhost:
        a.ambig_state = 3u;
        a.invalid_state = random_.Uniform() < 0.5 ? 6u : 0u;
        break;
      case Kind::kClutter:
      case Kind::kInterference:
        a.ambig_state = random_.Uniform() < 0.7 ? 1u : 3u;
        a.invalid_state = random_.Uniform() < 0.7 ? 1u : 0u;
        break;
    }
    a.dyn_prop = moving ? 0u : 1u;
    a.is_quality_valid = 1;
    a.x_rms_m = mount_.range_rms_m;
    a.y_rms_m = mount_.range_rms_m;
    return a;
  }

  // The sensor's processing keeps at most its limit per cycle; the weakest returns go first.
  void KeepStrongest(RadarScan* scan) {
    const std::size_t limit = MaxDetectionsPerCycle(mount_.model);
    std::vector<std::size_t> order(detections_.size());
    std::iota(order.begin(), order.end(), 0);
    if (order.size() > limit) {
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t a, std::size_t b) { return detections_[a].snr_db > detections_[b].snr_db; });
      order.resize(limit);
      std::sort(order.begin(), order.end());
    }
    scan->detections.reserve(order.size());
    for (std::size_t i : order) scan->detections.push_back(detections_[i].detection);
  }

  const RadarMount& mount_;
  const Rigid2d T_;
  const Eigen::Vector2d o_;
  const Eigen::Vector2d v_sensor_;
  const RadarView& view_;
  Random& random_;
  const double half_fov_;
  const bool is_ars_;
  std::vector<Scored> detections_;
};

}  // namespace

std::size_t MaxDetectionsPerCycle(RadarModel model) { return model == RadarModel::kContinentalArs408 ? 250 : 64; }

RadarScan SimulateRadarScan(const RadarMount& mount, const Rigid2d& T_world_sensor,
                            const Eigen::Vector2d& v_sensor_world_mps, const RadarView& view, Random* random) {
  return ScanBuilder(mount, T_world_sensor, v_sensor_world_mps, view, random).Build();
}

}  // namespace fleetslam::sim
