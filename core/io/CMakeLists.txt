# Map images (PNG, PGM + YAML), TUM trajectories and numeric CSV tables; libpng and yaml-cpp stay in the .cc files.
fleetslam_library(fleetslam_io
  SOURCES map_image.cc tum_trajectory.cc csv_table.cc
  DEPS fleetslam_common fleetslam_transform fleetslam_mapping)
target_link_libraries(fleetslam_io PRIVATE PNG::PNG yaml-cpp)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_io_test SOURCES map_image_test.cc tum_trajectory_test.cc rgb_image_test.cc csv_table_test.cc DEPS fleetslam_io PNG::PNG)
endif()
