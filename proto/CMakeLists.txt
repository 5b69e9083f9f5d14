# protobuf_generate names its outputs relative to this folder, so generated includes read
# "adom/v1/scene.pb.h" (see TOOLCHAIN-NOTES).
set(ADOM_PROTOS
  adom/v1/scene.proto
  adom/v1/results.proto
  adom/v1/experiment.proto
)
add_library(adom_proto STATIC ${ADOM_PROTOS})
protobuf_generate(TARGET adom_proto LANGUAGE cpp)
target_include_directories(adom_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(adom_proto PUBLIC protobuf::libprotobuf)
set_target_properties(adom_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
