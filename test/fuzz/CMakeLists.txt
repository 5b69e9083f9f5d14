# SPDX-License-Identifier: Apache-2.0
add_executable(adom_fuzz_scene scene_fuzzer.cc)
target_link_libraries(adom_fuzz_scene PRIVATE adom adom_grpc)
target_link_options(adom_fuzz_scene PRIVATE -fsanitize=fuzzer)

# The server's handlers and the work behind them, over loopback.
add_executable(adom_fuzz_server server_fuzzer.cc)
target_link_libraries(adom_fuzz_server PRIVATE adom_server_lib)
target_link_options(adom_fuzz_server PRIVATE -fsanitize=fuzzer)
