#include "core/optimization/chordal_initialization.h"

#include <Eigen/SVD>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <vector>

#include "core/optimization/odometry_initialization.h"
#include "core/optimization/pose_graph_objectives.h"

namespace fleetslam {
namespace {

// One residual P x_j + Q x_i - c with weight W, for the normal equations of a linear least squares over
// per-node blocks x_k.
struct LinearTerm {
  int i = 0;
  int j = 0;
  Eigen::MatrixXd P, Q, W;
  Eigen::VectorXd c;
};

// Solves min sum ||P x_j + Q x_i - c||^2_W over all x_k with x_root fixed. Returns all blocks (root too).
StatusOr<std::vector<Eigen::VectorXd>> SolveAnchored(int num_nodes, int block, int root, const Eigen::VectorXd& x_root,
                                                     const std::vector<LinearTerm>& terms) {
  auto offset = [&](int k) { return (k < root ? k : k - 1) * block; };
  const int n = (num_nodes - 1) * block;
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  auto add_block = [&](int r, int c, const Eigen::MatrixXd& m) {
    if (r == root) return;
    if (c == root) {
      rhs.segment(offset(r), block) -= m * x_root;
      return;
    }
    for (int a = 0; a < block; ++a) {
      for (int b = 0; b < block; ++b) {
        if (m(a, b) != 0.0) triplets.emplace_back(offset(r) + a, offset(c) + b, m(a, b));
      }
    }
  };
  for (const LinearTerm& t : terms) {
    const Eigen::MatrixXd WP = t.W * t.P;
    const Eigen::MatrixXd WQ = t.W * t.Q;
    add_block(t.j, t.j, t.P.transpose() * WP);
    add_block(t.i, t.i, t.Q.transpose() * WQ);
    add_block(t.i, t.j, t.Q.transpose() * WP);
    add_block(t.j, t.i, t.P.transpose() * WQ);
    if (t.j != root) rhs.segment(offset(t.j), block) += WP.transpose() * t.c;
    if (t.i != root) rhs.segment(offset(t.i), block) += WQ.transpose() * t.c;
  }
  Eigen::SparseMatrix<double> H(n, n);
  H.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(H);
  if (ldlt.info() != Eigen::Success) return Internal("chordal initialisation: normal equations are singular");
  const Eigen::VectorXd x = ldlt.solve(rhs);
  std::vector<Eigen::VectorXd> blocks(static_cast<std::size_t>(num_nodes));
  for (int k = 0; k < num_nodes; ++k)
    blocks[static_cast<std::size_t>(k)] = k == root ? x_root : x.segment(offset(k), block);
  return blocks;
}

Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d s(1.0, 1.0, (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0);
  return svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
}

// Node ids <-> dense indices; the root is the smallest id (index 0).
template <typename Edge>
std::map<PoseGraphNodeId, int> IndexNodes(const std::vector<Edge>& edges) {
  std::map<PoseGraphNodeId, int> index;
  for (const Edge& e : edges) {
    index.emplace(e.from_id, 0);
    index.emplace(e.to_id, 0);
  }
  int k = 0;
  for (auto& entry : index) entry.second = k++;
  return index;
}

// Step 2 of the header, for d = 2 or 3: translation terms given world rotations R[k].
template <int D, typename Edge, typename RotationOf, typename TranslationOf>
std::vector<LinearTerm> TranslationTerms(const std::vector<Edge>& edges, const std::map<PoseGraphNodeId, int>& index,
                                         const std::vector<Eigen::Matrix<double, D, D>>& R, RotationOf rotation_of,
                                         TranslationOf translation_of) {
  std::vector<LinearTerm> terms;
  terms.reserve(edges.size());
  for (const Edge& e : edges) {
    LinearTerm t;
    t.i = index.at(e.from_id);
    t.j = index.at(e.to_id);
    const Eigen::Matrix<double, D, D> R_ij_T = rotation_of(e).transpose();
    const Eigen::Matrix<double, D, D> A = R_ij_T * R[static_cast<std::size_t>(t.i)].transpose();
    t.P = A;
    t.Q = -A;
    t.W = e.information.template topLeftCorner<D, D>();
    t.c = R_ij_T * translation_of(e);
    terms.push_back(std::move(t));
  }
  return terms;
}

Status Chordal2d(PoseGraphData* graph) {
  const auto index = IndexNodes(graph->edges_2d);
  const int n = static_cast<int>(index.size());
  const auto root_it = graph->poses_2d.find(index.begin()->first);
  const Rigid2d root_pose = root_it != graph->poses_2d.end() ? root_it->second : Rigid2d();
  std::vector<LinearTerm> terms;
  for (const PoseGraphEdge2d& e : graph->edges_2d) {
    LinearTerm t;  // r_j - R(th_ij) r_i
    t.i = index.at(e.from_id);
    t.j = index.at(e.to_id);
    t.P = Eigen::Matrix2d::Identity();
    t.Q = -e.T_from_to.rotation();
    t.W = SeSyncPrecisions2d(e.information).kappa * Eigen::Matrix2d::Identity();
    t.c = Eigen::Vector2d::Zero();
    terms.push_back(std::move(t));
  }
  const Eigen::Vector2d r_root(std::cos(root_pose.yaw_rad()), std::sin(root_pose.yaw_rad()));
  StatusOr<std::vector<Eigen::VectorXd>> r = SolveAnchored(n, 2, 0, r_root, terms);
  if (!r.ok()) return r.status();
  std::vector<Eigen::Matrix2d> R(static_cast<std::size_t>(n));
  std::vector<double> yaw(static_cast<std::size_t>(n));
  for (std::size_t k = 0; k < R.size(); ++k) {
    yaw[k] = std::atan2((*r)[k][1], (*r)[k][0]);
    R[k] = Eigen::Rotation2Dd(yaw[k]).toRotationMatrix();
  }
  const auto rotation_of = [](const PoseGraphEdge2d& e) { return e.T_from_to.rotation(); };
  const auto translation_of = [](const PoseGraphEdge2d& e) { return e.T_from_to.translation(); };
  StatusOr<std::vector<Eigen::VectorXd>> t = SolveAnchored(
      n, 2, 0, root_pose.translation(), TranslationTerms<2>(graph->edges_2d, index, R, rotation_of, translation_of));
  if (!t.ok()) return t.status();
  for (const auto& [id, k] : index) {
    graph->poses_2d[id] = Rigid2d((*t)[static_cast<std::size_t>(k)], yaw[static_cast<std::size_t>(k)]);
  }
  return Status::Ok();
}

Status Chordal3d(PoseGraphData* graph) {
  const auto index = IndexNodes(graph->edges_3d);
  const int n = static_cast<int>(index.size());
  const auto root_it = graph->poses_3d.find(index.begin()->first);
  const Pose3d root_pose = root_it != graph->poses_3d.end() ? root_it->second : Pose3d();
  std::vector<LinearTerm> terms;
  for (const PoseGraphEdge3d& e : graph->edges_3d) {
    LinearTerm t;  // vec(R_j) - (R_ij^T kron I_3) vec(R_i)
    t.i = index.at(e.from_id);
    t.j = index.at(e.to_id);
    const Eigen::Matrix3d R_ij = e.T_from_to.rotation.toRotationMatrix();
    t.P = Eigen::MatrixXd::Identity(9, 9);
    t.Q = Eigen::MatrixXd::Zero(9, 9);
    for (int c = 0; c < 3; ++c) {
      for (int b = 0; b < 3; ++b) t.Q.block<3, 3>(3 * c, 3 * b) = -R_ij(b, c) * Eigen::Matrix3d::Identity();
    }
    t.W = SeSyncPrecisions3d(e.information).kappa * Eigen::MatrixXd::Identity(9, 9);
    t.c = Eigen::VectorXd::Zero(9);
    terms.push_back(std::move(t));
  }
  const Eigen::Matrix3d R_root = root_pose.rotation.toRotationMatrix();
  StatusOr<std::vector<Eigen::VectorXd>> r =
      SolveAnchored(n, 9, 0, Eigen::Map<const Eigen::VectorXd>(R_root.data(), 9), terms);
  if (!r.ok()) return r.status();
  std::vector<Eigen::Matrix3d> R(static_cast<std::size_t>(n));
  for (std::size_t k = 0; k < R.size(); ++k) R[k] = NearestRotation(Eigen::Map<const Eigen::Matrix3d>((*r)[k].data()));
  const auto rotation_of = [](const PoseGraphEdge3d& e) { return e.T_from_to.rotation.toRotationMatrix(); };
  const auto translation_of = [](const PoseGraphEdge3d& e) { return e.T_from_to.translation_m; };
  StatusOr<std::vector<Eigen::VectorXd>> t = SolveAnchored(
      n, 3, 0, root_pose.translation_m, TranslationTerms<3>(graph->edges_3d, index, R, rotation_of, translation_of));
  if (!t.ok()) return t.status();
  for (const auto& [id, k] : index) {
    graph->poses_3d[id] = Pose3d{(*t)[static_cast<std::size_t>(k)], Eigen::Quaterniond(R[static_cast<std::size_t>(k)])};
  }
  return Status::Ok();
}

}  // namespace

Status InitializeChordal(PoseGraphData* graph) {
  if (graph->num_edges() == 0) return Status::Ok();
  PoseGraphData connectivity_check = *graph;  // also rejects disconnected graphs with a clear message
  FLEETSLAM_RETURN_IF_ERROR(InitializeByChainingOdometry(&connectivity_check));
  return graph->dimension == 2 ? Chordal2d(graph) : Chordal3d(graph);
}

}  // namespace fleetslam
