# Generated protobuf messages (fleetslam_proto, no gRPC) and gRPC services (fleetslam_grpc).
# core/ may use neither; server/ and client/ translate between these messages and core types.
set(FLEETSLAM_PROTOS
  fleetslam/v1/geometry.proto
  fleetslam/v1/sensors.proto
  fleetslam/v1/vehicle.proto
  fleetslam/v1/map.proto
  fleetslam/v1/log.proto
  fleetslam/v1/state.proto
  fleetslam/v1/service.proto)

add_library(fleetslam_proto STATIC ${FLEETSLAM_PROTOS})
target_link_libraries(fleetslam_proto PUBLIC protobuf::libprotobuf)
target_include_directories(fleetslam_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET fleetslam_proto LANGUAGE cpp
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})

add_library(fleetslam_grpc STATIC fleetslam/v1/service.proto)
target_link_libraries(fleetslam_grpc PUBLIC fleetslam_proto gRPC::grpc++)
target_include_directories(fleetslam_grpc PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET fleetslam_grpc LANGUAGE grpc
                  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
                  PLUGIN "protoc-gen-grpc=\$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})

# Client side of the standard gRPC health checking protocol.
add_library(fleetslam_health_grpc STATIC grpc/health/v1/health.proto)
target_link_libraries(fleetslam_health_grpc PUBLIC gRPC::grpc++)
target_include_directories(fleetslam_health_grpc PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET fleetslam_health_grpc LANGUAGE cpp
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR} PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET fleetslam_health_grpc LANGUAGE grpc
                  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
                  PLUGIN "protoc-gen-grpc=\$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR} PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
