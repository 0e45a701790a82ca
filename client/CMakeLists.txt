# client: the log format, the client library, and the `fleetslam` CLI (CLI11 only in cli_main.cc).
fleetslam_library(fleetslam_log SOURCES log_file.cc DEPS fleetslam_common fleetslam_proto)
fleetslam_library(fleetslam_client SOURCES fleet_client.cc DEPS fleetslam_grpc fleetslam_health_grpc fleetslam_common)
fleetslam_library(fleetslam_log_source SOURCES log_source.cc DEPS fleetslam_client fleetslam_log)
fleetslam_library(fleetslam_products SOURCES products.cc boundary_geojson.cc DEPS fleetslam_common fleetslam_mapping fleetslam_io fleetslam_geo
                  nlohmann_json::nlohmann_json)
# fleetslam run --debug-dir: pictures and tables of a pose graph.
fleetslam_library(fleetslam_debug_products SOURCES debug_products.cc DEPS fleetslam_engine fleetslam_io fleetslam_mapping)
# `fleetslam merged-view --format png`: the picture of a GetMergedViewResponse.
fleetslam_library(fleetslam_merged_view_image SOURCES merged_view_image.cc DEPS fleetslam_io fleetslam_api_translate)
# Dataset converters (proto side; the readers are in core/dataset) and the evaluations' way back from a log.
fleetslam_library(fleetslam_dataset_log SOURCES dataset/nuscenes_log.cc dataset/carmen_log.cc dataset/carmen_truth.cc
                          dataset/recorded_drive_log.cc
                  DEPS fleetslam_log fleetslam_api_translate fleetslam_dataset fleetslam_eval fleetslam_io
                       nlohmann_json::nlohmann_json)
# merges.json of a run, for `fleetslam eval merge --run` (the metric itself is core/eval/fleet_merge_metrics.h).
fleetslam_library(fleetslam_merges_file SOURCES merges_file.cc
                  DEPS fleetslam_common fleetslam_transform fleetslam_eval nlohmann_json::nlohmann_json)
# warnings.json of a run, for `fleetslam eval warnings --run`.
fleetslam_library(fleetslam_warnings_file SOURCES warnings_file.cc DEPS fleetslam_engine nlohmann_json::nlohmann_json)
# `fleetslam eval map-agreement`'s two maps from a log's scans (the metric itself is core/eval/map_agreement.h).
fleetslam_library(fleetslam_map_agreement SOURCES map_agreement_maps.cc
                  DEPS fleetslam_log fleetslam_api_translate fleetslam_eval fleetslam_mapping fleetslam_io fleetslam_sensor)

add_executable(fleetslam
  cli_main.cc
  commands/cli_util.cc
  commands/query_commands.cc
  commands/replay_command.cc
  commands/sim_command.cc
  commands/run_command.cc
  commands/eval_command.cc
  commands/eval_map_agreement.cc
  commands/eval_warnings.cc
  commands/optimize_command.cc
  commands/state_commands.cc
  commands/merges_command.cc
  commands/merged_view_command.cc
  commands/warnings_command.cc
  commands/warning_text.cc)
target_link_libraries(fleetslam PRIVATE fleetslam_client fleetslam_log fleetslam_log_source fleetslam_products fleetslam_debug_products fleetslam_api_translate fleetslam_api_state
                                        fleetslam_config fleetslam_sim fleetslam_optimization fleetslam_map_agreement fleetslam_merges_file
                                        fleetslam_merged_view_image fleetslam_warnings_file CLI11::CLI11)
target_compile_definitions(fleetslam PRIVATE FLEETSLAM_VERSION="${PROJECT_VERSION}")
fleetslam_warnings(fleetslam)
# `fleetslam dataset ...` and `fleetslam eval doppler`.
target_sources(fleetslam PRIVATE commands/dataset_command.cc)
target_link_libraries(fleetslam PRIVATE fleetslam_dataset_log)
# `fleetslam token add|revoke|list`: the server's tokens file (core/security).
target_sources(fleetslam PRIVATE commands/token_commands.cc)
target_link_libraries(fleetslam PRIVATE fleetslam_security)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_client_test SOURCES log_file_test.cc DEPS fleetslam_log)
  fleetslam_test(fleetslam_debug_products_test SOURCES debug_products_test.cc DEPS fleetslam_debug_products)
  fleetslam_test(fleetslam_dataset_log_test
    SOURCES dataset/nuscenes_log_test.cc dataset/carmen_log_test.cc dataset/carmen_truth_test.cc
            dataset/recorded_drive_log_test.cc
    DEPS fleetslam_dataset_log fleetslam_sim)
  fleetslam_test(fleetslam_merges_file_test SOURCES merges_file_test.cc DEPS fleetslam_merges_file)
  fleetslam_test(fleetslam_warnings_file_test SOURCES warnings_file_test.cc DEPS fleetslam_warnings_file)
  fleetslam_test(fleetslam_merged_view_image_test SOURCES merged_view_image_test.cc DEPS fleetslam_merged_view_image)
  fleetslam_test(fleetslam_map_agreement_test SOURCES map_agreement_maps_test.cc DEPS fleetslam_map_agreement)
endif()
