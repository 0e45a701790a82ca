# The worker thread pool.
fleetslam_library(fleetslam_runtime SOURCES thread_pool.cc DEPS fleetslam_common Threads::Threads)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_runtime_test SOURCES thread_pool_test.cc DEPS fleetslam_runtime)
endif()
