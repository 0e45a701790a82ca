#include "core/engine/trajectory_graph.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "core/common/math.h"
#include "core/optimization/information_matrix.h"
#include "core/optimization/pose_graph_2d.h"

namespace fleetslam {
namespace {

PoseGraphNodeId SubmapId(int index) { return TrajectoryGraph::kSubmapIdOffset + index; }
bool IsPriorSubmap(PoseGraphNodeId id) { return id >= TrajectoryGraph::kPriorSubmapIdOffset; }

Eigen::Matrix3d DiagonalInformation(double sigma_m, double sigma_rad) {
  return Eigen::Vector3d(1.0 / (sigma_m * sigma_m), 1.0 / (sigma_m * sigma_m), 1.0 / (sigma_rad * sigma_rad))
      .asDiagonal();
}

// The covariance made positive semi-definite (the EKF's relative-motion covariance is a difference of
// products and can come out slightly indefinite), then the added sigmas' variances added to its diagonal.
Eigen::Matrix3d WithAddedVariance(const Eigen::Matrix3d& raw, double added_sigma_m, double added_sigma_rad) {
  Eigen::Matrix3d covariance = 0.5 * (raw + raw.transpose());
  if (!covariance.allFinite()) covariance.setZero();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  covariance = eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0.0).asDiagonal() * eigen.eigenvectors().transpose();
  covariance(0, 0) += added_sigma_m * added_sigma_m;
  covariance(1, 1) += added_sigma_m * added_sigma_m;
  covariance(2, 2) += added_sigma_rad * added_sigma_rad;
  return covariance;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

bool TrajectoryGraphOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& e) {
    *error = e;
    return false;
  };
  if (optimize_every_n_nodes < 1) return fail("optimize_every_n_nodes: must be >= 1");
  if (!(map_rebuild_interval_s >= 0.0) || !std::isfinite(map_rebuild_interval_s)) {
    return fail("map_rebuild_interval_s: must be >= 0");
  }
  if (!(map_rebuild_max_busy_fraction > 0.0 && map_rebuild_max_busy_fraction <= 1.0)) {
    return fail("map_rebuild_max_busy_fraction: must be in (0, 1]");
  }
  std::string e;
  if (!solver.IsValid(&e)) return fail("solver." + e);
  for (const auto& [name, v] : {std::pair<const char*, double>{"odometry_added_sigma_m", odometry_added_sigma_m},
                                {"odometry_added_sigma_rad", odometry_added_sigma_rad},
                                {"fallback_odometry_sigma_m", fallback_odometry_sigma_m},
                                {"fallback_odometry_sigma_rad", fallback_odometry_sigma_rad},
                                {"scan_match_added_sigma_m", scan_match_added_sigma_m},
                                {"scan_match_added_sigma_rad", scan_match_added_sigma_rad},
                                {"map_match_added_sigma_m", map_match_added_sigma_m},
                                {"map_match_added_sigma_rad", map_match_added_sigma_rad},
                                {"unmatched_insertion_sigma_m", unmatched_insertion_sigma_m},
                                {"unmatched_insertion_sigma_rad", unmatched_insertion_sigma_rad},
                                {"loop_search_radius_m", loop_search_radius_m},
                                {"loop_refinement_smoothing_sigma_m", loop_refinement_smoothing_sigma_m}}) {
    if (!(v > 0.0) || !std::isfinite(v)) return fail(std::string(name) + ": must be > 0");
  }
  if (loop_closure_every_n_nodes < 1) return fail("loop_closure_every_n_nodes: must be >= 1");
  if (max_loop_candidates_per_node < 1) return fail("max_loop_candidates_per_node: must be >= 1");
  if (loop_exclude_recent_submaps < 1) return fail("loop_exclude_recent_submaps: must be >= 1 (a node's own submaps)");
  if (max_cached_matchers < 1) return fail("max_cached_matchers: must be >= 1");
  for (const auto& [name, v] : {std::pair<const char*, double>{"loop_window_growth_m_per_m", loop_window_growth_m_per_m},
                                {"loop_window_growth_rad_per_m", loop_window_growth_rad_per_m},
                                {"max_loop_window_m", max_loop_window_m},
                                {"loop_closure_dcs_sigma", loop_closure_dcs_sigma}}) {
    if (!(v >= 0.0) || !std::isfinite(v)) return fail(std::string(name) + ": must be >= 0");
  }
  if (!(max_loop_window_rad >= 0.0 && max_loop_window_rad <= kPi)) return fail("max_loop_window_rad: must be in [0, pi]");
  if (!matcher.IsValid(&e)) return fail("loop_closure." + e);
  if (!consistency.IsValid(&e)) return fail("loop_closure_consistency." + e);
  return true;
}

