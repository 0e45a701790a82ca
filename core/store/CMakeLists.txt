# The durable store behind the server's acknowledgements: the DurableStore interface, its SQLite backend and
# the group committer. testing/: the backend-independent contract suite every backend's test instantiates.
fleetslam_library(fleetslam_store SOURCES sqlite_store.cc group_commit.cc DEPS fleetslam_common Threads::Threads)
# Debian libsqlite3-dev and zlib1g-dev; only the .cc files include them.
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)
target_link_libraries(fleetslam_store PRIVATE SQLite::SQLite3 ZLIB::ZLIB)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_store_test
    SOURCES
      testing/store_contract.cc
      sqlite_store_test.cc
      group_commit_test.cc
    DEPS fleetslam_store SQLite::SQLite3)
endif()
