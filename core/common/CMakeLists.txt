# Status and identifiers; math.h, time.h and mutex.h (lock annotations) are header-only; testing/: test helpers.
fleetslam_library(fleetslam_common SOURCES status.cc identifier.cc)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_common_test SOURCES status_test.cc identifier_test.cc testing/shared_data_test.cc
                 DEPS fleetslam_common)
endif()