TrajectoryGraph::~TrajectoryGraph() = default;

StatusOr<std::unique_ptr<TrajectoryGraph>> TrajectoryGraph::Create(const TrajectoryGraphOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgument("pose_graph." + error);
  auto graph = PoseGraph2d::Create(options.solver);
  FLEETSLAM_RETURN_IF_ERROR(graph.status());
  return std::unique_ptr<TrajectoryGraph>(new TrajectoryGraph(options, std::move(*graph)));
}

TrajectoryGraph::TrajectoryGraph(const TrajectoryGraphOptions& options, std::unique_ptr<PoseGraph2d> graph)
    : options_(options), graph_(std::move(graph)) {}

void TrajectoryGraph::AddNode(TrajectoryGraphNodeInput input) {
  for (const auto& s : input.node.started) submaps_[s->index()].submap = s;
  for (const auto& s : input.node.finished) RecordFinished(s);
  counters_.submaps = submaps_.size();
  ++counters_.nodes;
  // The graph needs the scan points, not the rays; the map keeps those only until a finished submap holds them.
  input.node.rays_node.reset();
  const double step_m = nodes_.empty() ? 0.0
                                      : (input.node.T_local_node.translation() - nodes_.back().node.T_local_node.translation()).norm();
  path_m_.push_back((path_m_.empty() ? 0.0 : path_m_.back()) + step_m);
  nodes_.push_back(std::move(input));
  if (started_ && !AddToGraph(nodes_.back()).ok()) ++counters_.nodes_rejected;
}

void TrajectoryGraph::RecordFinished(const std::shared_ptr<const Submap2d>& submap) {
  SubmapEntry& entry = submaps_[submap->index()];
  entry.submap = submap;
  if (const auto b = submap->grid().KnownBounds()) {
    entry.min_submap_m = submap->grid().CellCenter(b->min);
    entry.max_submap_m = submap->grid().CellCenter(b->max);
    entry.center_submap_m = 0.5 * (entry.min_submap_m + entry.max_submap_m);
  }
}

void TrajectoryGraph::AddFinishedSubmaps(const std::vector<std::shared_ptr<const Submap2d>>& submaps) {
  for (const auto& s : submaps) RecordFinished(s);
  counters_.submaps = submaps_.size();
}

void TrajectoryGraph::AddPriorSubmaps(const std::vector<WorldSubmap>& submaps) {
  for (const WorldSubmap& w : submaps) {
    PriorSubmap prior;
    prior.world = w;
    if (const auto b = w.submap->grid().KnownBounds()) {
      prior.min_submap_m = w.submap->grid().CellCenter(b->min);
      prior.max_submap_m = w.submap->grid().CellCenter(b->max);
      prior.center_submap_m = 0.5 * (prior.min_submap_m + prior.max_submap_m);
    }
    prior_submaps_.push_back(std::move(prior));
  }
}

void TrajectoryGraph::UpdatePeerSubmaps(const std::vector<VehicleSubmap>& peers) {
  for (const VehicleSubmap& peer : peers) {
    const auto key = std::make_pair(peer.vehicle_id, peer.submap->index());
    const auto known = peer_positions_.find(key);
    if (known == peer_positions_.end()) {
      peer_positions_.emplace(key, prior_submaps_.size());
      AddPriorSubmaps({{peer.submap, peer.T_world_submap}});
      prior_submaps_.back().peer_vehicle_id = peer.vehicle_id;
      continue;
    }
    PriorSubmap& prior = prior_submaps_[known->second];
    prior.world.T_world_submap = peer.T_world_submap;
    const PoseGraphNodeId id = kPriorSubmapIdOffset + static_cast<PoseGraphNodeId>(known->second);
    if (prior.in_graph && !graph_->SetNodePose(id, peer.T_world_submap).ok()) ++counters_.nodes_rejected;
  }
  counters_.peer_submaps = peer_positions_.size();
}

