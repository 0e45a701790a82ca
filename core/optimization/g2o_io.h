// Reading and writing pose graph files: g2o (2D and 3D), TORO 2D and the iSAM text format.
//
//   g2o   VERTEX_SE2 id x y th | EDGE_SE2 i j dx dy dth I11 I12 I13 I22 I23 I33
//         VERTEX_SE3:QUAT id x y z qx qy qz qw | EDGE_SE3:QUAT i j x y z qx qy qz qw + 21 upper-triangular
//         information entries, row-major | FIX id
//   TORO  VERTEX2 id x y th | EDGE2 i j dx dy dth Ixx Ixy Iyy Itt Ixt Iyt      (TORO's information order)
//   iSAM  ODOMETRY|EDGE2|Constraint2 i j x y t sxx sxy sxt syy syt stt        (upper-triangular square-root
//         information S, Omega = S^T S) | LANDMARK i l x y sxx sxy syy
//         EDGE3 i j x y z roll pitch yaw [+ 21 entries of S over (x y z roll pitch yaw)]
//
// "EDGE2" means TORO in a file with VERTEX2 lines and iSAM otherwise, unless the iSAM reading of some line
// has a zero square-root diagonal while the TORO reading is positive definite (then TORO).
// iSAM EDGE3 rotation information is converted to g2o's quaternion-vector convention assuming small
// rotation errors (roll/pitch/yaw errors ~ rotation vector ~ 2 vec(q)); exact for the translation part.
//
// Edges-only files (CSAIL.g2o, all iSAM files) yield no poses; see InitializeByChainingOdometry.
// Malformed input gives INVALID_ARGUMENT with the line number; nothing here asserts on file content.
#pragma once

#include <string>

#include "core/common/status.h"
#include "core/optimization/pose_graph_data.h"

namespace fleetslam {

enum class PoseGraphFormat { kAuto, kG2o, kToro, kIsam };

StatusOr<PoseGraphData> ParsePoseGraph(const std::string& text, PoseGraphFormat format = PoseGraphFormat::kAuto);
// NOT_FOUND if the file cannot be read; parse errors are prefixed with the path.
StatusOr<PoseGraphData> ReadPoseGraphFile(const std::string& path, PoseGraphFormat format = PoseGraphFormat::kAuto);

// g2o text of `graph` (vertices, edges, FIX lines) with shortest round-trip number formatting, so that
// ParsePoseGraph(FormatG2o(g)) reproduces 2D graphs bit for bit (3D: up to the last bit of the quaternion,
// which the reader renormalises).
// Landmark observations are not written (g2o has no record for them without landmark vertices).
std::string FormatG2o(const PoseGraphData& graph);
Status WriteG2oFile(const std::string& path, const PoseGraphData& graph);

}  // namespace fleetslam
