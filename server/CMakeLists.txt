# server: the gRPC layer. translate (protobuf only) is shared with the CLI's offline runner and tools.
fleetslam_library(fleetslam_translate SOURCES translate.cc DEPS fleetslam_engine fleetslam_proto)

fleetslam_library(fleetslam_state SOURCES state_file.cc DEPS fleetslam_translate)

fleetslam_library(fleetslam_service
  SOURCES fleetslam_service.cc ingest_handler.cc subscribe_handler.cc
  DEPS fleetslam_translate fleetslam_state fleetslam_config fleetslam_grpc spdlog::spdlog)
target_compile_definitions(fleetslam_service PRIVATE FLEETSLAM_VERSION="${PROJECT_VERSION}")

add_executable(fleetslam-server server_main.cc)
target_link_libraries(fleetslam-server PRIVATE fleetslam_service gRPC::grpc++_reflection CLI11::CLI11)
target_compile_definitions(fleetslam-server PRIVATE FLEETSLAM_VERSION="${PROJECT_VERSION}")
fleetslam_warnings(fleetslam-server)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_server_test SOURCES translate_test.cc state_file_test.cc DEPS fleetslam_translate fleetslam_state)
  fleetslam_test(fleetslam_service_test SOURCES fleetslam_service_test.cc DEPS fleetslam_service)
  target_compile_definitions(fleetslam_service_test PRIVATE FLEETSLAM_VERSION="${PROJECT_VERSION}")
endif()