bool TrajectoryGraph::IsPeerSubmap(PoseGraphNodeId id) const {
  return IsPriorSubmap(id) && !prior_submaps_.at(static_cast<std::size_t>(id - kPriorSubmapIdOffset)).peer_vehicle_id.empty();
}

Status TrajectoryGraph::Start(const Rigid2d& T_world_local) {
  if (started_) return Status::Ok();
  started_ = true;
  T_world_local_ = T_world_local;
  for (const auto& input : nodes_) {
    if (!AddToGraph(input).ok()) ++counters_.nodes_rejected;
  }
  return Status::Ok();
}

Status TrajectoryGraph::AddToGraph(const TrajectoryGraphNodeInput& input) {
  const LocalSlamNode& node = input.node;
  // The graph's current idea of the local frame: new poses enter where the newest solution puts them.
  for (const auto& s : node.started) {
    FLEETSLAM_RETURN_IF_ERROR(
        graph_->AddNode(SubmapId(s->index()), T_world_local_ * s->T_local_submap(), PoseGraphNodeKind::kSubmapOrigin));
  }
  FLEETSLAM_RETURN_IF_ERROR(graph_->AddNode(node.index, T_world_local_ * node.T_local_node));
  ++nodes_in_graph_;  // from here on a refused factor leaves the node in the graph (and is counted)
  if (node.index > 0) {
    const Rigid2d T_local_previous = nodes_[static_cast<std::size_t>(node.index - 1)].node.T_local_node;
    const auto information =
        input.odometry ? InformationFromCovariance<3>(WithAddedVariance(input.odometry->covariance, options_.odometry_added_sigma_m,
                                                              options_.odometry_added_sigma_rad),
                                                      "EKF relative motion")
                       : StatusOr<Eigen::Matrix3d>(NotFound("no EKF relative motion"));
    if (information.ok()) {
      FLEETSLAM_RETURN_IF_ERROR(graph_->AddRelativePose(RelativePoseKind::kOdometry, node.index - 1, node.index,
                                                        input.odometry->T_0_1, *information));
    } else {
      ++counters_.odometry_fallbacks;
      FLEETSLAM_RETURN_IF_ERROR(graph_->AddRelativePose(
          RelativePoseKind::kOdometry, node.index - 1, node.index, T_local_previous.inverse() * node.T_local_node,
          DiagonalInformation(options_.fallback_odometry_sigma_m, options_.fallback_odometry_sigma_rad)));
    }
  }
  for (const auto& insertion : node.insertions) {
    Eigen::Matrix3d information =
        DiagonalInformation(options_.unmatched_insertion_sigma_m, options_.unmatched_insertion_sigma_rad);
    if (insertion.covariance) {
      auto from_match = InformationFromCovariance<3>(
          WithAddedVariance(*insertion.covariance, options_.scan_match_added_sigma_m, options_.scan_match_added_sigma_rad),
          "scan match");
      if (from_match.ok()) information = *from_match;
    }
    FLEETSLAM_RETURN_IF_ERROR(graph_->AddRelativePose(RelativePoseKind::kScanMatch, SubmapId(insertion.submap_index),
                                                      node.index, insertion.T_submap_node, information));
  }
  if (options_.gnss_priors) {
    for (const auto& fix : input.gnss) {
      const double w = 1.0 / (fix.stddev_m * fix.stddev_m);
      FLEETSLAM_RETURN_IF_ERROR(graph_->AddPositionPrior(node.index, fix.p_world_antenna_m,
                                                         Eigen::Matrix2d::Identity() * w, fix.p_node_antenna_m,
                                                         options_.gnss_loss));
      ++counters_.gnss_priors;
    }
  }
  return Status::Ok();
}

