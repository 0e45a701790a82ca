// Test helper: small synthetic pose graphs with known ground truth. Not part of the library.
#pragma once

#include <cmath>
#include <random>

#include "core/optimization/pose_graph_data.h"

namespace fleetslam {
namespace testing {

// A robot driving `laps` times around a square of side 4 m, one node per metre (16 per lap), with odometry
// edges (i, i+1) and a loop closure from every node of a later lap to the same corner of the first lap.
// Measurements are exact unless noise sigmas are given (seeded).
inline PoseGraphData SquareLoops2d(int laps, double sigma_xy_m = 0.0, double sigma_yaw_rad = 0.0, unsigned seed = 1) {
  PoseGraphData g;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const int per_lap = 16;
  Rigid2d T;
  for (int k = 0; k < laps * per_lap; ++k) {
    g.poses_2d[k] = T;
    const bool corner = (k % 4) == 3;
    T = T * Rigid2d({1.0, 0.0}, corner ? kPi / 2 : 0.0);
  }
  const Eigen::Matrix3d information = Eigen::Vector3d(100.0, 100.0, 1000.0).asDiagonal();
  auto add_edge = [&](int i, int j) {
    const Rigid2d exact = g.poses_2d.at(i).inverse() * g.poses_2d.at(j);
    const Rigid2d noisy(exact.translation() + sigma_xy_m * Eigen::Vector2d(n(rng), n(rng)),
                        exact.yaw_rad() + sigma_yaw_rad * n(rng));
    g.edges_2d.push_back({i, j, noisy, information});
  };
  for (int k = 0; k + 1 < laps * per_lap; ++k) add_edge(k, k + 1);
  for (int k = per_lap; k < laps * per_lap; ++k) add_edge(k % per_lap, k);
  return g;
}

// A helix of 3D poses (turning and climbing) with odometry and loop closures one turn apart.
inline PoseGraphData Helix3d(int nodes) {
  PoseGraphData g;
  g.dimension = 3;
  const int per_turn = 12;
  for (int k = 0; k < nodes; ++k) {
    const double a = 2.0 * kPi * k / per_turn;
    const Eigen::Quaterniond q(Eigen::AngleAxisd(a + kPi / 2, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
    g.poses_3d[k] = Pose3d{{5.0 * std::cos(a), 5.0 * std::sin(a), 0.3 * k}, q};
  }
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Identity();
  information.diagonal() << 100, 100, 100, 4000, 4000, 4000;
  auto add_edge = [&](int i, int j) {
    g.edges_3d.push_back({i, j, g.poses_3d.at(i).inverse() * g.poses_3d.at(j), information});
  };
  for (int k = 0; k + 1 < nodes; ++k) add_edge(k, k + 1);
  for (int k = per_turn; k < nodes; ++k) add_edge(k - per_turn, k);
  return g;
}

}  // namespace testing
}  // namespace fleetslam
