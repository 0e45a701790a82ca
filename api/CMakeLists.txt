# api: the fleetslam.v1 API's library, protobuf only (no gRPC). The server, the CLI (its offline runner and
# dataset converters) and the tools share it: translation between the API's messages and core types, and the
# saved state as a file.
fleetslam_library(fleetslam_api_translate SOURCES translate.cc DEPS fleetslam_engine fleetslam_proto)

fleetslam_library(fleetslam_api_state SOURCES state_file.cc DEPS fleetslam_api_translate)

# Durable ingest: the records the server logs to the durable store (core/store), checkpoints, recovery.
fleetslam_library(fleetslam_api_durable SOURCES durable_ingest.cc recovery.cc
                  DEPS fleetslam_api_state fleetslam_store spdlog::spdlog)
target_compile_definitions(fleetslam_api_durable PRIVATE FLEETSLAM_VERSION="${PROJECT_VERSION}")

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_api_test SOURCES translate_test.cc state_file_test.cc durable_ingest_test.cc
                 DEPS fleetslam_api_translate fleetslam_api_state fleetslam_api_durable)
endif()