Rigid2d TrajectoryGraph::WorldPoseOfNode(int index) const {
  const auto it = solution_.find(index);
  if (it != solution_.end()) return it->second;
  return T_world_local_ * nodes_[static_cast<std::size_t>(index)].node.T_local_node;
}

const Submap2d& TrajectoryGraph::SubmapOf(PoseGraphNodeId id) const {
  if (IsPriorSubmap(id)) return *prior_submaps_.at(static_cast<std::size_t>(id - kPriorSubmapIdOffset)).world.submap;
  return *submaps_.at(static_cast<int>(id - kSubmapIdOffset)).submap;
}

Rigid2d TrajectoryGraph::WorldPoseOfSubmap(PoseGraphNodeId id) const {
  if (IsPriorSubmap(id)) return prior_submaps_.at(static_cast<std::size_t>(id - kPriorSubmapIdOffset)).world.T_world_submap;
  const auto it = solution_.find(id);
  if (it != solution_.end()) return it->second;
  return T_world_local_ * submaps_.at(static_cast<int>(id - kSubmapIdOffset)).submap->T_local_submap();
}

const LoopClosureMatcher* TrajectoryGraph::MatcherFor(PoseGraphNodeId submap_id) {
  for (auto it = matchers_.begin(); it != matchers_.end(); ++it) {
    if (it->first == submap_id) {
      matchers_.splice(matchers_.begin(), matchers_, it);
      return matchers_.front().second.get();
    }
  }
  const Submap2d& submap = SubmapOf(submap_id);
  ScanMatchGridOptions search_options;
  auto search_grid = ScanMatchGrid::FromProbabilityGrid(submap.grid(), std::nullopt, search_options);
  ScanMatchGridOptions refinement_options;
  refinement_options.smoothing_sigma_m = options_.loop_refinement_smoothing_sigma_m;
  auto refinement_grid = ScanMatchGrid::FromProbabilityGrid(submap.grid(), std::nullopt, refinement_options);
  if (!search_grid.ok() || !refinement_grid.ok()) return nullptr;
  auto matcher = LoopClosureMatcher::Create(*search_grid, std::move(*refinement_grid), options_.matcher);
  if (!matcher.ok()) return nullptr;
  ++counters_.matchers_built;
  matchers_.emplace_front(submap_id, std::move(*matcher));
  if (static_cast<int>(matchers_.size()) > options_.max_cached_matchers) matchers_.pop_back();
  return matchers_.front().second.get();
}

LoopClosureMatcher::Window TrajectoryGraph::SearchWindow(int node_index) const {
  const double d = std::max(0.0, path_m_.at(static_cast<std::size_t>(node_index)) - last_closure_path_m_);
  const auto& base = options_.matcher.search;
  LoopClosureMatcher::Window w;
  w.linear_m = std::max(base.linear_search_window_m,
                        std::min(options_.max_loop_window_m, base.linear_search_window_m + options_.loop_window_growth_m_per_m * d));
  w.angular_rad = std::max(base.angular_search_window_rad,
                           std::min(options_.max_loop_window_rad,
                                    base.angular_search_window_rad + options_.loop_window_growth_rad_per_m * d));
  return w;
}

