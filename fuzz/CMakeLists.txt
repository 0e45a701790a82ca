# libFuzzer harnesses for the parsers of outside input (FLEETSLAM_FUZZ, cmake/FleetslamFuzz.cmake); bench/fuzz.sh
# builds and runs them, fuzz/corpus/<name>/ holds each one's seeds. Binaries: build-fuzz/bin/<name>_fuzzer.

# fleetslam_fuzzer(name DEPS ...): fuzz/<name>_fuzzer.cc linked with libFuzzer's main.
function(fleetslam_fuzzer name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  add_executable(${name}_fuzzer ${name}_fuzzer.cc)
  target_link_libraries(${name}_fuzzer PRIVATE ${ARG_DEPS})
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer,${FLEETSLAM_FUZZ_SANITIZERS})
  fleetslam_warnings(${name}_fuzzer)
  set_property(GLOBAL APPEND PROPERTY FLEETSLAM_FUZZERS ${name}_fuzzer)
endfunction()

fleetslam_fuzzer(ingest_request DEPS fleetslam_api_translate)
fleetslam_fuzzer(log_file DEPS fleetslam_log fleetslam_api_translate)
fleetslam_fuzzer(state_file DEPS fleetslam_api_state)
fleetslam_fuzzer(pose_graph DEPS fleetslam_optimization)
fleetslam_fuzzer(carmen_log DEPS fleetslam_dataset)
fleetslam_fuzzer(nuscenes_pcd DEPS fleetslam_dataset fleetslam_api_translate)
fleetslam_fuzzer(nuscenes_tables DEPS fleetslam_dataset)
fleetslam_fuzzer(vehicle_config DEPS fleetslam_config fleetslam_api_translate)
fleetslam_fuzzer(server_config DEPS fleetslam_config)

# `ninja fuzzers`: every harness and nothing else.
get_property(_fuzzers GLOBAL PROPERTY FLEETSLAM_FUZZERS)
add_custom_target(fuzzers DEPENDS ${_fuzzers})
