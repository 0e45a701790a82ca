# core/scan_matching: correlative (exhaustive, two-level), branch-and-bound and Ceres scan matching against
# occupancy grids, and loop-closure verification. docs/scan-matching.md describes the algorithms.
find_package(Ceres REQUIRED CONFIG)

fleetslam_library(fleetslam_scan_matching
  SOURCES
    scan_point_cloud.cc
    scan_match_grid.cc
    internal/correlative_search.cc
    correlative_scan_matcher.cc
    fast_correlative_scan_matcher.cc
    ceres_scan_matcher.cc
    loop_closure.cc
  DEPS fleetslam_common fleetslam_transform fleetslam_mapping fleetslam_optimization Eigen3::Eigen Ceres::ceres)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_scan_matching_test
    SOURCES
      scan_match_grid_test.cc
      correlative_search_test.cc
      correlative_scan_matcher_test.cc
      fast_correlative_scan_matcher_test.cc
      scan_match_costs_2d_test.cc
      ceres_scan_matcher_test.cc
      scan_match_factor_test.cc
      loop_closure_test.cc
    DEPS fleetslam_scan_matching)
endif()
