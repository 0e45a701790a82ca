# End-to-end tests: the real fleetslam-server on a loopback port, driven by the real fleetslam CLI and by
# a raw gRPC client for the malformed-input corpus.
add_library(fleetslam_test_support STATIC server_process.cc)
target_include_directories(fleetslam_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(fleetslam_test_support PUBLIC
  FLEETSLAM_SERVER_BIN="$<TARGET_FILE:fleetslam-server>" FLEETSLAM_CLI_BIN="$<TARGET_FILE:fleetslam>")
# message_json.h (header-only): CLI --json output parsed back into API messages.
target_link_libraries(fleetslam_test_support PUBLIC protobuf::libprotobuf GTest::gtest nlohmann_json::nlohmann_json)
fleetslam_warnings(fleetslam_test_support)

fleetslam_test(fleetslam_e2e_test
  SOURCES e2e_replay_test.cc e2e_malformed_test.cc e2e_subscribe_test.cc e2e_boundaries_test.cc e2e_octomap_test.cc
          e2e_pose_graph_test.cc e2e_state_test.cc e2e_boundary_eval_test.cc e2e_metrics_test.cc
          e2e_warnings_test.cc e2e_log_format_test.cc e2e_progress_test.cc e2e_many_streams_test.cc
  DEPS fleetslam_test_support fleetslam_client fleetslam_log fleetslam_api_translate fleetslam_config fleetslam_sim
       nlohmann_json::nlohmann_json PNG::PNG octomap
  LABELS e2e)
add_dependencies(fleetslam_e2e_test fleetslam-server fleetslam)

# Transport security and roles (docs/security.md): mutual TLS with scripts/dev-certs.sh certificates, tokens.
fleetslam_test(fleetslam_e2e_security_test
  SOURCES e2e_security_test.cc
  DEPS fleetslam_test_support fleetslam_client fleetslam_api_translate fleetslam_sim nlohmann_json::nlohmann_json
  LABELS e2e)
add_dependencies(fleetslam_e2e_security_test fleetslam-server fleetslam)

# Durable ingest: SIGKILL at random moments while two cars stream (FLEETSLAM_CRASH_ROUNDS, bench/crash.sh),
# and the store's faults (full, unwritable) as a client meets them.
fleetslam_test(fleetslam_e2e_crash_test
  SOURCES e2e_crash_test.cc e2e_store_faults_test.cc
  DEPS fleetslam_test_support fleetslam_client fleetslam_log_source nlohmann_json::nlohmann_json
  LABELS e2e)
add_dependencies(fleetslam_e2e_crash_test fleetslam-server fleetslam)

# The real nuScenes extract (../shared/data) through dataset nuscenes, eval doppler, replay and run; skips
# when the data are absent, fails under CI=true (core/common/testing/shared_data.h).
fleetslam_test(fleetslam_e2e_nuscenes_test
  SOURCES e2e_nuscenes_test.cc
  DEPS fleetslam_test_support fleetslam_dataset fleetslam_io fleetslam_proto nlohmann_json::nlohmann_json
  LABELS e2e)
add_dependencies(fleetslam_e2e_nuscenes_test fleetslam-server fleetslam)

# The CARMEN Intel log (../shared/data) through dataset carmen, run (laser profile) and eval trajectory; skips
# when the data are absent, fails under CI=true.
fleetslam_test(fleetslam_e2e_carmen_test
  SOURCES e2e_carmen_test.cc
  DEPS fleetslam_test_support fleetslam_common nlohmann_json::nlohmann_json
  LABELS slow)
add_dependencies(fleetslam_e2e_carmen_test fleetslam)

# Whole radar drives (../shared/data: nuScenes sweeps, RadarScenes 105) through dataset, run and eval
# trajectory (docs/radar-frontend.md); slow, as above.
fleetslam_test(fleetslam_e2e_radar_drives_test
  SOURCES e2e_radar_drives_test.cc
  DEPS fleetslam_test_support fleetslam_common nlohmann_json::nlohmann_json
  LABELS slow)
add_dependencies(fleetslam_e2e_radar_drives_test fleetslam)
# Merging vehicles without a shared frame on the Intel log split in two (docs/fleet.md); slow, as above.
fleetslam_test(fleetslam_e2e_fleet_merge_test
  SOURCES e2e_fleet_merge_test.cc
  DEPS fleetslam_test_support fleetslam_common nlohmann_json::nlohmann_json
  LABELS slow)
add_dependencies(fleetslam_e2e_fleet_merge_test fleetslam)

# GetMergedView on the real engine with simulated vehicles (no server): a car hidden behind a truck, seen by
# the follower through the truck (core/engine/merged_view.h).
fleetslam_test(fleetslam_merged_view_fleet_test SOURCES merged_view_fleet_test.cc DEPS fleetslam_engine fleetslam_sim)

# The Python client (client/python, docs/clients.md) and the C++ client stream the same simulated drive into
# two fresh servers: same seqs, same trajectories and map; and the example draws its PNG. Exit 77 = skipped
# when FLEETSLAM_PYTHON cannot import python3-grpcio (never under CI=true).
add_test(NAME fleetslam_e2e_python_client_test
         COMMAND ${FLEETSLAM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/e2e_python_client_test.py
                 --server-bin $<TARGET_FILE:fleetslam-server> --cli-bin $<TARGET_FILE:fleetslam>)
set_tests_properties(fleetslam_e2e_python_client_test PROPERTIES
  LABELS e2e SKIP_RETURN_CODE 77 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TIMEOUT 600
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")

# The live web map in a real browser (docs/clients.md): a server, `fleetslam web`, a drive replayed while Debian's
# headless chromium shows the page (DevTools protocol, python3-websocket); the screenshot is left in
# build/tests/web_map.png. Exit 77 = skipped without chromium or python3-websocket (never under CI=true).
add_test(NAME fleetslam_e2e_web_map_test
         COMMAND ${FLEETSLAM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/e2e_web_map_test.py
                 --server-bin $<TARGET_FILE:fleetslam-server> --cli-bin $<TARGET_FILE:fleetslam>
                 --screenshot ${CMAKE_CURRENT_BINARY_DIR}/web_map.png)
set_tests_properties(fleetslam_e2e_web_map_test PROPERTIES
  LABELS e2e SKIP_RETURN_CODE 77 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TIMEOUT 300
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
