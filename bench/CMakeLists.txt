# Google Benchmark programs (not tests: they never run in ctest and never fail CI on timing).
# Results and how to reproduce them: docs/performance.md.
function(fleetslam_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  fleetslam_warnings(${name})
endfunction()

fleetslam_benchmark(mapping_bench SOURCES mapping_bench.cc DEPS fleetslam_mapping)
fleetslam_benchmark(engine_bench SOURCES engine_bench.cc DEPS fleetslam_engine fleetslam_sim)
fleetslam_benchmark(frontend_bench SOURCES frontend_bench.cc DEPS fleetslam_dataset fleetslam_ekf fleetslam_radar)
fleetslam_benchmark(doppler_eval_bench SOURCES doppler_eval_bench.cc DEPS fleetslam_dataset)
fleetslam_benchmark(optimization_bench SOURCES optimization_bench.cc DEPS fleetslam_optimization)
fleetslam_benchmark(scan_matching_bench SOURCES scan_matching_bench.cc DEPS fleetslam_scan_matching)
fleetslam_benchmark(boundaries_bench SOURCES boundaries_bench.cc DEPS fleetslam_boundaries)
fleetslam_benchmark(merged_view_bench SOURCES merged_view_bench.cc DEPS fleetslam_engine fleetslam_sim)
fleetslam_benchmark(synthetic_scan_bench SOURCES synthetic_scan_bench.cc DEPS fleetslam_pointcloud fleetslam_sim)