std::vector<PoseGraphNodeId> TrajectoryGraph::SearchCandidates(const LocalSlamNode& node, const Rigid2d& T_world_node,
                                                              double extra_radius_m, bool own_and_map,
                                                              bool peers) const {
  // The nearest within the radius, at most max_loop_candidates_per_node own submaps and as many of the map's.
  const auto nearest = [&](std::vector<std::pair<double, PoseGraphNodeId>> in_radius) {
    std::sort(in_radius.begin(), in_radius.end());
    if (in_radius.size() > static_cast<std::size_t>(options_.max_loop_candidates_per_node)) {
      in_radius.resize(static_cast<std::size_t>(options_.max_loop_candidates_per_node));
    }
    return in_radius;
  };
  // From the node to the submap's known area (its bounding box; 0 inside it): a submap along a long corridor
  // can have its centre far from a node it covers.
  const auto distance_m = [&](const Rigid2d& T_world_submap, const SubmapEntry& entry) {
    const Eigen::Vector2d p = T_world_submap.inverse() * T_world_node.translation();
    return (p - p.cwiseMax(entry.min_submap_m).cwiseMin(entry.max_submap_m)).norm();
  };
  std::vector<std::pair<double, PoseGraphNodeId>> own;
  if (options_.loop_closure && own_and_map) {
    int own_submap = 0;
    for (const auto& i : node.insertions) own_submap = std::max(own_submap, i.submap_index);
    for (const auto& [index, entry] : submaps_) {
      if (!entry.submap->finished() || index > own_submap - options_.loop_exclude_recent_submaps) continue;
      const Rigid2d T_world_submap = WorldPoseOfSubmap(SubmapId(index));
      const double d = distance_m(T_world_submap, entry);
      if (d > options_.loop_search_radius_m + extra_radius_m) continue;
      // Ranked by the distance to the known area, then (for the submaps the node lies in) to their centre.
      const double to_center_m = (T_world_submap * entry.center_submap_m - T_world_node.translation()).norm();
      own.emplace_back(d + 1e-6 * to_center_m, SubmapId(index));
    }
  }
  // The map's submaps whose known area holds the node (a map submap can span a long stretch of road, so its
  // centre can be far from where it is useful), nearest centre first.
  std::vector<std::pair<double, PoseGraphNodeId>> prior;
  for (std::size_t k = 0; k < prior_submaps_.size(); ++k) {
    const PriorSubmap& p = prior_submaps_[k];
    if (!(p.peer_vehicle_id.empty() ? own_and_map : peers)) continue;
    const Eigen::Vector2d node_submap_m = p.world.T_world_submap.inverse() * T_world_node.translation();
    if ((node_submap_m.array() < p.min_submap_m.array()).any() || (node_submap_m.array() > p.max_submap_m.array()).any()) {
      continue;
    }
    prior.emplace_back((node_submap_m - p.center_submap_m).norm(), kPriorSubmapIdOffset + static_cast<PoseGraphNodeId>(k));
  }
  std::vector<PoseGraphNodeId> out;
  for (const auto& list : {nearest(std::move(own)), nearest(std::move(prior))}) {
    for (const auto& [d, id] : list) out.push_back(id);
  }
  return out;
}

