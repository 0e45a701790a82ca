// DBSCAN clustering of moving radar detections, seed 000 Algorithm 1.
//
// As in the seed, the epsilon-neighbourhood N(p_i) holds the *other* points within epsilon (j != i), and p_i
// is a core point when |N(p_i)| >= min_neighbours. Clusters grow breadth-first from core points; points that
// no core point reaches are noise. Neighbourhoods come from a KD-tree radius search (nanoflann, header-only,
// Debian libnanoflann-dev), so the cost is O(n log n + n k) rather than the seed's O(n^2) double loop.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace fleetslam {

struct DbscanOptions {
  // Radar detections of one car spread over its length (about 4-5 m) with gaps; 2 m joins neighbouring
  // reflections of one vehicle but not two cars in adjacent lanes (lane width about 3.5 m).
  double epsilon_m = 2.0;
  // MinPts of seed 000, counting the neighbours without the point itself: 1 makes any two detections
  // within epsilon a cluster and drops isolated single detections as noise.
  int min_neighbours = 1;

  bool IsValid(std::string* error) const;
};

inline constexpr int kDbscanNoise = -1;

struct DbscanResult {
  std::vector<int> labels;  // cluster index 0..num_clusters-1 per point, or kDbscanNoise
  int num_clusters = 0;
};

DbscanResult Dbscan(const std::vector<Eigen::Vector2d>& points_m, const DbscanOptions& options);

}  // namespace fleetslam
