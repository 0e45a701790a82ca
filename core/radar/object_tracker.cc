#include "core/radar/object_tracker.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <tuple>

#include "core/common/time.h"

namespace fleetslam {

ObjectMeasurement MakeObjectMeasurement(const std::vector<Eigen::Vector2d>& points_vehicle_m,
                                        std::vector<Eigen::Vector2d> directions_vehicle,
                                        std::vector<double> radial_speeds_mps, double radial_speed_stddev_mps) {
  ObjectMeasurement m;
  m.directions_vehicle = std::move(directions_vehicle);
  m.radial_speeds_mps = std::move(radial_speeds_mps);
  m.radial_speed_stddev_mps = radial_speed_stddev_mps;
  if (points_vehicle_m.empty()) return m;
  for (const Eigen::Vector2d& p : points_vehicle_m) m.centroid_vehicle_m += p;
  m.centroid_vehicle_m /= static_cast<double>(points_vehicle_m.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : points_vehicle_m) {
    scatter += (p - m.centroid_vehicle_m) * (p - m.centroid_vehicle_m).transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
  const Eigen::Vector2d axis = eig.eigenvectors().col(1);  // largest eigenvalue
  m.heading_vehicle_rad = std::atan2(axis.y(), axis.x());
  const Eigen::Vector2d across(-axis.y(), axis.x());
  double lo_a = 0, hi_a = 0, lo_c = 0, hi_c = 0;
  for (const Eigen::Vector2d& p : points_vehicle_m) {
    const double a = (p - m.centroid_vehicle_m).dot(axis), c = (p - m.centroid_vehicle_m).dot(across);
    lo_a = std::min(lo_a, a); hi_a = std::max(hi_a, a); lo_c = std::min(lo_c, c); hi_c = std::max(hi_c, c);
  }
  m.extent_m = Eigen::Vector2d(hi_a - lo_a, hi_c - lo_c);
  return m;
}

bool ObjectTrackerOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* msg) { if (error) *error = msg; return false; };
  if (!(initial_velocity_stddev_mps > 0.0)) return fail("initial_velocity_stddev_mps: must be > 0");
  if (!(acceleration_stddev_mps2 > 0.0)) return fail("acceleration_stddev_mps2: must be > 0");
  if (!(position_stddev_m > 0.0)) return fail("position_stddev_m: must be > 0");
  if (!(gate_chi2 > 0.0)) return fail("gate_chi2: must be > 0");
  if (!(max_coast_s > 0.0)) return fail("max_coast_s: must be > 0");
  return true;
}

void ObjectTracker::Predict(int64_t stamp_ns, Track* t) const {
  const double dt = NanosToSeconds(stamp_ns - t->stamp_ns);
  if (dt <= 0.0) return;
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = F(1, 3) = dt;
  const double q = options_.acceleration_stddev_mps2 * options_.acceleration_stddev_mps2;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();  // discrete white-noise acceleration, per axis
  for (int k = 0; k < 2; ++k) {
    Q(k, k) = q * dt * dt * dt / 3.0;
    Q(k, k + 2) = Q(k + 2, k) = q * dt * dt / 2.0;
    Q(k + 2, k + 2) = q * dt;
  }
  t->x = F * t->x;
  t->P = F * t->P * F.transpose() + Q;
  t->stamp_ns = stamp_ns;
}

void ObjectTracker::Correct(const Rigid2d& T_odom_vehicle, const ObjectMeasurement& m, Track* t) const {
  const double r_pos = options_.position_stddev_m * options_.position_stddev_m;
  // Centroid: z = p.
  const Eigen::Vector2d z = T_odom_vehicle * m.centroid_vehicle_m;
  const Eigen::Matrix2d S = t->P.topLeftCorner<2, 2>() + r_pos * Eigen::Matrix2d::Identity();
  const Eigen::Matrix<double, 4, 2> K = t->P.leftCols<2>() * S.inverse();
  t->x += K * (z - t->x.head<2>());
  t->P -= K * t->P.topRows<2>();
  // Doppler of each member: z = u . v (scalar), u rotated into the odometry frame.
  const Eigen::Matrix2d R = T_odom_vehicle.rotation();
  const double r_dop = m.radial_speed_stddev_mps * m.radial_speed_stddev_mps;
  for (size_t j = 0; j < m.directions_vehicle.size(); ++j) {
    Eigen::Vector4d h = Eigen::Vector4d::Zero();
    h.tail<2>() = R * m.directions_vehicle[j];
    const Eigen::Vector4d Ph = t->P * h;
    const double s = h.dot(Ph) + r_dop;
    const Eigen::Vector4d k = Ph / s;
    t->x += k * (m.radial_speeds_mps[j] - h.dot(t->x));
    t->P -= k * Ph.transpose();
  }
  t->P = 0.5 * (t->P + t->P.transpose());
  ++t->num_updates;
}