Status TrajectoryGraph::SearchLoopClosures() {
  if (!options_.loop_closure && prior_submaps_.empty()) {
    nodes_searched_ = nodes_in_graph_;
    return Status::Ok();
  }
  const auto start = std::chrono::steady_clock::now();
  std::map<PoseGraphNodeId, bool> touched;  // submaps with new candidates
  // Each node is searched once against its own and a localisation map's submaps, and once against the peers'
  // known when it is searched; the first peers (after a merge) are searched from the whole history.
  const bool have_peers = !peer_positions_.empty();
  for (std::size_t k = have_peers ? std::min(nodes_searched_, nodes_peer_searched_) : nodes_searched_;
       k < nodes_in_graph_; ++k) {
    const LocalSlamNode& node = nodes_[k].node;
    const bool own_and_map = k >= nodes_searched_;
    const bool peers = have_peers && k >= nodes_peer_searched_;
    if (node.index % options_.loop_closure_every_n_nodes != 0 || node.scan_node.points_scan_m.size() < 3) continue;
    const Rigid2d T_world_node = WorldPoseOfNode(node.index);
    const LoopClosureMatcher::Window window = SearchWindow(node.index);
    const double extra_radius_m = window.linear_m - options_.matcher.search.linear_search_window_m;
    for (const PoseGraphNodeId id : SearchCandidates(node, T_world_node, extra_radius_m, own_and_map, peers)) {
      const LoopClosureMatcher* matcher = MatcherFor(id);
      if (!matcher) continue;
      ++(IsPeerSubmap(id) ? counters_.fleet_searches : IsPriorSubmap(id) ? counters_.map_searches : counters_.loop_searches);
      // The map's (and the peers') submaps are placed by the map, not by this trajectory's drift: the fixed window.
      const auto match = IsPriorSubmap(id)
                             ? matcher->Match(node.scan_node, WorldPoseOfSubmap(id).inverse() * T_world_node)
                             : matcher->Match(node.scan_node, WorldPoseOfSubmap(id).inverse() * T_world_node, window);
      if (!match.ok() || !match->has_value()) continue;
      ++counters_.loop_candidates_matched;
      pending_closures_[id].push_back({node.index, **match, T_world_node, window.linear_m});
      touched[id] = true;
    }
  }
  nodes_searched_ = nodes_in_graph_;
  if (have_peers) nodes_peer_searched_ = nodes_in_graph_;
  for (const auto& [id, unused] : touched) {
    std::vector<PendingClosure>& pending = pending_closures_[id];
    std::vector<LoopClosureHypothesis> hypotheses;
    for (const auto& p : pending) hypotheses.push_back({p.T_world_node_at_search, p.closure.T_grid_scan});
    const auto keep = ConsistentLoopClosures(hypotheses, options_.consistency);
    FLEETSLAM_RETURN_IF_ERROR(keep.status());
    if (keep->empty()) continue;
    if (IsPriorSubmap(id)) {
      PriorSubmap& prior = prior_submaps_.at(static_cast<std::size_t>(id - kPriorSubmapIdOffset));
      if (!prior.in_graph) {
        FLEETSLAM_RETURN_IF_ERROR(graph_->AddNode(id, prior.world.T_world_submap, PoseGraphNodeKind::kSubmapOrigin));
        FLEETSLAM_RETURN_IF_ERROR(graph_->SetNodeConstant(id, true));
        prior.in_graph = true;
      }
    }
    counters_.loop_closures_inconsistent += pending.size() - keep->size();
    for (std::size_t k : *keep) {
      const PendingClosure& p = pending[k];
      auto information = InformationFromCovariance<3>(
          IsPriorSubmap(id)
              ? WithAddedVariance(p.closure.covariance, options_.map_match_added_sigma_m, options_.map_match_added_sigma_rad)
              : WithAddedVariance(p.closure.covariance, options_.scan_match_added_sigma_m, options_.scan_match_added_sigma_rad),
          "loop closure");
      if (!information.ok()) continue;
      FLEETSLAM_RETURN_IF_ERROR(graph_->AddRelativePose(RelativePoseKind::kLoopClosure, id, p.node_index,
                                                        p.closure.T_grid_scan, *information, p.closure.loss));
      ++(IsPeerSubmap(id)    ? counters_.fleet_closures_added
         : IsPriorSubmap(id) ? counters_.map_matches_added
                             : counters_.loop_closures_added);
      // How far the closure moves its node from the estimate it was searched at.
      const Rigid2d correction = p.T_world_node_at_search.inverse() * (WorldPoseOfSubmap(id) * p.closure.T_grid_scan);
      LoopClosureRecord record;
      record.node_index = p.node_index;
      record.submap_index = IsPriorSubmap(id) ? -1 : static_cast<int>(id - kSubmapIdOffset);
      if (IsPeerSubmap(id)) record.peer_vehicle_id = prior_submaps_.at(static_cast<std::size_t>(id - kPriorSubmapIdOffset)).peer_vehicle_id;
      record.T_submap_node = p.closure.T_grid_scan;
      record.search_score = p.closure.search_score;
      record.correction_m = correction.translation().norm();
      record.correction_rad = std::abs(correction.yaw_rad());
      record.window_m = p.window_m;
      counters_.max_closure_correction_m = std::max(counters_.max_closure_correction_m, record.correction_m);
      counters_.max_closure_correction_rad = std::max(counters_.max_closure_correction_rad, record.correction_rad);
      closures_.push_back(record);
      if (!IsPriorSubmap(id)) {
        last_closure_path_m_ = std::max(last_closure_path_m_, path_m_.at(static_cast<std::size_t>(p.node_index)));
      }
    }
    // Later closures to this submap are checked against each other afresh.
    pending.clear();
  }
  counters_.last_loop_search_wall_s = Seconds(start);
  counters_.loop_search_durations.Observe(counters_.last_loop_search_wall_s);
  return Status::Ok();
}

