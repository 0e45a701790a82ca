// Line candidates for one boundary in one segment of the path frame: the modified RANSAC of seed 000
// section 3.3, Algorithm 2.
//
// - Points come from the edge map (core/boundaries/edge_map.h) inside a region of interest: the segment's
//   arc-length interval and one side's lateral interval (seed 000 uses the left / right bottom quarters).
// - Candidate lines pass through pairs of points from the ROI; pairs whose slope relative to the path exceeds
//   max_slope are abandoned. Radar evidence is sparse (a delineator post per 50 m), so each point also
//   proposes the line through it with the expected slope (the tracked one, or parallel to the path).
// - The score is the band-template accumulation: the number of edge points inside the band of width
//   band_width_m around the line, counted per column of a rasterised ROI with prefix sums, not by point-to-line
//   distances.
// - The top-scoring lines above min_score are kept (distinct ones: non-maximum suppression over the band).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace fleetslam {

struct BandRansacOptions {
  double cell_m = 0.2;         // raster of the ROI (the edge map's resolution)
  double band_width_m = 0.6;   // delta
  double max_slope = 0.18;     // |dd/ds|, about 10 degrees
  int max_pairs = 300;         // pairs sampled (all of them when there are fewer)
  int max_candidates = 4;
  double min_score = 2.0;      // Thre2, in edge points
  double coverage_bin_m = 1.0; // coverage: fraction of these bins along the segment with an inlier
  uint32_t seed = 1;

  bool IsValid(std::string* error) const;
};

struct LineCandidate {
  double a = 0.0, b = 0.0;  // d = a s + b
  int score = 0;            // edge points in the band
  double coverage = 0.0;    // [0, 1]
  std::vector<Eigen::Vector2d> inliers;  // (s, d)
};

// `points_sd`: edge points (s, d) already restricted to the ROI [s0, s1) x [d0, d1]. Best first.
std::vector<LineCandidate> FindLineCandidates(const std::vector<Eigen::Vector2d>& points_sd, double s0, double s1,
                                              double d0, double d1, double expected_slope,
                                              const BandRansacOptions& options);

}  // namespace fleetslam
