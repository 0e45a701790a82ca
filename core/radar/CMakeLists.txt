# Radar front end: validity filtering, Doppler ego-velocity, static / dynamic split, DBSCAN, object tracking.
# nanoflann (Debian libnanoflann-dev, header-only) provides the KD-tree of the DBSCAN; only dbscan.cc uses it.
find_package(nanoflann CONFIG REQUIRED)

fleetslam_library(fleetslam_radar
  SOURCES
    ars408.cc
    detection_filter.cc
    doppler.cc
    ego_velocity.cc
    dbscan.cc
    object_tracker.cc
    radar_frontend.cc
  DEPS fleetslam_common fleetslam_transform fleetslam_sensor Eigen3::Eigen)
target_link_libraries(fleetslam_radar PRIVATE nanoflann::nanoflann)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_radar_test
    SOURCES
      ars408_test.cc
      detection_filter_test.cc
      doppler_test.cc
      ego_velocity_test.cc
      dbscan_test.cc
      object_tracker_test.cc
      radar_frontend_test.cc
    DEPS fleetslam_radar)
endif()
