include(GoogleTest)
add_executable(adom_tests
  scene_io_test.cc
  contacts_test.cc
  physics_test.cc
  generator_test.cc
  removal_test.cc
  cli_test.cc
  kba_area_test.cc
  observe_test.cc
  selectors_test.cc
  selector_conformance_test.cc
)
target_link_libraries(adom_tests PRIVATE adom GTest::gtest_main)
target_include_directories(adom_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(adom_tests PRIVATE ADOM_CLI="$<TARGET_FILE:adom_cli>")
add_dependencies(adom_tests adom_cli)
gtest_discover_tests(adom_tests DISCOVERY_TIMEOUT 60)
