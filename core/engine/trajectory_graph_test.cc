#include "core/engine/trajectory_graph.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/common/math.h"

namespace fleetslam {
namespace {

// A square room 20 m x 20 m with a few pillars, seen from T_room_vehicle: rays within 12 m.
std::vector<Ray> SeeRoom(const Rigid2d& T_room_vehicle, std::mt19937* rng) {
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<Eigen::Vector2d> points;
  for (double t = -10.0; t <= 10.0; t += 0.25) {
    points.push_back({t, -10.0});
    points.push_back({t, 10.0});
    points.push_back({-10.0, t});
    points.push_back({10.0, t});
  }
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(3.0, 4.0), Eigen::Vector2d(-4.0, -2.0), Eigen::Vector2d(5.0, -5.0)}) {
    for (double a = 0.0; a < 2 * kPi; a += 0.3) points.push_back(c + 0.5 * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  const Rigid2d T_vehicle_room = T_room_vehicle.inverse();
  std::vector<Ray> rays;
  for (const auto& p : points) {
    const Eigen::Vector2d q = T_vehicle_room * p;
    if (q.norm() > 12.0) continue;
    Ray r;
    r.origin_m = Eigen::Vector2d::Zero();
    r.hit_m = q + Eigen::Vector2d(noise(*rng), noise(*rng));
    r.range_sigma_m = 0.05;
    rays.push_back(r);
  }
  return rays;
}

// Local SLAM's output for a drive through the room: node k is seen from truth[k] and placed at local[k] in
// the local frame (local SLAM's drift is the difference), in submaps of `scans_per_submap` scans; the EKF's
// relative motion is the truth's, loosely.
std::vector<TrajectoryGraphNodeInput> MakeNodes(const std::vector<Rigid2d>& truth, const std::vector<Rigid2d>& local,
                                                std::mt19937* rng) {
  SubmapOptions submap_options;
  submap_options.scans_per_submap = 10;
  submap_options.grid.resolution_m = 0.2;
  ActiveSubmaps2d submaps(submap_options);
  std::vector<TrajectoryGraphNodeInput> out;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    TrajectoryGraphNodeInput input;
    LocalSlamNode& node = input.node;
    node.index = static_cast<int>(k);
    node.stamp_ns = int64_t{100000000} * static_cast<int64_t>(k);
    node.T_local_node = local[k];
    const auto rays_node = SeeRoom(truth[k], rng);
    std::vector<Ray> rays_local = rays_node;
    for (Ray& r : rays_local) {
      r.origin_m = node.T_local_node * r.origin_m;
      r.hit_m = node.T_local_node * r.hit_m;
    }
    for (const Ray& r : rays_node) node.scan_node.points_scan_m.push_back(r.hit_m);
    node.rays_node = std::make_shared<const std::vector<Ray>>(rays_node);
    const auto insertion = submaps.InsertScan(node.T_local_node, rays_local, {});
    for (const auto& s : insertion.inserted_into) {
      LocalSlamNode::Insertion i;
      i.submap_index = s->index();
      i.T_submap_node = s->T_local_submap().inverse() * node.T_local_node;
      i.covariance = Eigen::Vector3d(1e-4, 1e-4, 1e-6).asDiagonal().toDenseMatrix();
      node.insertions.push_back(i);
    }
    if (insertion.started) node.started.push_back(insertion.started);
    node.finished = insertion.finished;
    if (k > 0) {
      RelativeMotionEstimate odometry;
      odometry.T_0_1 = truth[k - 1].inverse() * truth[k];
      odometry.covariance = Eigen::Vector3d(0.05, 0.05, 0.01).asDiagonal();
      input.odometry = odometry;
    }
    out.push_back(std::move(input));
  }
  return out;
}

// Laps of a circle of radius 6 m, 60 nodes each.
std::vector<Rigid2d> CircleLaps(int nodes) {
  std::vector<Rigid2d> truth;
  for (int k = 0; k < nodes; ++k) {
    const double a = 2 * kPi * k / 60.0;
    truth.push_back(Rigid2d({6.0 * std::cos(a), 6.0 * std::sin(a)}, a + kPi / 2));
  }
  return truth;
}

// Drift: 0.1 deg per node about the start, so 12 deg and about 1.3 m after two laps.
std::vector<Rigid2d> Drifted(const std::vector<Rigid2d>& truth) {
  std::vector<Rigid2d> local;
  for (std::size_t k = 0; k < truth.size(); ++k) local.push_back(Rigid2d({0.0, 0.0}, 0.1 * kPi / 180.0 * static_cast<double>(k)) * truth[k]);
  return local;
}

TrajectoryGraphOptions RoomOptions() {
  TrajectoryGraphOptions options;
  options.optimize_every_n_nodes = 10;
  options.loop_closure_every_n_nodes = 2;
  options.loop_search_radius_m = 12.0;
  options.matcher.search.linear_search_window_m = 3.0;
  options.matcher.search.angular_search_window_rad = 0.3;
  return options;
}

// The truth drives a circle of radius 6 m twice; local SLAM alone is replaced by a drifting "local" frame
// (each node's local pose is the truth with a heading drift that grows with time), as local SLAM drifts
// without loop closure. The graph's loop closures against the first lap's submaps must remove the drift.
TEST(TrajectoryGraphTest, LoopClosuresRemoveTheDriftOfASecondLap) {
  std::mt19937 rng(7);
  auto graph = TrajectoryGraph::Create(RoomOptions());
  ASSERT_TRUE(graph.ok()) << graph.status().ToString();
  const int n = 120;  // two laps of 60 nodes
  const std::vector<Rigid2d> truth = CircleLaps(n);
  const std::vector<Rigid2d> local = Drifted(truth);
  std::vector<TrajectoryGraphNodeInput> inputs = MakeNodes(truth, local, &rng);
  for (int k = 0; k < n; ++k) {
    (*graph)->AddNode(std::move(inputs[static_cast<std::size_t>(k)]));
    if (k == 0) {
      ASSERT_TRUE((*graph)->Start(Rigid2d::Identity()).ok());
    }
    ASSERT_TRUE((*graph)->OptimizeIfDue().ok());
  }
  ASSERT_TRUE((*graph)->OptimizeFull().ok());
  const TrajectoryGraphCounters& c = (*graph)->counters();
  EXPECT_GT(c.loop_closures_added, 5u);
  EXPECT_EQ(c.nodes, static_cast<uint64_t>(n));
  const TrajectoryGraphSnapshot snapshot = (*graph)->Snapshot();
  ASSERT_EQ(snapshot.T_world_node.size(), static_cast<std::size_t>(n));
  // The frame is fixed by the first submap (at the first node): compare the last node with the truth in
  // the first node's frame, before and after.
  const Rigid2d T0 = truth[0];
  auto error = [&](const Rigid2d& estimate_in_first, std::size_t k) {
    return (estimate_in_first.translation() - (T0.inverse() * truth[k]).translation()).norm();
  };
  const std::size_t last = static_cast<std::size_t>(n - 1);
  const double before = error(local[0].inverse() * local[last], last);
  const double after = error(snapshot.T_world_node[0].inverse() * snapshot.T_world_node[last], last);
  EXPECT_GT(before, 1.0);
  EXPECT_LT(after, 0.25) << "before " << before << ", searches " << c.loop_searches << ", matched " << c.loop_candidates_matched;
  // The g2o export holds every node and submap, and the loop closures as edges.
  const PoseGraphData data = (*graph)->ToPoseGraphData();
  EXPECT_EQ(data.poses_2d.size(), static_cast<std::size_t>(n) + c.submaps);
}

// The EKF's relative-motion covariance is a difference of products and can come out slightly indefinite;
// the factor must still enter the graph (a dropped factor once left seven nodes floating on rural-bends).
// Localisation (SessionMode::kLocalization): the finished submaps of a drift-free mapping lap, at their
// world poses, are the map. A second drive, drifting and started 1.2 m and 4 deg off (as a GNSS alignment
// error would place it), must be placed by its matches to the map: the error is absolute, per node. Without
// the map the same drive keeps its offset.
TEST(TrajectoryGraphTest, PriorSubmapsPlaceALocalizingTrajectoryInTheMap) {
  std::mt19937 rng(11);
  std::vector<WorldSubmap> map;
  const std::vector<Rigid2d> mapping = CircleLaps(60);
  for (const auto& input : MakeNodes(mapping, mapping, &rng)) {
    for (const auto& f : input.node.finished) map.push_back({f, f->T_local_submap()});
  }
  ASSERT_GE(map.size(), 4u);
  const int n = 90;  // a lap and a half
  const std::vector<Rigid2d> truth = CircleLaps(n);
  const std::vector<Rigid2d> local = Drifted(truth);
  const Rigid2d T_world_local_guess({1.2, -0.8}, 4.0 * kPi / 180.0);
  auto localize = [&](bool with_map, TrajectoryGraphCounters* counters, PoseGraphData* data) {
    TrajectoryGraphOptions options = RoomOptions();
    options.loop_closure = false;  // only the map corrects
    auto graph = TrajectoryGraph::Create(options);
    EXPECT_TRUE(graph.ok());
    if (with_map) (*graph)->AddPriorSubmaps(map);
    std::mt19937 drive_rng(13);
    std::vector<TrajectoryGraphNodeInput> inputs = MakeNodes(truth, local, &drive_rng);
    for (int k = 0; k < n; ++k) {
      (*graph)->AddNode(std::move(inputs[static_cast<std::size_t>(k)]));
      if (k == 0) {
        EXPECT_TRUE((*graph)->Start(T_world_local_guess).ok());
      }
      EXPECT_TRUE((*graph)->OptimizeIfDue().ok());
    }
    EXPECT_TRUE((*graph)->OptimizeFull().ok());
    const TrajectoryGraphSnapshot snapshot = (*graph)->Snapshot();
    EXPECT_EQ(snapshot.T_world_node.size(), static_cast<std::size_t>(n));
    double worst_m = 0.0;
    for (std::size_t k = 0; k < snapshot.T_world_node.size(); ++k) {
      worst_m = std::max(worst_m, (snapshot.T_world_node[k].translation() - truth[k].translation()).norm());
    }
    *counters = (*graph)->counters();
    *data = (*graph)->ToPoseGraphData();
    return worst_m;
  };
  TrajectoryGraphCounters with, without;
  PoseGraphData with_data, without_data;
  const double worst_without_m = localize(false, &without, &without_data);
  const double worst_with_m = localize(true, &with, &with_data);
  EXPECT_GT(worst_without_m, 1.0);
  EXPECT_LT(worst_with_m, 0.2) << "map searches " << with.map_searches << ", matched " << with.loop_candidates_matched
                               << ", added " << with.map_matches_added;
  EXPECT_GT(with.map_matches_added, 5u);
  EXPECT_GT(with.map_searches, 0u);
  EXPECT_EQ(with.loop_searches, 0u);
  EXPECT_EQ(without.map_searches, 0u);
  // The map's submaps enter the graph held constant.
  std::size_t fixed_map_submaps = 0;
  for (PoseGraphNodeId id : with_data.fixed_ids) fixed_map_submaps += id >= TrajectoryGraph::kPriorSubmapIdOffset ? 1 : 0;
  EXPECT_GT(fixed_map_submaps, 0u);
  for (const auto& [id, pose] : with_data.poses_2d) {
    if (id < TrajectoryGraph::kPriorSubmapIdOffset) continue;
    const Rigid2d& placed = map[static_cast<std::size_t>(id - TrajectoryGraph::kPriorSubmapIdOffset)].T_world_submap;
    EXPECT_LT((pose.translation() - placed.translation()).norm(), 1e-12) << "a map submap moved";
  }
}

// Fleet closures: another vehicle's finished submaps of the same room (a drift-free lap), given to the graph only
// after half the drive (as after a merge), place the drifting trajectory: the nodes before the peers arrived are
// searched too. When the other vehicle's solution moves its submaps, the trajectory follows them.
TEST(TrajectoryGraphTest, PeerSubmapsPullTheTrajectoryAndMoveWithTheirOwner) {
  std::mt19937 rng(11);
  std::vector<VehicleSubmap> peers;
  const std::vector<Rigid2d> lap = CircleLaps(60);
  for (const auto& input : MakeNodes(lap, lap, &rng)) {
    for (const auto& f : input.node.finished) peers.push_back({"b", f, f->T_local_submap()});
  }
  ASSERT_GE(peers.size(), 4u);
  const int n = 90;
  const std::vector<Rigid2d> truth = CircleLaps(n);
  TrajectoryGraphOptions options = RoomOptions();
  options.loop_closure = false;  // only the peers correct
  auto graph = TrajectoryGraph::Create(options);
  ASSERT_TRUE(graph.ok());
  std::mt19937 drive_rng(13);
  std::vector<TrajectoryGraphNodeInput> inputs = MakeNodes(truth, Drifted(truth), &drive_rng);
  for (int k = 0; k < n; ++k) {
    (*graph)->AddNode(std::move(inputs[static_cast<std::size_t>(k)]));
    if (k == 0) {
      ASSERT_TRUE((*graph)->Start(Rigid2d({1.2, -0.8}, 4.0 * kPi / 180.0)).ok());
    }
    if (k == n / 2) (*graph)->UpdatePeerSubmaps(peers);
    ASSERT_TRUE((*graph)->OptimizeIfDue().ok());
  }
  ASSERT_TRUE((*graph)->OptimizeFull().ok());
  const auto worst_error_m = [&](const Rigid2d& T_truth_offset) {
    const TrajectoryGraphSnapshot snapshot = (*graph)->Snapshot();
    double worst_m = 0.0;
    for (std::size_t k = 0; k < snapshot.T_world_node.size(); ++k) {
      worst_m = std::max(worst_m, (snapshot.T_world_node[k].translation() - (T_truth_offset * truth[k]).translation()).norm());
    }
    return worst_m;
  };
  const TrajectoryGraphCounters c = (*graph)->counters();
  EXPECT_LT(worst_error_m(Rigid2d()), 0.2) << "fleet searches " << c.fleet_searches << ", matched "
                                           << c.loop_candidates_matched << ", added " << c.fleet_closures_added;
  EXPECT_EQ(c.peer_submaps, peers.size());
  EXPECT_GT(c.fleet_closures_added, 5u);
  EXPECT_EQ(c.map_searches, 0u);
  EXPECT_EQ(c.map_matches_added, 0u);
  bool history_closed = false;  // a node from before the peers arrived has a closure to them
  for (const LoopClosureRecord& r : (*graph)->loop_closures()) {
    EXPECT_EQ(r.peer_vehicle_id, "b");
    EXPECT_EQ(r.submap_index, -1);
    history_closed = history_closed || r.node_index < n / 2 - options.optimize_every_n_nodes;
  }
  EXPECT_TRUE(history_closed);
  // The other vehicle re-solved: its submaps are 0.5 m east and 2 deg turned. The same submaps at their new
  // poses carry the trajectory with them (no new search: the closures are in the graph).
  const Rigid2d T_moved({0.5, 0.0}, 2.0 * kPi / 180.0);
  for (VehicleSubmap& p : peers) p.T_world_submap = T_moved * p.T_world_submap;
  (*graph)->UpdatePeerSubmaps(peers);
  EXPECT_EQ((*graph)->counters().peer_submaps, peers.size());
  ASSERT_TRUE((*graph)->OptimizeFull().ok());
  EXPECT_LT(worst_error_m(T_moved), 0.2);
  EXPECT_GT(worst_error_m(Rigid2d()), 0.3);
}

TEST(TrajectoryGraphTest, AnIndefiniteOdometryCovarianceStillGivesTheFactor) {
  auto graph = TrajectoryGraph::Create(TrajectoryGraphOptions{});
  ASSERT_TRUE(graph.ok());
  for (int k = 0; k < 3; ++k) {
    TrajectoryGraphNodeInput input;
    input.node.index = k;
    input.node.stamp_ns = k;
    input.node.T_local_node = Rigid2d({0.5 * k, 0.0}, 0.0);  // local SLAM's guess: 0.5 m steps
    input.node.rays_node = std::make_shared<const std::vector<Ray>>();
    if (k > 0) {
      RelativeMotionEstimate odometry;
      odometry.T_0_1 = Rigid2d({1.0, 0.0}, 0.0);  // the EKF: 1 m steps
      Eigen::Matrix3d c;
      c << 1e-4, 2e-4, 0.0, 2e-4, 1e-4, 0.0, 0.0, 0.0, 1e-6;  // eigenvalues 3e-4, -1e-4, 1e-6
      odometry.covariance = c;
      input.odometry = odometry;
    }
    (*graph)->AddNode(std::move(input));
  }
  ASSERT_TRUE((*graph)->Start(Rigid2d::Identity()).ok());
  ASSERT_TRUE((*graph)->OptimizeFull().ok());
  EXPECT_EQ((*graph)->counters().nodes_rejected, 0u);
  EXPECT_EQ((*graph)->counters().odometry_fallbacks, 0u);
  const auto snapshot = (*graph)->Snapshot();
  ASSERT_EQ(snapshot.T_world_node.size(), 3u);
  EXPECT_NEAR((snapshot.T_world_node[2].translation() - snapshot.T_world_node[0].translation()).norm(), 2.0, 1e-3);
}

// The search window grows with the path since the last closure. The first lap cannot close loops with
// itself (its submaps are all "recent"), and local SLAM's heading drifts by 0.4 deg per node, so the second
// lap comes back 24 deg and 2.5 m off (a rotation about the circle's centre), more than the fixed 0.3 rad
// window covers. Grown by 0.01 rad and 0.05 m per metre of the lap's 38 m, the window finds the closures and
// they pull the second lap back; the fixed window finds none.
TEST(TrajectoryGraphTest, TheSearchWindowGrowsWithTheDriftSinceTheLastClosure) {
  const int n = 120;
  const std::vector<Rigid2d> truth = CircleLaps(n);
  std::vector<Rigid2d> local;  // heading drift about the start, growing by 0.4 deg per node
  for (int k = 0; k < n; ++k) {
    local.push_back(Rigid2d({0.0, 0.0}, 0.4 * kPi / 180.0 * k) * truth[static_cast<std::size_t>(k)]);
  }
  auto run = [&](double growth_m_per_m, double growth_rad_per_m, TrajectoryGraphDiagnostics* diagnostics) {
    std::mt19937 rng(5);
    TrajectoryGraphOptions options = RoomOptions();
    options.loop_exclude_recent_submaps = 11;  // a lap is about 12 submaps
    options.loop_window_growth_m_per_m = growth_m_per_m;
    options.loop_window_growth_rad_per_m = growth_rad_per_m;
    options.max_loop_window_m = 6.0;
    options.max_loop_window_rad = 0.8;
    auto graph = TrajectoryGraph::Create(options);
    EXPECT_TRUE(graph.ok());
    std::vector<TrajectoryGraphNodeInput> inputs = MakeNodes(truth, local, &rng);
    for (int k = 0; k < n; ++k) {
      (*graph)->AddNode(std::move(inputs[static_cast<std::size_t>(k)]));
      if (k == 0) {
        EXPECT_TRUE((*graph)->Start(Rigid2d::Identity()).ok());
      }
      EXPECT_TRUE((*graph)->OptimizeIfDue().ok());
    }
    EXPECT_TRUE((*graph)->OptimizeFull().ok());
    *diagnostics = (*graph)->Diagnostics();
    const TrajectoryGraphSnapshot snapshot = (*graph)->Snapshot();
    const std::size_t last = static_cast<std::size_t>(n - 1);
    const Rigid2d estimate = snapshot.T_world_node[0].inverse() * snapshot.T_world_node[last];
    return (estimate.translation() - (truth[0].inverse() * truth[last]).translation()).norm();
  };
  TrajectoryGraphDiagnostics fixed, grown;
  const double fixed_error = run(0.0, 0.0, &fixed);
  const double grown_error = run(0.05, 0.01, &grown);
  EXPECT_GT(fixed_error, 3.0);
  // Some drift stays: the 0.4 deg between consecutive scans is inside the submaps, held by their tight
  // scan-match factors.
  EXPECT_LT(grown_error, 0.1 * fixed_error) << fixed.closures.size() << " closures with the fixed window";
  ASSERT_FALSE(grown.closures.empty());
  double widest_m = 0.0;
  for (const auto& c : grown.closures) widest_m = std::max(widest_m, c.window_m);
  EXPECT_GT(widest_m, 4.0);  // 3 m + 0.05 x (at least 20 m since the last closure)
  for (const auto& c : fixed.closures) EXPECT_DOUBLE_EQ(c.window_m, 3.0);
  // The diagnostics hold every node with its path length, and the closures' corrections.
  ASSERT_EQ(grown.nodes.size(), static_cast<std::size_t>(n));
  // The local poses' path: the drifted nodes lie on the same circle, 6.4 deg apart.
  EXPECT_NEAR(grown.nodes.back().path_m, 119 * 2.0 * 6.0 * std::sin(3.2 * kPi / 180.0), 1e-6);
}

TEST(TrajectoryGraphTest, BuffersNodesUntilStartedAndRejectsBadOptions) {
  auto graph = TrajectoryGraph::Create(TrajectoryGraphOptions{});
  ASSERT_TRUE(graph.ok());
  TrajectoryGraphNodeInput input;
  input.node.T_local_node = Rigid2d({1.0, 2.0}, 0.3);
  input.node.rays_node = std::make_shared<const std::vector<Ray>>();
  (*graph)->AddNode(input);
  EXPECT_FALSE((*graph)->Snapshot().started);
  ASSERT_TRUE((*graph)->Start(Rigid2d({100.0, 0.0}, 0.0)).ok());
  ASSERT_TRUE((*graph)->OptimizeFull().ok());
  const auto snapshot = (*graph)->Snapshot();
  ASSERT_EQ(snapshot.T_world_node.size(), 1u);
  EXPECT_NEAR(snapshot.T_world_node[0].translation().x(), 101.0, 1e-9);
  TrajectoryGraphOptions bad;
  bad.optimize_every_n_nodes = 0;
  const auto b = TrajectoryGraph::Create(bad);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.status().message().find("optimize_every_n_nodes"), std::string::npos);
}

}  // namespace
}  // namespace fleetslam
