# SPDX-License-Identifier: Apache-2.0
# Scripted clients, run end to end by test/examples_test.sh. The Python one needs only the
# stubs of proto/'s adom_python target.
add_executable(adom_example_clear_pile cpp/clear_pile.cc)
set_target_properties(adom_example_clear_pile PROPERTIES OUTPUT_NAME adom-example-clear-pile)
target_link_libraries(adom_example_clear_pile PRIVATE adom_grpc CLI11::CLI11)
target_compile_options(adom_example_clear_pile PRIVATE -Wall -Wextra)
