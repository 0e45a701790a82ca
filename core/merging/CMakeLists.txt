# core/merging: merging a vehicle without a shared frame into a map (seed 001 section 4.2): global place
# recognition by branch and bound, ICP (PCL) and CSM refinement, verification across attempts. docs/fleet.md.
# PCL: only the components ICP needs, and without VTK (BUILD-NOTES: VTK's config breaks configure).
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search registration)

fleetslam_library(fleetslam_merging
  SOURCES submap_points.cc icp_2d.cc map_merge_search.cc
  DEPS fleetslam_common fleetslam_transform fleetslam_mapping fleetslam_scan_matching Eigen3::Eigen)
target_include_directories(fleetslam_merging SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(fleetslam_merging PRIVATE ${PCL_LIBRARIES})
# GCC 12 in Release warns falsely (-Warray-bounds) in Eigen's Umeyama code through PCL's registration headers.
set_source_files_properties(icp_2d.cc PROPERTIES COMPILE_OPTIONS "-Wno-array-bounds")

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_merging_test
    SOURCES map_merge_search_test.cc
    DEPS fleetslam_merging)
endif()
