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

# The experiment's tests share one small run, made once by the CTest fixture `experiment`.
set(ADOM_EXPERIMENT_RUN ${CMAKE_CURRENT_BINARY_DIR}/experiment-run)
add_test(NAME experiment_fixture_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${ADOM_EXPERIMENT_RUN})
add_test(NAME experiment_fixture_run
         COMMAND adom_cli experiment --piles 6 --seed 11 --min-objects 5 --max-objects 8 --no-timing
                 --out ${ADOM_EXPERIMENT_RUN})
set_tests_properties(experiment_fixture_clean PROPERTIES FIXTURES_SETUP experiment_clean)
set_tests_properties(experiment_fixture_run PROPERTIES FIXTURES_SETUP experiment FIXTURES_REQUIRED experiment_clean)
add_executable(adom_experiment_tests experiment_test.cc)
target_link_libraries(adom_experiment_tests PRIVATE adom GTest::gtest_main)
target_include_directories(adom_experiment_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(adom_experiment_tests PRIVATE ADOM_CLI="$<TARGET_FILE:adom_cli>")
add_dependencies(adom_experiment_tests adom_cli)
gtest_discover_tests(adom_experiment_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES FIXTURES_REQUIRED experiment ENVIRONMENT ADOM_EXPERIMENT_RUN=${ADOM_EXPERIMENT_RUN})
