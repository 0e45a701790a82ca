#include "core/radar/dbscan.h"

#include <gtest/gtest.h>

#include <deque>
#include <random>

namespace fleetslam {
namespace {

// Seed 000 Algorithm 1 literally: O(n^2) neighbourhoods, then breadth-first growth in index order.
DbscanResult Reference(const std::vector<Eigen::Vector2d>& p, const DbscanOptions& o) {
  const size_t n = p.size();
  std::vector<std::vector<int>> nb(n);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      if (i != j && (p[i] - p[j]).norm() <= o.epsilon_m) nb[i].push_back(static_cast<int>(j));
    }
  }
  DbscanResult r;
  r.labels.assign(n, kDbscanNoise);
  std::vector<bool> visited(n, false);
  for (size_t c = 0; c < n; ++c) {
    if (static_cast<int>(nb[c].size()) < o.min_neighbours || visited[c]) continue;
    const int k = r.num_clusters++;
    std::deque<int> q{static_cast<int>(c)};
    visited[c] = true;
    r.labels[c] = k;
    while (!q.empty()) {
      const int x = q.front();
      q.pop_front();
      if (static_cast<int>(nb[x].size()) < o.min_neighbours) continue;
      for (int j : nb[x]) {
        if (!visited[j]) { visited[j] = true; r.labels[j] = k; q.push_back(j); }
      }
    }
  }
  return r;
}

TEST(DbscanTest, TwoBlobsAndNoise) {
  std::vector<Eigen::Vector2d> pts = {{0, 0}, {1, 0}, {0.5, 0.8}, {20, 20}, {21, 20.5}, {50, -50}};
  const DbscanResult r = Dbscan(pts, DbscanOptions{});
  EXPECT_EQ(r.num_clusters, 2);
  EXPECT_EQ(r.labels[0], r.labels[1]);
  EXPECT_EQ(r.labels[1], r.labels[2]);
  EXPECT_EQ(r.labels[3], r.labels[4]);
  EXPECT_NE(r.labels[0], r.labels[3]);
  EXPECT_EQ(r.labels[5], kDbscanNoise);
}

TEST(DbscanTest, MinNeighboursCountsOthersOnlyAsInTheSeed) {
  const std::vector<Eigen::Vector2d> pair = {{0, 0}, {1.5, 0}};
  DbscanOptions o;
  o.min_neighbours = 1;
  EXPECT_EQ(Dbscan(pair, o).num_clusters, 1);
  o.min_neighbours = 2;
  EXPECT_EQ(Dbscan(pair, o).num_clusters, 0);
  // A chain links through core points only: the end points are border points of one cluster.
  const std::vector<Eigen::Vector2d> chain = {{0, 0}, {1.8, 0}, {3.6, 0}, {5.4, 0}};
  const DbscanResult r = Dbscan(chain, o);
  EXPECT_EQ(r.num_clusters, 1);
  for (int label : r.labels) EXPECT_EQ(label, 0);
  EXPECT_EQ(Dbscan({}, o).num_clusters, 0);
}

TEST(DbscanTest, MatchesTheQuadraticAlgorithmOfTheSeed) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-40.0, 40.0);
  for (int min_nb : {1, 2, 3}) {
    std::vector<Eigen::Vector2d> pts(500);
    for (auto& p : pts) p = Eigen::Vector2d(u(rng), u(rng));
    DbscanOptions o;
    o.min_neighbours = min_nb;
    const DbscanResult fast = Dbscan(pts, o), slow = Reference(pts, o);
    EXPECT_EQ(fast.num_clusters, slow.num_clusters);
    EXPECT_EQ(fast.labels, slow.labels) << "min_neighbours " << min_nb;
  }
}

TEST(DbscanTest, OptionsValidation) {
  DbscanOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.epsilon_m = 0.0;
  EXPECT_FALSE(o.IsValid(&error));
}

}  // namespace
}  // namespace fleetslam
