# SPDX-License-Identifier: Apache-2.0
# protobuf_generate names its outputs relative to this folder, so generated includes read
# "adom/v1/scene.pb.h" (see TOOLCHAIN-NOTES).
set(ADOM_PROTOS
  adom/v1/scene.proto
  adom/v1/results.proto
  adom/v1/experiment.proto
  adom/v1/rig.proto
)
add_library(adom_proto STATIC ${ADOM_PROTOS})
protobuf_generate(TARGET adom_proto LANGUAGE cpp)
target_include_directories(adom_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(adom_proto PUBLIC protobuf::libprotobuf)
set_target_properties(adom_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The service: its messages and its gRPC stubs, for the server, the client and their tests only.
add_library(adom_grpc STATIC adom/v1/pile_service.proto)
protobuf_generate(TARGET adom_grpc LANGUAGE cpp)
protobuf_generate(TARGET adom_grpc LANGUAGE grpc GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
                  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>")
target_link_libraries(adom_grpc PUBLIC adom_proto gRPC::grpc++)
set_target_properties(adom_grpc PROPERTIES POSITION_INDEPENDENT_CODE ON)
