# SPDX-License-Identifier: Apache-2.0
include(GoogleTest)
add_executable(adom_tests
  scene_io_test.cc
  contacts_test.cc
  pile_statistics_test.cc
  engine_conformance_test.cc
  generator_test.cc
  handoff_test.cc
  docs_match_code_test.cc
  removal_test.cc
  cli_test.cc
  input_check_test.cc
  kba_area_test.cc
  observe_test.cc
  selectors_test.cc
  selector_conformance_test.cc
  perception_test.cc
  picture_test.cc
  rig_cli_test.cc
  rig_conformance_test.cc
  statics_test.cc
  unknown_space_test.cc
  hidden_support_test.cc
  pose_refinement_test.cc
  observer_conformance_test.cc
  gltf_test.cc
  mujoco_box_box_guard_test.cc
  ode_engine_test.cc
  box_collision_test.cc
  cross_engine_pile_test.cc
  planner_conformance_test.cc
  task_test.cc
  lookahead_test.cc
  two_hands_test.cc
  kbar_test.cc
)
target_link_libraries(adom_tests PRIVATE adom GTest::gtest_main nlohmann_json::nlohmann_json
                      TinyGLTF::TinyGLTF)
target_include_directories(adom_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
# The selector conformance suite loads the example plug-ins, which resolve the selector API from
# the process that loads them.
set_target_properties(adom_tests PROPERTIES ENABLE_EXPORTS ON)
target_link_options(adom_tests PRIVATE -Wl,--whole-archive $<TARGET_FILE:adom> -Wl,--no-whole-archive)
target_compile_definitions(adom_tests PRIVATE ADOM_CLI="$<TARGET_FILE:adom_cli>"
                           ADOM_PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins"
                           ADOM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(adom_tests adom_cli adom_plugin_top_first adom_plugin_one_box_camera
                 adom_plugin_highest_first)
gtest_discover_tests(adom_tests DISCOVERY_TIMEOUT 60)

# The kinect driver against fakenect (Debian's replaying libfreenect.so, first on the library
# path), each test in its own process: fakenect replays one dump a process.
find_path(FAKENECT_DIR libfreenect.so.0.5 PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/fakenect
          NO_DEFAULT_PATH REQUIRED)
add_executable(adom_kinect_tests kinect_test.cc)
target_link_libraries(adom_kinect_tests PRIVATE adom GTest::gtest_main)
target_include_directories(adom_kinect_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(adom_kinect_tests PRIVATE ADOM_CLI="$<TARGET_FILE:adom_cli>"
                           ADOM_SERVER="$<TARGET_FILE:adom_server>"
                           ADOM_CLIENT="$<TARGET_FILE:adom_client>")
add_dependencies(adom_kinect_tests adom_cli adom_server adom_client)
gtest_discover_tests(adom_kinect_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "LD_LIBRARY_PATH=${FAKENECT_DIR}")

# The experiment's tests share one small run, made once by the CTest fixture `experiment`.
set(ADOM_EXPERIMENT_RUN ${CMAKE_CURRENT_BINARY_DIR}/experiment-run)
add_test(NAME experiment_fixture_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${ADOM_EXPERIMENT_RUN})
add_test(NAME experiment_fixture_run
         COMMAND adom_cli experiment --piles 6 --seed 11 --min-objects 5 --max-objects 8 --no-timing
                 --out ${ADOM_EXPERIMENT_RUN})
set_tests_properties(experiment_fixture_clean PROPERTIES FIXTURES_SETUP experiment_clean)
set_tests_properties(experiment_fixture_run PROPERTIES FIXTURES_SETUP experiment FIXTURES_REQUIRED experiment_clean)
add_executable(adom_experiment_tests experiment_test.cc experiment_files_test.cc)
target_link_libraries(adom_experiment_tests PRIVATE adom GTest::gtest_main)
target_include_directories(adom_experiment_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(adom_experiment_tests PRIVATE ADOM_CLI="$<TARGET_FILE:adom_cli>")
add_dependencies(adom_experiment_tests adom_cli)
gtest_discover_tests(adom_experiment_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES FIXTURES_REQUIRED experiment ENVIRONMENT ADOM_EXPERIMENT_RUN=${ADOM_EXPERIMENT_RUN})

# The server end to end over loopback (in-process servers, and the adom-server binary).
add_executable(adom_server_tests server_test.cc server_engines_test.cc server_hardening_test.cc server_load_test.cc
               server_hardware_test.cc server_lifecycle_test.cc server_work_ends_test.cc
               server_recordings_test.cc server_untrusted_test.cc server_events_test.cc
               server_streams_test.cc server_perception_test.cc server_tasks_test.cc
               lift_attempts_test.cc client_input_check_test.cc
               exit_codes_test.cc client_transport_test.cc server_two_hands_test.cc)
target_link_libraries(adom_server_tests PRIVATE adom_server_lib adom_health_proto adom_client_policy
                      GTest::gtest_main)
target_include_directories(adom_server_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
# The plug-in resolves the selector API from the process that loads it, as with adom-server.
set_target_properties(adom_server_tests PROPERTIES ENABLE_EXPORTS ON)
target_link_options(adom_server_tests PRIVATE -Wl,--whole-archive $<TARGET_FILE:adom> -Wl,--no-whole-archive)
target_compile_definitions(adom_server_tests PRIVATE ADOM_SERVER="$<TARGET_FILE:adom_server>"
                           ADOM_CLIENT="$<TARGET_FILE:adom_client>" ADOM_CLI="$<TARGET_FILE:adom_cli>"
                           ADOM_PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins")
add_dependencies(adom_server_tests adom_server adom_client adom_plugin_top_first adom_plugin_one_box_camera)
# Under ADOM_SANITIZE, third-party leaks are suppressed (the server child inherits the setting).
set(adom_server_test_env "")
if(ADOM_SANITIZE)
  set(adom_server_test_env ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/sanitizers/lsan.supp")
endif()
gtest_discover_tests(adom_server_tests DISCOVERY_TIMEOUT 60 PROPERTIES ${adom_server_test_env})

# A short libFuzzer run (its own clang build in build-fuzz/); `scripts/fuzz 600` runs it longer.
add_test(NAME fuzz_scene_brief COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/fuzz 20)
set_tests_properties(fuzz_scene_brief PROPERTIES TIMEOUT 1200 PASS_REGULAR_EXPRESSION "Done [0-9]+ runs"
                     FAIL_REGULAR_EXPRESSION "ERROR: |runtime error:|SUMMARY: ")

# The scripted-client examples (C++ and Python) against an adom-server binary.
add_test(NAME examples_clear_pile
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples_test.sh $<TARGET_FILE:adom_server>
                 $<TARGET_FILE:adom_client> $<TARGET_FILE:adom_example_clear_pile>
                 ${PROJECT_BINARY_DIR}/python ${PROJECT_SOURCE_DIR}/examples ${CMAKE_BINARY_DIR}/plugins)
set_tests_properties(examples_clear_pile PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "examples: both clients")

# The adom Python package installed into a fresh venv (with the system's grpcio and protobuf)
# clears a pile with the example.
add_test(NAME python_package_clears_a_pile
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python_package_test.sh $<TARGET_FILE:adom_server>
                 ${PROJECT_BINARY_DIR}/python ${PROJECT_SOURCE_DIR}/examples ${PROJECT_BINARY_DIR}/dist)
set_tests_properties(python_package_clears_a_pile PROPERTIES TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "python package: ")

# adom view's page in headless chromium (puppeteer-core from src/view's npm packages).
# A selector plug-in whose rank unit is markup, for the page's test only (its own folder).
add_library(adom_test_plugin_hostile MODULE plugins/hostile_unit.cc)
target_include_directories(adom_test_plugin_hostile PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(adom_test_plugin_hostile PRIVATE Eigen3::Eigen)
set_target_properties(adom_test_plugin_hostile PROPERTIES PREFIX "" OUTPUT_NAME hostile_unit
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test-plugins)
add_test(NAME view_page_in_a_browser
         COMMAND node ${CMAKE_CURRENT_SOURCE_DIR}/view_page_test.mjs $<TARGET_FILE:adom_cli>
                 ${PROJECT_SOURCE_DIR}/src/view ${CMAKE_BINARY_DIR}/test-plugins)
set_tests_properties(view_page_in_a_browser PROPERTIES TIMEOUT 180 PASS_REGULAR_EXPRESSION "view page: box")

# The container's runtime stage installs the packages of every library the binaries need.
add_test(NAME runtime_packages
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/runtime_packages_test.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:adom_cli> $<TARGET_FILE:adom_server> $<TARGET_FILE:adom_client>
                 $<TARGET_FILE:adom_plugin_top_first>)
set_tests_properties(runtime_packages PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "runtime packages: ")

# docs/api.md is what the proto comments say (scripts/api-doc), and CITATION.cff names this version.
# The experiment as a Slurm job array on a one-node cluster, merged, against the unsharded run.
add_test(NAME slurm_experiment COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/test-slurm ${CMAKE_BINARY_DIR})
set_tests_properties(slurm_experiment PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77
                     PASS_REGULAR_EXPRESSION "byte for byte")
# Task results beside the oracle's from another run (scripts/tasks-vs-oracle), on hand-made rows.
add_test(NAME tasks_vs_oracle COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tasks_vs_oracle_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(tasks_vs_oracle PROPERTIES TIMEOUT 60 PASS_REGULAR_EXPRESSION "the hand-worked figures")
# A greedy planner's retrievals read off its clearings (scripts/retrieval-from-clearing), on hand-made rows.
add_test(NAME retrieval_from_clearing COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/retrieval_from_clearing_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(retrieval_from_clearing PROPERTIES TIMEOUT 60 PASS_REGULAR_EXPRESSION "the hand-made retrievals")
# Two Table I runs side by side on their common piles (scripts/table1-compare), on hand-made rows.
add_test(NAME table1_compare COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/table1_compare_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(table1_compare PROPERTIES TIMEOUT 60 PASS_REGULAR_EXPRESSION "the hand-worked figures hold")
add_test(NAME k8s_manifest_valid COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/k8s_manifest_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(k8s_manifest_valid PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "k8s manifest: valid")
add_test(NAME api_reference_in_sync
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/api-doc --check ${PROJECT_SOURCE_DIR}/docs/api.md)
add_test(NAME citation_names_the_version
         COMMAND grep -qx "version: ${PROJECT_VERSION}" ${PROJECT_SOURCE_DIR}/CITATION.cff)
