// The writing half of g2o_io.h.
#include <charconv>
#include <fstream>

#include "core/optimization/g2o_io.h"

namespace fleetslam {
namespace {

// Appends " <value>" in the shortest form that reads back to the same double.
void Append(std::string* out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->push_back(' ');
  out->append(buffer, result.ptr);
}

void Append(std::string* out, PoseGraphNodeId id) {
  out->push_back(' ');
  out->append(std::to_string(id));
}

template <int N>
void AppendUpperTriangle(std::string* out, const Eigen::Matrix<double, N, N>& m) {
  for (int r = 0; r < N; ++r) {
    for (int c = r; c < N; ++c) Append(out, m(r, c));
  }
}

void AppendQuaternion(std::string* out, const Eigen::Quaterniond& q) {
  Append(out, q.x());
  Append(out, q.y());
  Append(out, q.z());
  Append(out, q.w());
}

}  // namespace

std::string FormatG2o(const PoseGraphData& graph) {
  std::string out;
  if (graph.dimension == 2) {
    for (const auto& [id, T] : graph.poses_2d) {
      out += "VERTEX_SE2";
      Append(&out, id);
      Append(&out, T.x_m());
      Append(&out, T.y_m());
      Append(&out, T.yaw_rad());
      out += '\n';
    }
    for (const PoseGraphEdge2d& e : graph.edges_2d) {
      out += "EDGE_SE2";
      Append(&out, e.from_id);
      Append(&out, e.to_id);
      Append(&out, e.T_from_to.x_m());
      Append(&out, e.T_from_to.y_m());
      Append(&out, e.T_from_to.yaw_rad());
      AppendUpperTriangle<3>(&out, e.information);
      out += '\n';
    }
  } else {
    for (const auto& [id, T] : graph.poses_3d) {
      out += "VERTEX_SE3:QUAT";
      Append(&out, id);
      for (int k = 0; k < 3; ++k) Append(&out, T.translation_m[k]);
      AppendQuaternion(&out, T.rotation);
      out += '\n';
    }
    for (const PoseGraphEdge3d& e : graph.edges_3d) {
      out += "EDGE_SE3:QUAT";
      Append(&out, e.from_id);
      Append(&out, e.to_id);
      for (int k = 0; k < 3; ++k) Append(&out, e.T_from_to.translation_m[k]);
      AppendQuaternion(&out, e.T_from_to.rotation);
      AppendUpperTriangle<6>(&out, e.information);
      out += '\n';
    }
  }
  for (const PoseGraphNodeId id : graph.fixed_ids) {
    out += "FIX";
    Append(&out, id);
    out += '\n';
  }
  return out;
}

Status WriteG2oFile(const std::string& path, const PoseGraphData& graph) {
  std::ofstream file(path, std::ios::trunc);
  if (!file) return Unavailable("cannot open '" + path + "' for writing");
  file << FormatG2o(graph);
  file.flush();
  if (!file) return Unavailable("writing '" + path + "' failed");
  return Status::Ok();
}

}  // namespace fleetslam
