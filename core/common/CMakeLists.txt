# Status, identifiers and the options' range checks; math.h, time.h and mutex.h (lock annotations) are header-only; testing/: test helpers.
fleetslam_library(fleetslam_common SOURCES status.cc identifier.cc option_checks.cc duration_histogram.cc)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_common_test SOURCES status_test.cc option_checks_test.cc identifier_test.cc testing/shared_data_test.cc
                 duration_histogram_test.cc
                 DEPS fleetslam_common)
endif()