Status TrajectoryGraph::Solve(bool full) {
  if (nodes_in_graph_ == 0) return Status::Ok();
  const auto start = std::chrono::steady_clock::now();
  auto report = full ? graph_->OptimizeFull() : graph_->OptimizeIncremental();
  FLEETSLAM_RETURN_IF_ERROR(report.status());
  if (options_.loop_closure_dcs_sigma > 0.0 && !closures_.empty()) {
    // From the convex solution, the closures that disagree with the rest of the graph lose their pull.
    FLEETSLAM_RETURN_IF_ERROR(graph_->OverrideLoss(
        RelativePoseKind::kLoopClosure, RobustLossOptions::DynamicCovarianceScaling(options_.loop_closure_dcs_sigma)));
    report = full ? graph_->OptimizeFull() : graph_->OptimizeIncremental();
    FLEETSLAM_RETURN_IF_ERROR(report.status());
  }
  // The closures' weights at this solution (in the order they were added, which is closures_' order).
  const auto residuals = graph_->Residuals(RelativePoseKind::kLoopClosure);
  counters_.loop_closures_downweighted = 0;
  for (std::size_t k = 0; k < residuals.size() && k < closures_.size(); ++k) {
    closures_[k].weight = residuals[k].weight;
    if (residuals[k].weight < 0.5) ++counters_.loop_closures_downweighted;
  }
  if (options_.loop_closure_dcs_sigma > 0.0) {
    FLEETSLAM_RETURN_IF_ERROR(graph_->OverrideLoss(RelativePoseKind::kLoopClosure, std::nullopt));
  }
  solution_ = graph_->Poses();
  const int newest = static_cast<int>(nodes_in_graph_) - 1;
  T_world_local_ = solution_.at(newest) * nodes_[static_cast<std::size_t>(newest)].node.T_local_node.inverse();
  nodes_at_last_solve_ = nodes_in_graph_;
  ++counters_.optimizations;
  counters_.last_optimization_wall_s = Seconds(start);
  counters_.optimization_durations.Observe(counters_.last_optimization_wall_s);
  return Status::Ok();
}

bool TrajectoryGraph::SolveDue() const {
  return started_ && nodes_in_graph_ >= nodes_at_last_solve_ + static_cast<std::size_t>(options_.optimize_every_n_nodes);
}

StatusOr<bool> TrajectoryGraph::OptimizeIfDue() {
  if (!SolveDue()) return false;
  FLEETSLAM_RETURN_IF_ERROR(SearchLoopClosures());
  FLEETSLAM_RETURN_IF_ERROR(Solve(false));
  return true;
}

Status TrajectoryGraph::OptimizeFull() {
  if (!started_) return Status::Ok();
  FLEETSLAM_RETURN_IF_ERROR(SearchLoopClosures());
  return Solve(true);
}

TrajectoryGraphSnapshot TrajectoryGraph::Snapshot() const {
  TrajectoryGraphSnapshot s;
  s.started = started_;
  s.T_world_local = T_world_local_;
  s.optimizations = counters_.optimizations;
  for (std::size_t i = 0; i < nodes_at_last_solve_; ++i) s.T_world_node.push_back(solution_.at(static_cast<PoseGraphNodeId>(i)));
  for (const auto& [id, pose] : solution_) {
    if (id >= kSubmapIdOffset && !IsPriorSubmap(id)) s.T_world_submap[static_cast<int>(id - kSubmapIdOffset)] = pose;
  }
  return s;
}

TrajectoryGraphDiagnostics TrajectoryGraph::Diagnostics() const {
  TrajectoryGraphDiagnostics d;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const LocalSlamNode& node = nodes_[i].node;
    TrajectoryGraphDiagnostics::Node n;
    n.index = node.index;
    n.stamp_ns = node.stamp_ns;
    n.T_world_node = WorldPoseOfNode(node.index);
    n.matched = node.matched;
    n.match_probability = node.match_probability;
    n.path_m = path_m_[i];
    d.nodes.push_back(n);
  }
  for (const auto& [index, entry] : submaps_) {
    d.submaps.push_back({index, WorldPoseOfSubmap(SubmapId(index)), entry.submap});
  }
  d.closures = closures_;
  return d;
}

PoseGraphData TrajectoryGraph::ToPoseGraphData() const { return graph_->ToPoseGraphData(); }

}  // namespace fleetslam
