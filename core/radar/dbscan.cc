#include "core/radar/dbscan.h"

#include <nanoflann.hpp>

#include <cmath>
#include <deque>

namespace fleetslam {
namespace {

// nanoflann dataset adaptor over the caller's points (no copy).
struct PointsAdaptor {
  const std::vector<Eigen::Vector2d>& points;
  size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(size_t i, size_t dim) const { return points[i][static_cast<Eigen::Index>(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointsAdaptor>,
                                                   PointsAdaptor, 2, size_t>;

// Collects indices with squared distance <= radius^2 (seed 000: dist <= epsilon), excluding the query.
class NeighbourCollector {
 public:
  NeighbourCollector(double radius_sq, size_t self, std::vector<int>* out)
      : radius_sq_(radius_sq), self_(self), out_(out) {}
  void init() { out_->clear(); }
  size_t size() const { return out_->size(); }
  bool full() const { return true; }
  double worstDist() const { return radius_sq_; }
  bool addPoint(double dist_sq, size_t index) {
    if (dist_sq <= radius_sq_ && index != self_) out_->push_back(static_cast<int>(index));
    return true;
  }

 private:
  double radius_sq_;
  size_t self_;
  std::vector<int>* out_;
};

}  // namespace

bool DbscanOptions::IsValid(std::string* error) const {
  if (!(epsilon_m > 0.0) || !std::isfinite(epsilon_m)) {
    if (error) *error = "epsilon_m: must be finite and > 0";
    return false;
  }
  if (min_neighbours < 0) {
    if (error) *error = "min_neighbours: must be >= 0";
    return false;
  }
  return true;
}

DbscanResult Dbscan(const std::vector<Eigen::Vector2d>& points_m, const DbscanOptions& options) {
  DbscanResult result;
  const size_t n = points_m.size();
  result.labels.assign(n, kDbscanNoise);
  if (n == 0) return result;
  const PointsAdaptor adaptor{points_m};
  KdTree tree(2, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  // Algorithm 1 lines 1-12: neighbourhoods and the core set.
  std::vector<std::vector<int>> neighbours(n);
  std::vector<uint8_t> is_core(n, 0);
  const double radius_sq = options.epsilon_m * options.epsilon_m;
  for (size_t i = 0; i < n; ++i) {
    NeighbourCollector collector(radius_sq, i, &neighbours[i]);
    collector.init();
    tree.radiusSearchCustomCallback(points_m[i].data(), collector);
    is_core[i] = static_cast<int>(neighbours[i].size()) >= options.min_neighbours;
  }
  // Lines 13-28: grow a cluster from each unvisited core point through the neighbourhoods of core points.
  std::vector<uint8_t> visited(n, 0);
  std::deque<int> queue;
  for (size_t c = 0; c < n; ++c) {
    if (!is_core[c] || visited[c]) continue;
    const int cluster = result.num_clusters++;
    visited[c] = 1;
    result.labels[c] = cluster;
    queue.assign(1, static_cast<int>(c));
    while (!queue.empty()) {
      const int q = queue.front();
      queue.pop_front();
      if (!is_core[q]) continue;  // border point: belongs to the cluster, does not extend it
      for (int j : neighbours[q]) {
        if (visited[j]) continue;
        visited[j] = 1;
        result.labels[j] = cluster;
        queue.push_back(j);
      }
    }
  }
  return result;
}

}  // namespace fleetslam
