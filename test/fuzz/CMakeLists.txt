# SPDX-License-Identifier: Apache-2.0
add_executable(adom_fuzz_scene scene_fuzzer.cc)
target_link_libraries(adom_fuzz_scene PRIVATE adom adom_grpc)
target_link_options(adom_fuzz_scene PRIVATE -fsanitize=fuzzer)
