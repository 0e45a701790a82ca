#include "core/optimization/pose_graph_2d.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/common/math.h"
#include "core/common/testing/invalid_options.h"
#include "core/optimization/test_graphs_test_util.h"

namespace fleetslam {
namespace {

TEST(PoseGraphSolverOptionsTest, OptionsAreValidated) {
  testing::ExpectErrorsNameTheirKeys<PoseGraphSolverOptions>({
      FLEETSLAM_SPOIL(incremental_max_iterations, 0),
      FLEETSLAM_SPOIL(incremental_window_nodes, -1),
      FLEETSLAM_SPOIL(full_max_iterations, 0),
      FLEETSLAM_SPOIL(function_tolerance, -1.0),
      FLEETSLAM_SPOIL(gradient_tolerance, -1.0),
      FLEETSLAM_SPOIL(parameter_tolerance, -1.0),
      FLEETSLAM_SPOIL(num_threads, 0),
  });
}

std::unique_ptr<PoseGraph2d> MakeGraph(PoseGraphSolverOptions options = {}) {
  StatusOr<std::unique_ptr<PoseGraph2d>> graph = PoseGraph2d::Create(options);
  EXPECT_TRUE(graph.ok());
  return std::move(*graph);
}

// Loads `data`'s edges into `graph` with each node started at its true pose plus a perturbation.
void Load(const PoseGraphData& data, PoseGraph2d* graph, double perturbation) {
  for (const auto& [id, T] : data.poses_2d) {
    const double s = id == 0 ? 0.0 : perturbation;
    ASSERT_TRUE(graph->AddNode(id, Rigid2d(T.translation() + Eigen::Vector2d(s, -s), T.yaw_rad() + 0.3 * s)).ok());
  }
  for (const PoseGraphEdge2d& e : data.edges_2d) {
    const RelativePoseKind kind =
        e.to_id == e.from_id + 1 ? RelativePoseKind::kOdometry : RelativePoseKind::kLoopClosure;
    ASSERT_TRUE(graph->AddRelativePose(kind, e.from_id, e.to_id, e.T_from_to, e.information).ok());
  }
}

double MaxPositionError(const std::map<PoseGraphNodeId, Rigid2d>& a, const std::map<PoseGraphNodeId, Rigid2d>& b) {
  double worst = 0.0;
  for (const auto& [id, T] : b) worst = std::max(worst, (a.at(id).translation() - T.translation()).norm());
  return worst;
}

TEST(PoseGraph2dTest, RecoversAKnownTrajectoryFromAPerturbedStart) {
  const PoseGraphData truth = testing::SquareLoops2d(2);
  auto graph = MakeGraph();
  Load(truth, graph.get(), 0.4);
  const StatusOr<PoseGraphSolveReport> report = graph->OptimizeFull();
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_TRUE(report->converged) << report->summary;
  EXPECT_LT(report->final_cost, 1e-16);
  EXPECT_LT(MaxPositionError(graph->Poses(), truth.poses_2d), 1e-7);  // first node held: same frame as truth
}

TEST(PoseGraph2dTest, IncrementalOptimisationTracksAGrowingGraphAndEndsAtTheBatchOptimum) {
  const PoseGraphData noisy = testing::SquareLoops2d(3, 0.05, 0.02, 9);
  PoseGraphSolverOptions options;
  options.incremental_max_iterations = 3;
  auto incremental = MakeGraph(options);
  Rigid2d dead_reckoning;
  for (const auto& [id, unused] : noisy.poses_2d) {
    // New node at the dead-reckoned pose from the previous optimised node (as the service would).
    if (id > 0) {
      const PoseGraphEdge2d& odometry = noisy.edges_2d[static_cast<std::size_t>(id - 1)];
      dead_reckoning = incremental->Pose(id - 1).value() * odometry.T_from_to;
    }
    ASSERT_TRUE(incremental->AddNode(id, dead_reckoning).ok());
    for (const PoseGraphEdge2d& e : noisy.edges_2d) {
      if (std::max(e.from_id, e.to_id) == id) {
        ASSERT_TRUE(
            incremental->AddRelativePose(RelativePoseKind::kScanMatch, e.from_id, e.to_id, e.T_from_to, e.information)
                .ok());
      }
    }
    ASSERT_TRUE(incremental->OptimizeIncremental().ok());
  }
  ASSERT_TRUE(incremental->OptimizeFull().ok());
  auto batch = MakeGraph();
  Load(noisy, batch.get(), 0.0);
  ASSERT_TRUE(batch->OptimizeFull().ok());
  EXPECT_LT(MaxPositionError(incremental->Poses(), batch->Poses()), 1e-6);
}

TEST(PoseGraph2dTest, WindowHoldsOlderNodes) {
  const PoseGraphData truth = testing::SquareLoops2d(1);
  PoseGraphSolverOptions options;
  options.incremental_window_nodes = 4;
  auto graph = MakeGraph(options);
  Load(truth, graph.get(), 0.2);
  const Eigen::Vector2d old_before = graph->Pose(5).value().translation();
  const Eigen::Vector2d new_before = graph->Pose(15).value().translation();
  ASSERT_TRUE(graph->OptimizeIncremental().ok());
  EXPECT_EQ((graph->Pose(5).value().translation() - old_before).norm(), 0.0);    // outside the window
  EXPECT_GT((graph->Pose(15).value().translation() - new_before).norm(), 1e-3);  // inside it
}

TEST(PoseGraph2dTest, TwoGnssPriorsFixTheWorldFrame) {
  // Two nodes 10 m apart, no node held: the GNSS fixes place and orient the pair.
  PoseGraphSolverOptions options;
  auto graph = MakeGraph(options);
  ASSERT_TRUE(graph->AddNode(0, Rigid2d({0.0, 0.0}, 0.0)).ok());
  ASSERT_TRUE(graph->AddNode(1, Rigid2d({10.0, 0.0}, 0.0)).ok());
  const Eigen::Matrix3d odometry_information = Eigen::Vector3d(100.0, 100.0, 100.0).asDiagonal();
  ASSERT_TRUE(
      graph->AddRelativePose(RelativePoseKind::kOdometry, 0, 1, Rigid2d({10.0, 0.0}, 0.0), odometry_information).ok());
  const Eigen::Matrix2d gnss_information = Eigen::Matrix2d::Identity() * 4.0;  // 0.5 m
  ASSERT_TRUE(graph->AddPositionPrior(0, {100.0, 50.0}, gnss_information).ok());
  ASSERT_TRUE(graph->AddPositionPrior(1, {100.0, 60.0}, gnss_information).ok());  // heading north
  ASSERT_TRUE(graph->OptimizeFull().ok());
  EXPECT_NEAR((graph->Pose(0).value().translation() - Eigen::Vector2d(100.0, 50.0)).norm(), 0.0, 1e-6);
  EXPECT_NEAR(graph->Pose(0).value().yaw_rad(), kPi / 2, 1e-6);
}

TEST(PoseGraph2dTest, RobustLossLimitsAWrongLoopClosure) {
  const PoseGraphData truth = testing::SquareLoops2d(2);
  const Rigid2d wrong({3.0, 2.0}, 1.0);  // a false loop closure 2 -> 20
  double error_plain = 0.0, error_robust = 0.0;
  for (const bool robust : {false, true}) {
    auto graph = MakeGraph();
    Load(truth, graph.get(), 0.0);
    const RobustLossOptions loss = robust ? RobustLossOptions::Cauchy(1.0) : RobustLossOptions::None();
    ASSERT_TRUE(
        graph->AddRelativePose(RelativePoseKind::kLoopClosure, 2, 20, wrong, truth.edges_2d[0].information, loss).ok());
    ASSERT_TRUE(graph->OptimizeFull().ok());
    (robust ? error_robust : error_plain) = MaxPositionError(graph->Poses(), truth.poses_2d);
  }
  EXPECT_GT(error_plain, 0.1);
  EXPECT_LT(error_robust, 0.1 * error_plain);
}

// Four laps of the square with odometry whose heading drifts (+0.01 rad per edge), every node started where
// the odometry puts it (metres off by the last lap), the true loop closures, and four wrong ones (2-3 m and
// 0.5 rad off), all with the same information.
struct DriftedLoops {
  PoseGraphData truth = testing::SquareLoops2d(4);
  std::vector<std::pair<PoseGraphNodeId, PoseGraphNodeId>> wrong = {{3, 40}, {6, 55}, {9, 30}, {12, 61}};

