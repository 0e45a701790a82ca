#include "core/optimization/g2o_io.h"

#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "core/optimization/information_matrix.h"
#include "core/optimization/internal/pose_graph_records.h"

namespace fleetslam {
namespace {

using internal::FieldReader;
using internal::LineError;
using internal::Record;

bool IsPositiveDefinite(const Eigen::Matrix3d& m) { return ValidateInformation<3>(m, "").ok(); }

enum class Edge2Meaning { kToro, kIsam };

Edge2Meaning GuessEdge2Meaning(const std::vector<Record>& records) {
  bool isam_ok = true;
  bool toro_ok = true;
  for (const Record& r : records) {
    if (r.tag == "VERTEX2") return Edge2Meaning::kToro;
    if (internal::IsIsamTag(r.tag)) return Edge2Meaning::kIsam;
    if (r.tag != "EDGE2" || r.fields.size() != 11) continue;
    double v[6];
    if (!FieldReader(r).Numbers(5, 6, v).ok()) continue;
    isam_ok = isam_ok && v[0] != 0.0 && v[3] != 0.0 && v[5] != 0.0;
    toro_ok = toro_ok && IsPositiveDefinite(internal::ToroInformation(v));
  }
  return (!isam_ok && toro_ok) ? Edge2Meaning::kToro : Edge2Meaning::kIsam;
}

class GraphBuilder {
 public:
  explicit GraphBuilder(Edge2Meaning edge2) : edge2_(edge2) {}

  Status Add(const Record& r);
  StatusOr<PoseGraphData> Finish();

 private:
  Status SetDimension(const Record& r, int dimension);
  Status AddEdge2d(const Record& r, const double* v, const Eigen::Matrix3d& information);
  Status AddVertex2d(const Record& r);
  Status AddVertex3d(const Record& r);
  Status AddEdge3d(const Record& r, const Pose3d& T, const Eigen::Matrix<double, 6, 6>& information);
  Status AddLandmark(const Record& r);

