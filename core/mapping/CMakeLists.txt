# Occupancy grids, ray insertion, the live grid, submaps, rasterising and the 3D OctoMap (OctoMap's headers
# stay in octo_map_3d.cc, so OctoMap is a private dependency).
fleetslam_library(fleetslam_mapping
  SOURCES
    probability_grid.cc
    ray_insertion.cc
    live_grid.cc
    submap_2d.cc
    grid_raster.cc
    octo_map_3d.cc
  DEPS fleetslam_common fleetslam_transform Eigen3::Eigen)
target_link_libraries(fleetslam_mapping PRIVATE octomap octomath)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_mapping_test
    SOURCES
      probability_grid_test.cc
      ray_insertion_test.cc
      live_grid_test.cc
      submap_2d_test.cc
      grid_raster_test.cc
      octo_map_3d_test.cc
    DEPS fleetslam_mapping octomap octomath)
endif()
