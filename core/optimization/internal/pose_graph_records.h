// Line records of pose graph text files and the numeric conversions that g2o_io.cc needs (see g2o_io.h
// for the formats). Internal to core/optimization.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/optimization/pose_graph_data.h"

namespace fleetslam {
namespace internal {

// One non-empty, non-comment line split at whitespace.
struct Record {
  int line_no = 0;
  std::string tag;
  std::vector<std::string> fields;  // after the tag
};

std::vector<Record> Tokenize(const std::string& text);
Status LineError(int line_no, const std::string& message);

bool IsIsamTag(const std::string& tag);
bool IsToroTag(const std::string& tag);
bool IsG2oTag(const std::string& tag);

// Reads one record's fields; every failure is INVALID_ARGUMENT naming the line, tag and field.
class FieldReader {
 public:
  explicit FieldReader(const Record& r) : r_(r) {}
  Status ExpectCount(std::size_t n) const;
  Status Id(std::size_t i, PoseGraphNodeId* out) const;  // an integer
  Status Number(std::size_t i, double* out) const;       // a finite double
  Status Numbers(std::size_t first, std::size_t count, double* out) const;

 private:
  const Record& r_;
};

// Symmetric matrix from its upper triangle, row-major (g2o information).
template <int N>
Eigen::Matrix<double, N, N> FromUpperTriangle(const double* v) {
  Eigen::Matrix<double, N, N> m;
  for (int r = 0, k = 0; r < N; ++r) {
    for (int c = r; c < N; ++c, ++k) m(r, c) = m(c, r) = v[k];
  }
  return m;
}

// S^T S for an upper-triangular square root S given row-major (iSAM square-root information).
template <int N>
Eigen::Matrix<double, N, N> FromUpperSqrt(const double* v) {
  Eigen::Matrix<double, N, N> s = Eigen::Matrix<double, N, N>::Zero();
  for (int r = 0, k = 0; r < N; ++r) {
    for (int c = r; c < N; ++c, ++k) s(r, c) = v[k];
  }
  return s.transpose() * s;
}

// TORO's order: Ixx Ixy Iyy Itt Ixt Iyt.
Eigen::Matrix3d ToroInformation(const double* v);

// Rz(yaw) Ry(pitch) Rx(roll), iSAM's Pose3d convention.
Eigen::Quaterniond FromRollPitchYaw(double roll, double pitch, double yaw);

}  // namespace internal
}  // namespace fleetslam
