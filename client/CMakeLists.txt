# client: the log format, the client library, and the `fleetslam` CLI (CLI11 only in cli_main.cc).
fleetslam_library(fleetslam_log SOURCES log_file.cc DEPS fleetslam_common fleetslam_proto)
fleetslam_library(fleetslam_client SOURCES fleet_client.cc DEPS fleetslam_grpc fleetslam_health_grpc fleetslam_common)
# The progress line of replay, run, dataset and sim on a terminal (progress.h).
fleetslam_library(fleetslam_progress SOURCES progress.cc DEPS Threads::Threads)
fleetslam_library(fleetslam_log_source SOURCES log_source.cc DEPS fleetslam_client fleetslam_log)
fleetslam_library(fleetslam_products SOURCES products.cc boundary_geojson.cc DEPS fleetslam_common fleetslam_mapping fleetslam_io fleetslam_geo
                  nlohmann_json::nlohmann_json)
# A GetRoadBoundaries answer's lines for GeoJSON (the CLI's boundaries and the web map).
fleetslam_library(fleetslam_boundary_proto SOURCES boundary_proto.cc DEPS fleetslam_products fleetslam_proto)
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

# `fleetslam web` (client/web/): the page (web/*.html|js|css) compiled in by cmake/embed_files.cmake, its endpoints
# over the gRPC API, the HTTP server (cpp-httplib) and the Subscribe relay to Server-Sent Events.
file(GLOB FLEETSLAM_WEB_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/*.html ${CMAKE_CURRENT_SOURCE_DIR}/web/*.js
     ${CMAKE_CURRENT_SOURCE_DIR}/web/*.css)
list(SORT FLEETSLAM_WEB_FILES)
string(REPLACE ";" "|" _web_files "${FLEETSLAM_WEB_FILES}")
set(_web_assets_cc ${CMAKE_CURRENT_BINARY_DIR}/generated/web_assets_data.cc)
add_custom_command(
  OUTPUT ${_web_assets_cc}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${_web_assets_cc} -DNAMESPACE=fleetslam::web -DFUNCTION=WebAssets
          -DFILES=${_web_files} -DBASE=${CMAKE_CURRENT_SOURCE_DIR}/web -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${FLEETSLAM_WEB_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the web map's page (client/web)" VERBATIM)
fleetslam_library(fleetslam_web_parts SOURCES web/listen_address.cc web/update_fanout.cc web/map_tiles.cc
                  DEPS fleetslam_common fleetslam_mapping fleetslam_proto nlohmann_json::nlohmann_json)
fleetslam_library(fleetslam_web
  SOURCES web/web_api.cc web/subscription_relay.cc web/web_server.cc web/web_assets.cc ${_web_assets_cc}
  DEPS fleetslam_web_parts fleetslam_client fleetslam_api_translate fleetslam_boundary_proto fleetslam_merged_view_image
       fleetslam_io PkgConfig::HTTPLIB)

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
  commands/warning_text.cc
  commands/web_command.cc)
target_link_libraries(fleetslam PRIVATE fleetslam_client fleetslam_log fleetslam_log_source fleetslam_products fleetslam_debug_products fleetslam_api_translate fleetslam_api_state
                                        fleetslam_config fleetslam_sim fleetslam_optimization fleetslam_map_agreement fleetslam_merges_file
                                        fleetslam_merged_view_image fleetslam_warnings_file fleetslam_boundary_proto fleetslam_web
                                        fleetslam_progress CLI11::CLI11)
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
  fleetslam_test(fleetslam_warnings_file_test SOURCES warnings_file_test.cc DEPS fleetslam_warnings_file fleetslam_eval)
  fleetslam_test(fleetslam_merged_view_image_test SOURCES merged_view_image_test.cc DEPS fleetslam_merged_view_image)
  fleetslam_test(fleetslam_progress_test SOURCES progress_test.cc DEPS fleetslam_progress)
  fleetslam_test(fleetslam_web_test SOURCES web/listen_address_test.cc web/update_fanout_test.cc web/map_tiles_test.cc
                 DEPS fleetslam_web_parts)
  fleetslam_test(fleetslam_map_agreement_test SOURCES map_agreement_maps_test.cc DEPS fleetslam_map_agreement)
endif()
