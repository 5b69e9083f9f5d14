# SPDX-License-Identifier: Apache-2.0
# Figures, not pass/fail: run by hand (see README's performance section).
add_executable(adom_bench_physics physics_bench.cc)
target_link_libraries(adom_bench_physics PRIVATE adom CLI11::CLI11)
target_include_directories(adom_bench_physics PRIVATE ${PROJECT_SOURCE_DIR}/src)

add_executable(adom_bench_forces force_bench.cc)
target_link_libraries(adom_bench_forces PRIVATE adom benchmark::benchmark)
target_include_directories(adom_bench_forces PRIVATE ${PROJECT_SOURCE_DIR}/src)

add_executable(adom_bench_selectors selector_bench.cc)
target_link_libraries(adom_bench_selectors PRIVATE adom CLI11::CLI11)

add_executable(adom_bench_load load_bench.cc)
target_link_libraries(adom_bench_load PRIVATE adom_server_lib CLI11::CLI11)

add_executable(adom_bench_engines engine_agreement.cc)
target_link_libraries(adom_bench_engines PRIVATE adom CLI11::CLI11)

add_executable(adom_bench_perception perception_bench.cc)
target_link_libraries(adom_bench_perception PRIVATE adom CLI11::CLI11)

add_executable(adom_bench_certify cross_certify.cc)
target_link_libraries(adom_bench_certify PRIVATE adom CLI11::CLI11)

# Debian's Simbody 3.7 headers do not compile as C++20 (src/CMakeLists.txt).
add_executable(adom_bench_simbody_stepper simbody_stepper.cc)
set_target_properties(adom_bench_simbody_stepper PROPERTIES CXX_STANDARD 17)
target_include_directories(adom_bench_simbody_stepper SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
target_link_libraries(adom_bench_simbody_stepper PRIVATE adom ${Simbody_LIBRARIES} CLI11::CLI11)

add_executable(adom_bench_planners planner_bench.cc)
target_link_libraries(adom_bench_planners PRIVATE adom CLI11::CLI11)

add_executable(adom_bench_lift_direction lift_direction.cc)
target_link_libraries(adom_bench_lift_direction PRIVATE adom CLI11::CLI11)
