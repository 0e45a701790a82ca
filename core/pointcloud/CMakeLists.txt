# core/pointcloud: 3D point clouds made into 2D scans (seed 001 section 3.2: the synthetic LIDAR).
# PCL: only what normal estimation needs, and without VTK (BUILD-NOTES: VTK's config breaks configure).
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search features)

fleetslam_library(fleetslam_pointcloud
  SOURCES synthetic_scan.cc
  DEPS fleetslam_common fleetslam_sensor Eigen3::Eigen)
target_include_directories(fleetslam_pointcloud SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(fleetslam_pointcloud PRIVATE ${PCL_LIBRARIES})

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_pointcloud_test
    SOURCES synthetic_scan_test.cc
    DEPS fleetslam_pointcloud)
endif()
