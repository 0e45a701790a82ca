#include "core/optimization/internal/pose_graph_records.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace fleetslam {
namespace internal {

std::vector<Record> Tokenize(const std::string& text) {
  std::vector<Record> records;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream tokens(line);
    Record r;
    r.line_no = line_no;
    if (!(tokens >> r.tag) || r.tag[0] == '#') continue;
    for (std::string field; tokens >> field;) r.fields.push_back(field);
    records.push_back(std::move(r));
  }
  return records;
}

Status LineError(int line_no, const std::string& message) {
  return InvalidArgument("line " + std::to_string(line_no) + ": " + message);
}

bool IsIsamTag(const std::string& tag) {
  return tag == "ODOMETRY" || tag == "Constraint2" || tag == "LANDMARK" || tag == "EDGE3";
}
bool IsToroTag(const std::string& tag) { return tag == "VERTEX2" || tag == "EDGE2"; }
bool IsG2oTag(const std::string& tag) {
  return tag == "VERTEX_SE2" || tag == "EDGE_SE2" || tag == "VERTEX_SE3:QUAT" || tag == "EDGE_SE3:QUAT" || tag == "FIX";
}

Status FieldReader::ExpectCount(std::size_t n) const {
  if (r_.fields.size() == n) return Status::Ok();
  return LineError(r_.line_no,
                   r_.tag + " expects " + std::to_string(n) + " values, got " + std::to_string(r_.fields.size()));
}

Status FieldReader::Id(std::size_t i, PoseGraphNodeId* out) const {
  const std::string& s = r_.fields[i];
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  if (ec != std::errc() || end != s.data() + s.size()) {
    return LineError(r_.line_no, r_.tag + " field " + std::to_string(i + 1) + " '" + s + "' is not an integer id");
  }
  return Status::Ok();
}

Status FieldReader::Number(std::size_t i, double* out) const {
  const std::string& s = r_.fields[i];
  char* end = nullptr;
  *out = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(*out)) {
    return LineError(r_.line_no, r_.tag + " field " + std::to_string(i + 1) + " '" + s + "' is not a finite number");
  }
  return Status::Ok();
}

Status FieldReader::Numbers(std::size_t first, std::size_t count, double* out) const {
  for (std::size_t k = 0; k < count; ++k) FLEETSLAM_RETURN_IF_ERROR(Number(first + k, &out[k]));
  return Status::Ok();
}

Eigen::Matrix3d ToroInformation(const double* v) {
  Eigen::Matrix3d m;
  m << v[0], v[1], v[4], v[1], v[2], v[5], v[4], v[5], v[3];
  return m;
}

Eigen::Quaterniond FromRollPitchYaw(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

}  // namespace internal
}  // namespace fleetslam