bool ObjectTracker::InsideMovingTrack(const Eigen::Vector2d& p, double min_speed_mps, double margin_along_m,
                                      double margin_across_m) const {
  for (const Track& t : tracks_) {
    const Eigen::Vector2d v = t.x.tail<2>();
    const double speed = v.norm();
    if (t.num_updates < 2 || speed < min_speed_mps) continue;
    const Eigen::Vector2d along = v / speed, rel = p - t.x.head<2>();
    const double a = rel.dot(along), c = along.x() * rel.y() - along.y() * rel.x();
    if (std::abs(a) <= 0.5 * t.max_extent_m.x() + margin_along_m && std::abs(c) <= 0.5 * t.max_extent_m.y() + margin_across_m) return true;
  }
  return false;
}

std::vector<DynamicObject> ObjectTracker::Update(int64_t stamp_ns, const Rigid2d& T_odom_vehicle,
                                                 const std::vector<ObjectMeasurement>& measurements) {
  for (Track& t : tracks_) Predict(stamp_ns, &t);
  // Candidate pairs inside the gate, closest first.
  const double r_pos = options_.position_stddev_m * options_.position_stddev_m;
  std::vector<std::tuple<double, size_t, size_t>> pairs;
  for (size_t i = 0; i < tracks_.size(); ++i) {
    const Eigen::Matrix2d S_inv =
        (tracks_[i].P.topLeftCorner<2, 2>() + r_pos * Eigen::Matrix2d::Identity()).inverse();
    for (size_t j = 0; j < measurements.size(); ++j) {
      const Eigen::Vector2d nu = T_odom_vehicle * measurements[j].centroid_vehicle_m - tracks_[i].x.head<2>();
      const double d2 = nu.dot(S_inv * nu);
      if (d2 <= options_.gate_chi2) pairs.emplace_back(d2, i, j);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> track_of(measurements.size(), -1);
  std::vector<uint8_t> track_taken(tracks_.size(), 0);
  for (const auto& [d2, i, j] : pairs) {
    if (track_taken[i] || track_of[j] >= 0) continue;
    track_taken[i] = 1;
    track_of[j] = static_cast<int>(i);
  }
  for (size_t j = 0; j < measurements.size(); ++j) {
    if (track_of[j] < 0) {
      Track t;
      t.id = next_id_++;
      t.stamp_ns = stamp_ns;
      t.last_seen_ns = stamp_ns;
      t.x.head<2>() = T_odom_vehicle * measurements[j].centroid_vehicle_m;
      const double v0 = options_.initial_velocity_stddev_mps * options_.initial_velocity_stddev_mps;
      t.P = Eigen::Vector4d(r_pos, r_pos, v0, v0).asDiagonal();
      track_of[j] = static_cast<int>(tracks_.size());
      tracks_.push_back(t);
      track_taken.push_back(1);
    }
    Correct(T_odom_vehicle, measurements[j], &tracks_[track_of[j]]);
    tracks_[track_of[j]].last_seen_ns = stamp_ns;
    tracks_[track_of[j]].max_extent_m = tracks_[track_of[j]].max_extent_m.cwiseMax(measurements[j].extent_m);
  }
  // Objects seen now, in the vehicle frame.
  const Rigid2d T_vehicle_odom = T_odom_vehicle.inverse();
  const Eigen::Matrix2d R_vehicle_odom = T_vehicle_odom.rotation();
  std::vector<DynamicObject> objects(measurements.size());
  for (size_t j = 0; j < measurements.size(); ++j) {
    const Track& t = tracks_[track_of[j]];
    DynamicObject& o = objects[j];
    o.id = t.id;
    o.position_vehicle_m = T_vehicle_odom * t.x.head<2>();
    o.velocity_vehicle_mps = R_vehicle_odom * t.x.tail<2>();
    o.velocity_covariance = R_vehicle_odom * t.P.bottomRightCorner<2, 2>() * R_vehicle_odom.transpose();
    Eigen::Matrix4d R4 = Eigen::Matrix4d::Zero();
    R4.topLeftCorner<2, 2>() = R4.bottomRightCorner<2, 2>() = R_vehicle_odom;
    o.covariance = R4 * t.P * R4.transpose();
    o.extent_m = measurements[j].extent_m;
    o.heading_vehicle_rad = o.velocity_vehicle_mps.norm() > 1.0
                                ? std::atan2(o.velocity_vehicle_mps.y(), o.velocity_vehicle_mps.x())
                                : measurements[j].heading_vehicle_rad;
    o.num_detections = static_cast<int>(measurements[j].directions_vehicle.size());
    o.num_updates = t.num_updates;
  }
  // Tracks unseen for too long end.
  const int64_t max_coast_ns = SecondsToNanos(options_.max_coast_s);
  std::vector<Track> alive;
  alive.reserve(tracks_.size());
  for (size_t i = 0; i < tracks_.size(); ++i) {
    if (stamp_ns - tracks_[i].last_seen_ns <= max_coast_ns) alive.push_back(tracks_[i]);
  }
  tracks_ = std::move(alive);
  return objects;
}

}  // namespace fleetslam
