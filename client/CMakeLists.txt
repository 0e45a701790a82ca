# client: the log format, the client library, and the `fleetslam` CLI (CLI11 only in cli_main.cc).
fleetslam_library(fleetslam_log SOURCES log_file.cc DEPS fleetslam_core fleetslam_proto)
fleetslam_library(fleetslam_client SOURCES fleet_client.cc DEPS fleetslam_grpc fleetslam_health_grpc fleetslam_core)
fleetslam_library(fleetslam_products SOURCES products.cc DEPS fleetslam_core nlohmann_json::nlohmann_json)

add_executable(fleetslam
  cli_main.cc
  commands/cli_util.cc
  commands/query_commands.cc
  commands/replay_command.cc
  commands/sim_command.cc
  commands/run_command.cc
  commands/eval_command.cc)
target_link_libraries(fleetslam PRIVATE fleetslam_client fleetslam_log fleetslam_products fleetslam_translate
                                        fleetslam_sim CLI11::CLI11)
target_compile_definitions(fleetslam PRIVATE FLEETSLAM_VERSION="${PROJECT_VERSION}")
fleetslam_warnings(fleetslam)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_client_test SOURCES log_file_test.cc DEPS fleetslam_log)
endif()
