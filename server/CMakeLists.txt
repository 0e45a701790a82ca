# server: the gRPC layer. It translates with the API's library (api/), which the CLI and tools share.
# Prometheus is the server's only: server/metrics.h (prometheus-cpp::core) and the exposer in server_main.cc (pull).
fleetslam_library(fleetslam_service
  SOURCES access_guard.cc fleetslam_service.cc ingest_reactor.cc metrics.cc stream_waiter.cc subscribe_reactor.cc
  DEPS fleetslam_api_translate fleetslam_api_state fleetslam_api_durable fleetslam_config fleetslam_security fleetslam_grpc
       spdlog::spdlog prometheus-cpp::core)
target_compile_definitions(fleetslam_service PRIVATE FLEETSLAM_VERSION="${PROJECT_VERSION}")

# server.log_format: the log's text or JSON lines (json_log_formatter.h).
fleetslam_library(fleetslam_server_log SOURCES json_log_formatter.cc DEPS spdlog::spdlog nlohmann_json::nlohmann_json)

add_executable(fleetslam-server server_main.cc)
target_link_libraries(fleetslam-server PRIVATE fleetslam_service fleetslam_server_log gRPC::grpc++_reflection CLI11::CLI11 prometheus-cpp::pull)
target_compile_definitions(fleetslam-server PRIVATE FLEETSLAM_VERSION="${PROJECT_VERSION}")
fleetslam_warnings(fleetslam-server)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_service_test SOURCES fleetslam_service_test.cc access_guard_test.cc DEPS fleetslam_service)
  target_compile_definitions(fleetslam_service_test PRIVATE FLEETSLAM_VERSION="${PROJECT_VERSION}")
  fleetslam_test(fleetslam_server_log_test SOURCES json_log_formatter_test.cc DEPS fleetslam_server_log)
  fleetslam_test(fleetslam_metrics_test SOURCES metrics_test.cc DEPS fleetslam_service)
  fleetslam_test(fleetslam_stream_waiter_test SOURCES stream_waiter_test.cc DEPS fleetslam_service)
endif()
