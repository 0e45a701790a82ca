# Strict YAML configuration: config/server.yaml (server and engine) and vehicle descriptions.
fleetslam_library(fleetslam_config
  SOURCES
    yaml_section.cc
    server_config.cc
    trajectory_config.cc
    vehicle_config.cc
  DEPS fleetslam_engine fleetslam_security yaml-cpp)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_config_test
    SOURCES
      server_config_test.cc
      vehicle_config_test.cc
    DEPS fleetslam_config)
endif()
