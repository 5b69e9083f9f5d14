include(GoogleTest)
add_executable(adom_tests
  scene_io_test.cc
)
target_link_libraries(adom_tests PRIVATE adom GTest::gtest_main)
target_include_directories(adom_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(adom_tests DISCOVERY_TIMEOUT 60)
