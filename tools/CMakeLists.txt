# tools: the fleet simulator (and, later, dataset converters and the evaluator).
fleetslam_library(fleetslam_sim
  SOURCES sim/path.cc sim/world.cc sim/simulator.cc sim/scenarios.cc sim/default_rig.cc sim/truth.cc
  DEPS fleetslam_core nlohmann_json::nlohmann_json)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_sim_test SOURCES sim/simulator_test.cc DEPS fleetslam_sim)
endif()