  Edge2Meaning edge2_;
  bool dimension_set_ = false;
  PoseGraphData data_;
  std::vector<int> edge_lines_;
  std::map<PoseGraphNodeId, int> fix_lines_;
};

Status GraphBuilder::SetDimension(const Record& r, int dimension) {
  if (dimension_set_ && data_.dimension != dimension) {
    return LineError(r.line_no, r.tag + " is a " + std::to_string(dimension) + "D record in a " +
                                    std::to_string(data_.dimension) + "D graph");
  }
  dimension_set_ = true;
  data_.dimension = dimension;
  return Status::Ok();
}

Status GraphBuilder::AddVertex2d(const Record& r) {
  const FieldReader f(r);
  FLEETSLAM_RETURN_IF_ERROR(f.ExpectCount(4));
  FLEETSLAM_RETURN_IF_ERROR(SetDimension(r, 2));
  PoseGraphNodeId id;
  double v[3];
  FLEETSLAM_RETURN_IF_ERROR(f.Id(0, &id));
  FLEETSLAM_RETURN_IF_ERROR(f.Numbers(1, 3, v));
  if (!data_.poses_2d.emplace(id, Rigid2d({v[0], v[1]}, v[2])).second) {
    return LineError(r.line_no, "duplicate vertex " + std::to_string(id));
  }
  return Status::Ok();
}

Status GraphBuilder::AddEdge2d(const Record& r, const double* v, const Eigen::Matrix3d& information) {
  FLEETSLAM_RETURN_IF_ERROR(SetDimension(r, 2));
  PoseGraphEdge2d edge;
  const FieldReader f(r);
  FLEETSLAM_RETURN_IF_ERROR(f.Id(0, &edge.from_id));
  FLEETSLAM_RETURN_IF_ERROR(f.Id(1, &edge.to_id));
  if (edge.from_id == edge.to_id) return LineError(r.line_no, r.tag + " connects node " + r.fields[0] + " to itself");
  FLEETSLAM_RETURN_IF_ERROR(ValidateInformation<3>(information, "line " + std::to_string(r.line_no) + ": " + r.tag));
  edge.T_from_to = Rigid2d({v[0], v[1]}, v[2]);
  edge.information = information;
  data_.edges_2d.push_back(edge);
  edge_lines_.push_back(r.line_no);
  return Status::Ok();
}

Status GraphBuilder::AddVertex3d(const Record& r) {
  const FieldReader f(r);
  FLEETSLAM_RETURN_IF_ERROR(f.ExpectCount(8));
  FLEETSLAM_RETURN_IF_ERROR(SetDimension(r, 3));
  PoseGraphNodeId id;
  double v[7];
  FLEETSLAM_RETURN_IF_ERROR(f.Id(0, &id));
  FLEETSLAM_RETURN_IF_ERROR(f.Numbers(1, 7, v));
  const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  if (q.norm() < 1e-6) return LineError(r.line_no, "vertex quaternion has zero norm");
  if (!data_.poses_3d.emplace(id, Pose3d{{v[0], v[1], v[2]}, q.normalized()}).second) {
    return LineError(r.line_no, "duplicate vertex " + std::to_string(id));
  }
  return Status::Ok();
}

Status GraphBuilder::AddEdge3d(const Record& r, const Pose3d& T, const Eigen::Matrix<double, 6, 6>& information) {
  FLEETSLAM_RETURN_IF_ERROR(SetDimension(r, 3));
  PoseGraphEdge3d edge;
  const FieldReader f(r);
  FLEETSLAM_RETURN_IF_ERROR(f.Id(0, &edge.from_id));
  FLEETSLAM_RETURN_IF_ERROR(f.Id(1, &edge.to_id));
  if (edge.from_id == edge.to_id) return LineError(r.line_no, r.tag + " connects node " + r.fields[0] + " to itself");
  FLEETSLAM_RETURN_IF_ERROR(ValidateInformation<6>(information, "line " + std::to_string(r.line_no) + ": " + r.tag));
  if (T.rotation.norm() < 1e-6) return LineError(r.line_no, "edge quaternion has zero norm");
  edge.T_from_to = {T.translation_m, T.rotation.normalized()};
  edge.information = information;
  data_.edges_3d.push_back(edge);
  edge_lines_.push_back(r.line_no);
  return Status::Ok();
}

Status GraphBuilder::AddLandmark(const Record& r) {
  const FieldReader f(r);
  FLEETSLAM_RETURN_IF_ERROR(f.ExpectCount(7));
  FLEETSLAM_RETURN_IF_ERROR(SetDimension(r, 2));
  LandmarkObservation2d obs;
  double v[5];
  FLEETSLAM_RETURN_IF_ERROR(f.Id(0, &obs.node_id));
  FLEETSLAM_RETURN_IF_ERROR(f.Id(1, &obs.landmark_id));
  FLEETSLAM_RETURN_IF_ERROR(f.Numbers(2, 5, v));
  obs.p_node_landmark_m = {v[0], v[1]};
  obs.information = internal::FromUpperSqrt<2>(&v[2]);
  FLEETSLAM_RETURN_IF_ERROR(
      ValidateInformation<2>(obs.information, "line " + std::to_string(r.line_no) + ": LANDMARK"));
  data_.landmarks_2d.push_back(obs);
  return Status::Ok();
}

Status GraphBuilder::Add(const Record& r) {
  const FieldReader f(r);
  if (r.tag == "VERTEX_SE2" || r.tag == "VERTEX2") return AddVertex2d(r);
  if (r.tag == "VERTEX_SE3:QUAT") return AddVertex3d(r);
  if (r.tag == "LANDMARK") return AddLandmark(r);
  if (r.tag == "FIX") {
    FLEETSLAM_RETURN_IF_ERROR(f.ExpectCount(1));
    PoseGraphNodeId id;
    FLEETSLAM_RETURN_IF_ERROR(f.Id(0, &id));
    data_.fixed_ids.insert(id);
    fix_lines_.emplace(id, r.line_no);
    return Status::Ok();
  }
  if (r.tag == "EDGE_SE2" || r.tag == "EDGE2" || r.tag == "ODOMETRY" || r.tag == "Constraint2") {
    FLEETSLAM_RETURN_IF_ERROR(f.ExpectCount(11));
    double v[9];
    FLEETSLAM_RETURN_IF_ERROR(f.Numbers(2, 9, v));
    const bool toro = r.tag == "EDGE2" && edge2_ == Edge2Meaning::kToro;
    const Eigen::Matrix3d information = r.tag == "EDGE_SE2" ? internal::FromUpperTriangle<3>(&v[3])
                                        : toro              ? internal::ToroInformation(&v[3])
                                                            : internal::FromUpperSqrt<3>(&v[3]);
    return AddEdge2d(r, v, information);
  }
  if (r.tag == "EDGE_SE3:QUAT") {
    FLEETSLAM_RETURN_IF_ERROR(f.ExpectCount(30));
    double v[28];
    FLEETSLAM_RETURN_IF_ERROR(f.Numbers(2, 28, v));
    return AddEdge3d(r, Pose3d{{v[0], v[1], v[2]}, Eigen::Quaterniond(v[6], v[3], v[4], v[5])},
                     internal::FromUpperTriangle<6>(&v[7]));
  }
  if (r.tag == "EDGE3") {  // iSAM: x y z roll pitch yaw [S over (x y z roll pitch yaw)]
    if (r.fields.size() != 8) FLEETSLAM_RETURN_IF_ERROR(f.ExpectCount(29));
    double v[27];
    FLEETSLAM_RETURN_IF_ERROR(f.Numbers(2, r.fields.size() - 2, v));
    Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Identity();
    if (r.fields.size() == 29) information = internal::FromUpperSqrt<6>(&v[6]);
    // Rotation error: g2o's vec(q) is half iSAM's angle error, so its information is 4 times larger.
    const Eigen::Matrix<double, 6, 1> d = (Eigen::Matrix<double, 6, 1>() << 1, 1, 1, 2, 2, 2).finished();
    information = d.asDiagonal() * information * d.asDiagonal();
    return AddEdge3d(r, Pose3d{{v[0], v[1], v[2]}, internal::FromRollPitchYaw(v[3], v[4], v[5])}, information);
  }
  return LineError(r.line_no, "unknown record type '" + r.tag + "'");
}

StatusOr<PoseGraphData> GraphBuilder::Finish() {
  const bool has_poses = !data_.poses_2d.empty() || !data_.poses_3d.empty();
  auto has_pose = [&](PoseGraphNodeId id) {
    return data_.dimension == 2 ? data_.poses_2d.count(id) > 0 : data_.poses_3d.count(id) > 0;
  };
  if (has_poses) {
    for (std::size_t k = 0; k < data_.num_edges(); ++k) {
      const PoseGraphNodeId a = data_.dimension == 2 ? data_.edges_2d[k].from_id : data_.edges_3d[k].from_id;
      const PoseGraphNodeId b = data_.dimension == 2 ? data_.edges_2d[k].to_id : data_.edges_3d[k].to_id;
      for (const PoseGraphNodeId id : {a, b}) {
        if (!has_pose(id))
          return LineError(edge_lines_[k], "edge names node " + std::to_string(id) + " without a vertex");
      }
    }
    for (const auto& [id, line] : fix_lines_) {
      if (!has_pose(id)) return LineError(line, "FIX names node " + std::to_string(id) + " without a vertex");
    }
  }
  if (data_.num_edges() == 0 && data_.num_poses() == 0) return InvalidArgument("no vertices and no edges");
  return std::move(data_);
}

}  // namespace

StatusOr<PoseGraphData> ParsePoseGraph(const std::string& text, PoseGraphFormat format) {
  const std::vector<Record> records = internal::Tokenize(text);
  for (const Record& r : records) {
    const bool allowed = format == PoseGraphFormat::kAuto   ? true
                         : format == PoseGraphFormat::kG2o  ? internal::IsG2oTag(r.tag)
                         : format == PoseGraphFormat::kToro ? internal::IsToroTag(r.tag)
                                                            : (internal::IsIsamTag(r.tag) || r.tag == "EDGE2");
    if (!allowed) return LineError(r.line_no, "record type '" + r.tag + "' does not belong to the requested format");
  }
  const Edge2Meaning edge2 = format == PoseGraphFormat::kToro   ? Edge2Meaning::kToro
                             : format == PoseGraphFormat::kIsam ? Edge2Meaning::kIsam
                                                                : GuessEdge2Meaning(records);
  GraphBuilder builder(edge2);
  for (const Record& r : records) FLEETSLAM_RETURN_IF_ERROR(builder.Add(r));
  return builder.Finish();
}

StatusOr<PoseGraphData> ReadPoseGraphFile(const std::string& path, PoseGraphFormat format) {
  std::ifstream in(path);
  if (!in) return NotFound("cannot open pose graph file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  StatusOr<PoseGraphData> graph = ParsePoseGraph(text.str(), format);
  if (!graph.ok()) return graph.status().WithContext(path);
  return graph;
}

}  // namespace fleetslam
