# Rigid transforms: Rigid2 (header-only) and the least-squares alignment of point sets.
fleetslam_library(fleetslam_transform SOURCES rigid_alignment.cc DEPS fleetslam_common Eigen3::Eigen)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_transform_test SOURCES rigid2_test.cc rigid_alignment_test.cc DEPS fleetslam_transform)
endif()
