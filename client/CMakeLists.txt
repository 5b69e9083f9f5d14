# SPDX-License-Identifier: Apache-2.0
# The standard health service's stubs, from Debian's grpc-proto (for `adom-client health`).
set(ADOM_HEALTH_PROTO_DIR /usr/share/grpc-proto)
set(ADOM_HEALTH_OUT ${CMAKE_CURRENT_BINARY_DIR}/grpc/health/v1)
add_custom_command(
  OUTPUT ${ADOM_HEALTH_OUT}/health.pb.cc ${ADOM_HEALTH_OUT}/health.pb.h
         ${ADOM_HEALTH_OUT}/health.grpc.pb.cc ${ADOM_HEALTH_OUT}/health.grpc.pb.h
  COMMAND protobuf::protoc -I ${ADOM_HEALTH_PROTO_DIR} --cpp_out=${CMAKE_CURRENT_BINARY_DIR}
          --grpc_out=${CMAKE_CURRENT_BINARY_DIR}
          --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
          grpc/health/v1/health.proto
  DEPENDS ${ADOM_HEALTH_PROTO_DIR}/grpc/health/v1/health.proto)
add_library(adom_health_proto STATIC ${ADOM_HEALTH_OUT}/health.pb.cc ${ADOM_HEALTH_OUT}/health.grpc.pb.cc)
target_include_directories(adom_health_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(adom_health_proto PUBLIC gRPC::grpc++ protobuf::libprotobuf)

add_executable(adom_client main.cc requests.cc connection.cc commands.h create_command.cc
                           clear_command.cc session_commands.cc)
set_target_properties(adom_client PROPERTIES OUTPUT_NAME adom-client)
target_link_libraries(adom_client PRIVATE adom adom_grpc adom_health_proto CLI11::CLI11)
target_compile_options(adom_client PRIVATE -Wall -Wextra)
