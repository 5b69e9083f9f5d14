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

# The clearing loop's recovery policy, a library of its own so that the tests can reach it.
add_library(adom_client_policy STATIC lift_attempts.cc)
target_include_directories(adom_client_policy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adom_client_policy PUBLIC adom_proto)
target_compile_options(adom_client_policy PRIVATE -Wall -Wextra)

add_executable(adom_client main.cc requests.cc connection.cc commands.h create_command.cc
                           clear_command.cc session_commands.cc view_command.cc
                           task_command.cc)
set_target_properties(adom_client PROPERTIES OUTPUT_NAME adom-client)
target_link_libraries(adom_client PRIVATE adom adom_grpc adom_health_proto adom_client_policy
                      CLI11::CLI11)
target_compile_options(adom_client PRIVATE -Wall -Wextra)
# The command-line parse errors, worded as adom words them (src/cli/parse_errors.h).
target_include_directories(adom_client PRIVATE ${PROJECT_SOURCE_DIR}/src)
