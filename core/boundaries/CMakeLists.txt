# Road boundaries (seed 000 sections 3.2-3.3, seed 002 sections 3.2, 4.4 and 5): edge map, modified RANSAC,
# Dempster-Shafer evidence, Kalman tracking along the vehicle's path.
fleetslam_library(fleetslam_boundaries
  SOURCES
    dempster_shafer.cc
    line_kalman.cc
    path_frame.cc
    band_ransac.cc
    edge_map.cc
    road_boundary_tracker.cc
    boundary_map.cc
  DEPS fleetslam_mapping fleetslam_io Eigen3::Eigen)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_boundaries_test
    SOURCES
      dempster_shafer_test.cc
      line_kalman_test.cc
      path_frame_test.cc
      band_ransac_test.cc
      edge_map_test.cc
      road_boundary_tracker_test.cc
      boundary_map_test.cc
    DEPS fleetslam_boundaries)
endif()
