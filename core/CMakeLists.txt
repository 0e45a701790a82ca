# core: every algorithm of fleetslam. No gRPC and no protobuf here (server/ and client/ translate).
fleetslam_library(fleetslam_core
  SOURCES
    common/status.cc
    common/identifier.cc
    common/option_checks.cc
    transform/rigid_alignment.cc
    sensor/sensor_data.cc
    sensor/rig.cc
    sensor/message_validation.cc
    mapping/probability_grid.cc
    mapping/ray_insertion.cc
    mapping/live_grid.cc
    mapping/submap_2d.cc
    mapping/grid_raster.cc
    mapping/octo_map_3d.cc
    io/map_image.cc
    io/tum_trajectory.cc
    runtime/thread_pool.cc
    geo/local_enu.cc
    eval/trajectory_metrics.cc
    eval/map_metrics.cc
    eval/boundary_metrics.cc
  DEPS Eigen3::Eigen yaml-cpp PNG::PNG Threads::Threads ${GeographicLib_LIBRARIES} octomap octomath)
target_include_directories(fleetslam_core SYSTEM PUBLIC ${GeographicLib_INCLUDE_DIRS})

# Modules still being developed build only when named here (e.g. -DFLEETSLAM_STAGED_MODULES="optimization");
# once reviewed they are added to the list below for good.
set(FLEETSLAM_STAGED_MODULES "" CACHE STRING "core modules under development to build as well")
foreach(module radar ekf boundaries engine config dataset optimization scan_matching ${FLEETSLAM_STAGED_MODULES})
  add_subdirectory(${module})
endforeach()

if(FLEETSLAM_BUILD_TESTS)
  # Unit tests sit beside the code they test: <component>_test.cc.
  fleetslam_test(fleetslam_core_test
    SOURCES
      common/status_test.cc
      common/option_checks_test.cc
      common/identifier_test.cc
      common/testing/shared_data_test.cc
      transform/rigid2_test.cc
      transform/rigid_alignment_test.cc
      sensor/rig_test.cc
      sensor/message_validation_test.cc
      mapping/probability_grid_test.cc
      mapping/ray_insertion_test.cc
      mapping/live_grid_test.cc
      mapping/submap_2d_test.cc
      mapping/grid_raster_test.cc
      mapping/octo_map_3d_test.cc
      io/map_image_test.cc
      io/tum_trajectory_test.cc
      runtime/thread_pool_test.cc
      geo/local_enu_test.cc
      eval/trajectory_metrics_test.cc
      eval/map_metrics_test.cc
      eval/boundary_metrics_test.cc
      eval/merge_metrics_test.cc
    DEPS fleetslam_core)
endif()