  void LoadInto(PoseGraph2d* graph, const RobustLossOptions& closure_loss) const {
    Rigid2d T;
    std::vector<Rigid2d> odometry;
    for (const PoseGraphEdge2d& e : truth.edges_2d) {
      if (e.to_id == e.from_id + 1) odometry.push_back(Rigid2d(e.T_from_to.translation(), e.T_from_to.yaw_rad() + 0.01));
    }
    ASSERT_TRUE(graph->AddNode(0, T).ok());
    for (std::size_t k = 0; k < odometry.size(); ++k) {
      T = T * odometry[k];
      ASSERT_TRUE(graph->AddNode(static_cast<PoseGraphNodeId>(k + 1), T).ok());
      ASSERT_TRUE(graph->AddRelativePose(RelativePoseKind::kOdometry, static_cast<PoseGraphNodeId>(k),
                                         static_cast<PoseGraphNodeId>(k + 1), odometry[k], truth.edges_2d[k].information)
                      .ok());
    }
    for (const PoseGraphEdge2d& e : truth.edges_2d) {
      if (e.to_id == e.from_id + 1) continue;
      ASSERT_TRUE(graph->AddRelativePose(RelativePoseKind::kLoopClosure, e.from_id, e.to_id, e.T_from_to,
                                         e.information, closure_loss).ok());
    }
    for (const auto& [from, to] : wrong) {
      const Rigid2d lie = truth.poses_2d.at(from).inverse() * truth.poses_2d.at(to) * Rigid2d({2.0, -3.0}, 0.5);
      ASSERT_TRUE(graph->AddRelativePose(RelativePoseKind::kLoopClosure, from, to, lie, truth.edges_2d[0].information,
                                         closure_loss).ok());
    }
  }
  bool IsWrong(PoseGraphNodeId from, PoseGraphNodeId to) const {
    return std::find(wrong.begin(), wrong.end(), std::make_pair(from, to)) != wrong.end();
  }
};

TEST(PoseGraph2dTest, AConvexStartThenDynamicCovarianceScalingRemovesWrongClosures) {
  const DriftedLoops loops;
  const RobustLossOptions huber = RobustLossOptions::Huber(10.0);
  const RobustLossOptions dcs = RobustLossOptions::DynamicCovarianceScaling(3.0);

  auto huber_only = MakeGraph();
  loops.LoadInto(huber_only.get(), huber);
  ASSERT_TRUE(huber_only->OptimizeFull().ok());
  const double huber_error = MaxPositionError(huber_only->Poses(), loops.truth.poses_2d);

  // For the message: DCS alone from the drifted start (here it converges too; with more drift the true
  // closures see many sigmas and count for little, which the Huber start avoids).
  auto dcs_only = MakeGraph();
  loops.LoadInto(dcs_only.get(), dcs);
  ASSERT_TRUE(dcs_only->OptimizeFull().ok());
  const double dcs_error = MaxPositionError(dcs_only->Poses(), loops.truth.poses_2d);

  // The schedule: Huber first, then the same graph with DCS on every closure.
  auto scheduled = MakeGraph();
  loops.LoadInto(scheduled.get(), huber);
  ASSERT_TRUE(scheduled->OptimizeFull().ok());
  ASSERT_TRUE(scheduled->OverrideLoss(RelativePoseKind::kLoopClosure, dcs).ok());
  ASSERT_TRUE(scheduled->OptimizeFull().ok());
  const double scheduled_error = MaxPositionError(scheduled->Poses(), loops.truth.poses_2d);

  EXPECT_GT(huber_error, 0.3);
  EXPECT_LT(scheduled_error, 0.05) << "huber " << huber_error << " dcs alone " << dcs_error;
  // The residuals say which closures the optimiser gave up: the wrong ones, and only those.
  const auto residuals = scheduled->Residuals(RelativePoseKind::kLoopClosure);
  ASSERT_EQ(residuals.size(), 48u + loops.wrong.size());
  for (const auto& r : residuals) {
    if (loops.IsWrong(r.from_id, r.to_id)) {
      EXPECT_LT(r.weight, 0.01) << r.from_id << " -> " << r.to_id << " chi2 " << r.chi2;
    } else {
      EXPECT_GT(r.weight, 0.9) << r.from_id << " -> " << r.to_id << " chi2 " << r.chi2;
    }
  }
  // Restoring the factors' own loss brings Huber back (the wrong closures pull again).
  ASSERT_TRUE(scheduled->OverrideLoss(RelativePoseKind::kLoopClosure, std::nullopt).ok());
  ASSERT_TRUE(scheduled->OptimizeFull().ok());
  EXPECT_GT(MaxPositionError(scheduled->Poses(), loops.truth.poses_2d), 0.3);
  EXPECT_EQ(scheduled->OverrideLoss(RelativePoseKind::kLoopClosure, RobustLossOptions::Huber(-1.0)).code(),
            StatusCode::kInvalidArgument);
}

TEST(PoseGraph2dTest, RejectsBadInputWithoutCrashing) {
  auto graph = MakeGraph();
  ASSERT_TRUE(graph->AddNode(1, Rigid2d()).ok());
  EXPECT_EQ(graph->AddNode(1, Rigid2d()).code(), StatusCode::kAlreadyExists);
  EXPECT_EQ(graph->AddNode(2, Rigid2d({NAN, 0.0}, 0.0)).code(), StatusCode::kInvalidArgument);
  ASSERT_TRUE(graph->AddNode(2, Rigid2d({1.0, 0.0}, 0.0)).ok());
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  EXPECT_EQ(graph->AddRelativePose(RelativePoseKind::kOdometry, 1, 9, Rigid2d(), I).code(), StatusCode::kNotFound);
  EXPECT_EQ(graph->AddRelativePose(RelativePoseKind::kOdometry, 1, 1, Rigid2d(), I).code(),
            StatusCode::kInvalidArgument);
  const Status not_pd = graph->AddRelativePose(RelativePoseKind::kLoopClosure, 1, 2, Rigid2d(), -I);
  EXPECT_EQ(not_pd.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(not_pd.message().find("loop closure 1 -> 2"), std::string::npos) << not_pd.message();
  EXPECT_EQ(
      graph->AddPositionPrior(1, {0.0, 0.0}, Eigen::Matrix2d::Identity(), {0.0, 0.0}, RobustLossOptions::Huber(0.0))
          .code(),
      StatusCode::kInvalidArgument);
  EXPECT_EQ(graph->num_relative_poses(), 0u);
  PoseGraphSolverOptions bad;
  bad.full_max_iterations = 0;
  EXPECT_EQ(PoseGraph2d::Create(bad).status().code(), StatusCode::kInvalidArgument);
  auto empty = MakeGraph();
  EXPECT_EQ(empty->OptimizeFull().status().code(), StatusCode::kFailedPrecondition);
}

// A constant node moved between solves (a peer's submap re-solved by its own vehicle): the next solve holds it
// at the new pose and the free node follows it.
TEST(PoseGraph2dTest, AMovedConstantNodeCarriesItsNeighbour) {
  auto graph = MakeGraph();
  ASSERT_TRUE(graph->AddNode(1, Rigid2d({0.0, 0.0}, 0.0)).ok());
  ASSERT_TRUE(graph->AddNode(2, Rigid2d({0.5, 0.5}, 0.0)).ok());
  ASSERT_TRUE(graph->SetNodeConstant(1, true).ok());
  ASSERT_TRUE(graph
                  ->AddRelativePose(RelativePoseKind::kLoopClosure, 1, 2, Rigid2d({1.0, 0.0}, 0.0),
                                    Eigen::Matrix3d::Identity())
                  .ok());
  ASSERT_TRUE(graph->OptimizeFull().ok());
  EXPECT_NEAR(graph->Pose(2)->x_m(), 1.0, 1e-6);
  ASSERT_TRUE(graph->SetNodePose(1, Rigid2d({3.0, 4.0}, 0.5 * kPi)).ok());
  ASSERT_TRUE(graph->OptimizeFull().ok());
  EXPECT_NEAR(graph->Pose(1)->x_m(), 3.0, 1e-12);
  EXPECT_NEAR(graph->Pose(2)->x_m(), 3.0, 1e-6);
  EXPECT_NEAR(graph->Pose(2)->y_m(), 5.0, 1e-6);
  EXPECT_EQ(graph->SetNodePose(9, Rigid2d()).code(), StatusCode::kNotFound);
  EXPECT_EQ(graph->SetNodePose(1, Rigid2d({std::nan(""), 0.0}, 0.0)).code(), StatusCode::kInvalidArgument);
}

TEST(PoseGraph2dTest, ExportsItsGraph) {
  const PoseGraphData truth = testing::SquareLoops2d(1);
  auto graph = MakeGraph();
  Load(truth, graph.get(), 0.0);
  ASSERT_TRUE(graph->SetNodeConstant(3, true).ok());
  const PoseGraphData exported = graph->ToPoseGraphData();
  EXPECT_EQ(exported.poses_2d.size(), truth.poses_2d.size());
  EXPECT_EQ(exported.edges_2d.size(), truth.edges_2d.size());
  EXPECT_EQ(exported.fixed_ids.count(3), 1u);
}

}  // namespace
}  // namespace fleetslam
