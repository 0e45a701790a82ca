# WGS84 <-> local ENU; GeographicLib's headers stay in local_enu.cc.
fleetslam_library(fleetslam_geo SOURCES local_enu.cc DEPS fleetslam_common Eigen3::Eigen)
target_link_libraries(fleetslam_geo PRIVATE ${GeographicLib_LIBRARIES})
target_include_directories(fleetslam_geo SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIRS})

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_geo_test SOURCES local_enu_test.cc DEPS fleetslam_geo)
endif()
