# tools: the fleet simulator (and, later, dataset converters and the evaluator).
fleetslam_library(fleetslam_sim
  SOURCES
    sim/path.cc sim/speed_profile.cc sim/route.cc sim/world.cc sim/road_network.cc sim/radar_model.cc
    sim/simulator.cc sim/lidar_model.cc sim/default_rig.cc sim/truth.cc
    sim/scenarios/scenario_params.cc sim/scenarios/builders.cc sim/scenarios/registry.cc
    sim/scenarios/demo_loop.cc sim/scenarios/parking_lot.cc sim/scenarios/urban_loop.cc sim/scenarios/highway.cc
    sim/scenarios/rural_bends.cc sim/scenarios/convoy.cc sim/scenarios/crossing.cc
    sim/scenarios/ccrb.cc
  DEPS fleetslam_common fleetslam_transform fleetslam_sensor fleetslam_io fleetslam_geo fleetslam_eval
       nlohmann_json::nlohmann_json)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_sim_test
    SOURCES sim/simulator_test.cc sim/path_test.cc sim/radar_model_test.cc sim/lidar_model_test.cc sim/scenarios_test.cc
    DEPS fleetslam_sim fleetslam_config fleetslam_log fleetslam_api_translate)
endif()
