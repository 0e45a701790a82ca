#include "core/optimization/g2o_io.h"

#include <gtest/gtest.h>

namespace fleetslam {
namespace {

void ExpectErrorAtLine(const std::string& text, int line, const std::string& fragment) {
  const StatusOr<PoseGraphData> g = ParsePoseGraph(text);
  ASSERT_FALSE(g.ok()) << text;
  EXPECT_EQ(g.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(g.status().message().find("line " + std::to_string(line) + ":"), std::string::npos) << g.status().message();
  EXPECT_NE(g.status().message().find(fragment), std::string::npos) << g.status().message();
}

TEST(G2oIoTest, Reads2dG2o) {
  const StatusOr<PoseGraphData> g = ParsePoseGraph(
      "# comment\n"
      "VERTEX_SE2 0 0 0 0\n"
      "VERTEX_SE2 1 1.5 -0.5 0.25\r\n"
      "\n"
      "EDGE_SE2 0 1 1.5 -0.5 0.25 100 1 2 200 3 400\n"
      "FIX 0\n");
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  EXPECT_EQ(g->dimension, 2);
  ASSERT_EQ(g->poses_2d.size(), 2u);
  EXPECT_DOUBLE_EQ(g->poses_2d.at(1).y_m(), -0.5);
  ASSERT_EQ(g->edges_2d.size(), 1u);
  const Eigen::Matrix3d& I = g->edges_2d[0].information;
  EXPECT_EQ(I(0, 1), 1.0);
  EXPECT_EQ(I(1, 0), 1.0);
  EXPECT_EQ(I(0, 2), 2.0);
  EXPECT_EQ(I(1, 2), 3.0);
  EXPECT_EQ(I(2, 2), 400.0);
  EXPECT_EQ(g->fixed_ids.count(0), 1u);
}

TEST(G2oIoTest, Reads3dG2oAndNormalisesQuaternions) {
  std::string info;
  for (int r = 0; r < 6; ++r) {
    for (int c = r; c < 6; ++c) info += r == c ? " 10" : " 0";
  }
  const StatusOr<PoseGraphData> g = ParsePoseGraph(
      "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n"
      "VERTEX_SE3:QUAT 1 1 2 3 0 0 0.7071 0.7071\n"
      "EDGE_SE3:QUAT 0 1 1 2 3 0 0 0 2" +
      info + "\n");
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  EXPECT_EQ(g->dimension, 3);
  EXPECT_NEAR(g->poses_3d.at(1).rotation.norm(), 1.0, 1e-15);
  EXPECT_NEAR(g->edges_3d[0].T_from_to.rotation.w(), 1.0, 1e-15);
  EXPECT_EQ(g->edges_3d[0].information(5, 5), 10.0);
}

TEST(G2oIoTest, ToroUsesItsInformationOrder) {
  // TORO: Ixx Ixy Iyy Itt Ixt Iyt.
  const StatusOr<PoseGraphData> g =
      ParsePoseGraph("VERTEX2 0 0 0 0\nVERTEX2 1 1 0 0\nEDGE2 0 1 1 0 0 10 1 20 30 2 3\n");
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  const Eigen::Matrix3d& I = g->edges_2d[0].information;
  EXPECT_EQ(I(1, 1), 20.0);
  EXPECT_EQ(I(2, 2), 30.0);
  EXPECT_EQ(I(0, 2), 2.0);
  EXPECT_EQ(I(1, 2), 3.0);
}

TEST(G2oIoTest, IsamStoresTheSquareRootInformation) {
  // S = [2 1 0; 0 3 0; 0 0 10] -> Omega = S^T S.
  const StatusOr<PoseGraphData> g = ParsePoseGraph("ODOMETRY 0 1 1 0 0 2 1 0 3 0 10\nLANDMARK 1 7 2.5 1 5 0 5\n");
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  EXPECT_TRUE(g->poses_2d.empty());  // edges only: initialise by chaining odometry
  const Eigen::Matrix3d& I = g->edges_2d[0].information;
  EXPECT_EQ(I(0, 0), 4.0);
  EXPECT_EQ(I(0, 1), 2.0);
  EXPECT_EQ(I(1, 1), 10.0);
  EXPECT_EQ(I(2, 2), 100.0);
  ASSERT_EQ(g->landmarks_2d.size(), 1u);
  EXPECT_EQ(g->landmarks_2d[0].landmark_id, 7);
  EXPECT_EQ(g->landmarks_2d[0].information(0, 0), 25.0);
}

TEST(G2oIoTest, Edge2WithoutVerticesIsIsamUnlessOnlyToroMakesSense) {
  // city10000.txt: "50 0 0 50 0 100" is iSAM's sqrt information (TORO would read Iyy = 0).
  StatusOr<PoseGraphData> g = ParsePoseGraph("EDGE2 0 1 1 0 0 50 0 0 50 0 100\n");
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  EXPECT_EQ(g->edges_2d[0].information(0, 0), 2500.0);
  // TORO "10 0 20 30 0 0" (Ixx Ixy Iyy Itt Ixt Iyt): read as iSAM, stt would be 0.
  g = ParsePoseGraph("EDGE2 0 1 1 0 0 10 0 20 30 0 0\n");
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  EXPECT_EQ(g->edges_2d[0].information(2, 2), 30.0);
  // An explicit format wins.
  g = ParsePoseGraph("EDGE2 0 1 1 0 0 50 0 0 50 0 100\n", PoseGraphFormat::kIsam);
  ASSERT_TRUE(g.ok());
  EXPECT_FALSE(ParsePoseGraph("EDGE2 0 1 1 0 0 50 0 0 50 0 100\n", PoseGraphFormat::kToro).ok());  // not PD
}

TEST(G2oIoTest, IsamEdge3IsConvertedToQuaternions) {
  const StatusOr<PoseGraphData> g = ParsePoseGraph("EDGE3 0 1 1 2 3 0 0 0.5\n");
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  EXPECT_EQ(g->dimension, 3);
  const Eigen::Quaterniond& q = g->edges_3d[0].T_from_to.rotation;
  EXPECT_NEAR(q.z(), std::sin(0.25), 1e-12);         // yaw 0.5 rad about z
  EXPECT_EQ(g->edges_3d[0].information(3, 3), 4.0);  // identity over angles -> 4 over vec(q)
}

TEST(G2oIoTest, MalformedLinesNameTheLine) {
  ExpectErrorAtLine("VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0\n", 2, "expects 11 values, got 10");
  ExpectErrorAtLine("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0 x 0\n", 2, "'x' is not a finite number");
  ExpectErrorAtLine("VERTEX_SE2 0.5 0 0 0\n", 1, "not an integer id");
  ExpectErrorAtLine("VERTEX_SE2 0 0 0 0\n\nVERTEX_XY 3 1 1\n", 3, "unknown record type 'VERTEX_XY'");
  ExpectErrorAtLine("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 0 1 0 0\n", 2, "duplicate vertex 0");
  ExpectErrorAtLine("VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 4 1 0 0 1 0 0 1 0 1\n", 2, "node 4 without a vertex");
  ExpectErrorAtLine("EDGE_SE2 0 1 1 0 0 1 0 0 -1 0 1\n", 1, "not positive definite");
  ExpectErrorAtLine("EDGE_SE2 2 2 1 0 0 1 0 0 1 0 1\n", 1, "to itself");
  ExpectErrorAtLine("VERTEX_SE2 0 0 0 0\nVERTEX_SE3:QUAT 1 0 0 0 0 0 0 1\n", 2, "3D record in a 2D graph");
  ExpectErrorAtLine("VERTEX_SE2 0 0 0 inf\n", 1, "not a finite number");
  ExpectErrorAtLine("VERTEX_SE2 0 0 0 0\nODOMETRY 0 1 1 0 0 1 0 0 1 0 1\n", 2, "without a vertex");
  EXPECT_EQ(ParsePoseGraph("# nothing\n").status().code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(ParsePoseGraph("ODOMETRY 0 1 1 0 0 1 0 0 1 0 1\n", PoseGraphFormat::kG2o).ok());
}

TEST(G2oIoTest, MissingFileIsNotFound) {
  EXPECT_EQ(ReadPoseGraphFile("/nonexistent/graph.g2o").status().code(), StatusCode::kNotFound);
}

TEST(G2oIoTest, FormatRoundTrips) {
  const std::string text =
      "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0.1 0.2 3.0000000000000004\n"
      "EDGE_SE2 0 1 0.1 0.2 3 115.187 -9.86523 -7.085 347.418 185.36 224.616\nFIX 0\n";
  const StatusOr<PoseGraphData> a = ParsePoseGraph(text);
  ASSERT_TRUE(a.ok());
  const StatusOr<PoseGraphData> b = ParsePoseGraph(FormatG2o(*a));
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  EXPECT_EQ(FormatG2o(*a), FormatG2o(*b));
  EXPECT_EQ(b->poses_2d.at(1).yaw_rad(), a->poses_2d.at(1).yaw_rad());  // bit-exact
  EXPECT_EQ(b->edges_2d[0].information, a->edges_2d[0].information);
  EXPECT_EQ(b->fixed_ids, a->fixed_ids);
}

}  // namespace
}  // namespace fleetslam
