# SPDX-License-Identifier: Apache-2.0
# Debian's Simbody 3.7 headers do not compile as C++20 (ambiguous rewritten operator==), so the
# one translation unit that includes them is built as C++17 and talks to the rest through the
# plain structs of physics/body_state.h.
add_library(adom_simbody OBJECT physics/rigid_system.cc)
set_target_properties(adom_simbody PROPERTIES CXX_STANDARD 17 POSITION_INDEPENDENT_CODE ON)
target_include_directories(adom_simbody PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(adom_simbody SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
target_compile_options(adom_simbody PRIVATE -Wall -Wextra)

# MuJoCo is private to its engine file in the same way: nothing else sees its headers. Debian's
# mujoco::mujoco target names /usr/include/libqhull_r, which only libqhull-dev creates, so the
# header and library are found directly.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
add_library(adom_mujoco OBJECT physics/mujoco_engine.cc physics/mujoco_box_box_guard.cc)
set_target_properties(adom_mujoco PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(adom_mujoco PRIVATE ${PROJECT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(adom_mujoco SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(adom_mujoco PRIVATE Eigen3::Eigen spdlog::spdlog adom_proto)
target_compile_options(adom_mujoco PRIVATE -Wall -Wextra)

# ODE likewise: its headers are seen by its engine file only.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
add_library(adom_ode OBJECT physics/ode_engine.cc physics/ode_random.cc)
set_target_properties(adom_ode PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(adom_ode PRIVATE ${PROJECT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(adom_ode SYSTEM PRIVATE ${ODE_INCLUDE_DIRS})
target_link_libraries(adom_ode PRIVATE Eigen3::Eigen spdlog::spdlog adom_proto)
target_compile_options(adom_ode PRIVATE -Wall -Wextra)

# OpenCV (core and imgproc only) is private to perception the same way. Debian ships OpenCV's
# CMake package only in libopencv-dev, which pulls in highgui and Qt, so the two modules are
# found directly.
find_path(OpenCV_INCLUDE_DIRS opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(OPENCV_CORE_LIBRARY opencv_core REQUIRED)
find_library(OPENCV_IMGPROC_LIBRARY opencv_imgproc REQUIRED)
set(OpenCV_LIBS ${OPENCV_IMGPROC_LIBRARY} ${OPENCV_CORE_LIBRARY})
add_library(adom_vision OBJECT perception/perceive.cc perception/picture.cc)
set_target_properties(adom_vision PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(adom_vision PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_include_directories(adom_vision SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(adom_vision PRIVATE Eigen3::Eigen)
target_compile_options(adom_vision PRIVATE -Wall -Wextra)

# libfreenect (the Kinect v1 driver) is private to its driver file likewise; fakenect, Debian's
# replaying libfreenect.so, takes its place at run time in the driver's tests.
pkg_check_modules(FREENECT REQUIRED IMPORTED_TARGET libfreenect)
add_library(adom_kinect OBJECT rig/kinect_camera.cc)
set_target_properties(adom_kinect PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(adom_kinect PRIVATE ${PROJECT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(adom_kinect SYSTEM PRIVATE ${FREENECT_INCLUDE_DIRS})
target_link_libraries(adom_kinect PRIVATE Eigen3::Eigen adom_proto)
target_compile_options(adom_kinect PRIVATE -Wall -Wextra)

find_package(PNG REQUIRED)

# OctoMap (the perceived unknown space) and GLPK (the statics LP): plain libraries, found
# directly; only their one file each includes their headers.
find_package(octomap REQUIRED)
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)

# adom view's page (docs/view.md): the template and three.js from npm embedded as strings.
# scripts/setup runs `npm ci` in src/view.
set(ADOM_VIEW_MODULES ${CMAKE_CURRENT_SOURCE_DIR}/view/node_modules/three)
if(NOT EXISTS ${ADOM_VIEW_MODULES}/build/three.module.min.js)
  message(FATAL_ERROR "three.js is missing from src/view/node_modules: run scripts/setup "
                      "(it runs npm ci in src/view)")
endif()
set(ADOM_VIEW_ASSETS ${CMAKE_CURRENT_BINARY_DIR}/view_assets.cc)
add_custom_command(
  OUTPUT ${ADOM_VIEW_ASSETS}
  COMMAND ${CMAKE_COMMAND} -DOUT=${ADOM_VIEW_ASSETS} -DPAGE=${CMAKE_CURRENT_SOURCE_DIR}/view/page.html
          -DTHREE=${ADOM_VIEW_MODULES}/build/three.module.min.js
          -DORBIT=${ADOM_VIEW_MODULES}/examples/jsm/controls/OrbitControls.js
          -P ${CMAKE_CURRENT_SOURCE_DIR}/view/embed_assets.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/view/page.html ${CMAKE_CURRENT_SOURCE_DIR}/view/embed_assets.cmake
          ${ADOM_VIEW_MODULES}/build/three.module.min.js
          ${ADOM_VIEW_MODULES}/examples/jsm/controls/OrbitControls.js
  COMMENT "Embedding adom view's page and three.js")

add_library(adom
  view/view_page.cc
  ${ADOM_VIEW_ASSETS}
  scene/scene.cc
  geometry/box_collision.cc
  physics/contact_forces.cc
  params/params.cc
  physics/settle.cc
  physics/simbody_engine.cc
  physics/removal.cc
  contacts/contacts.cc
  statics/equilibrium.cc
  statics/unheld_load.cc
  statics/glpk_problem.cc
  statics/free_twist.cc
  statics/input_check.cc
  metrics/disturbance.cc
  metrics/pile_statistics.cc
  generator/random.cc
  generator/pile_generator.cc
  observe/observe.cc
  observe/full_observer.cc
  observe/partial_observer.cc
  observe/perceived_observer.cc
  observe/pose_refinement.cc
  observe/visibility.cc
  observe/unknown_space.cc
  observe/shadow_space.cc
  observe/occupancy_space.cc
  observe/hidden_evidence.cc
  observe/second_look.cc
  rig/camera.cc
  rig/markers.cc
  rig/render.cc
  rig/recorded_camera.cc
  rig/kinect_dump.cc
  rig/simulated_rig.cc
  rig/builtin_drivers.cc
  pile/simulated_pile.cc
  pile/hardware_pile.cc
  perception/pose_error.cc
  io/png.cc
  io/gltf.cc
  io/rig_files.cc
  plugins/plugin_loader.cc
  selectors/selector_registry.cc
  selectors/spherical_polygon.cc
  selectors/builtin.cc
  selectors/cha.cc
  selectors/dba.cc
  selectors/kba.cc
  selectors/kbar.cc
  selectors/sea.cc
  planners/planner_registry.cc
  planners/support_graph.cc
  planners/greedy.cc
  planners/lookahead.cc
  planners/retrieve.cc
  planners/oracle.cc
  planners/removal_rollout.cc
  task/run_task.cc
  experiment/trials.cc
  experiment/results_csv.cc
  experiment/table1.cc
  experiment/plots.cc
  experiment/experiment_dir.cc
  experiment/experiment.cc
  experiment/merge.cc
  experiment/task_trials.cc
  experiment/task_rows.cc
  experiment/task_report.cc
  io/proto.cc
  io/task_proto.cc
  io/scene_io.cc
  $<TARGET_OBJECTS:adom_simbody>
  $<TARGET_OBJECTS:adom_mujoco>
  $<TARGET_OBJECTS:adom_ode>
  $<TARGET_OBJECTS:adom_vision>
  $<TARGET_OBJECTS:adom_kinect>
)
target_include_directories(adom
  PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/generated
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(adom SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS} ${GLPK_INCLUDE_DIR})
target_link_libraries(adom
  PUBLIC Eigen3::Eigen adom_proto spdlog::spdlog Threads::Threads
  PRIVATE ${Simbody_LIBRARIES} fcl ${MUJOCO_LIBRARY} PkgConfig::ODE PkgConfig::FREENECT ${OpenCV_LIBS} PNG::PNG TinyGLTF::TinyGLTF
          ${OCTOMAP_LIBRARIES} ${GLPK_LIBRARY} ${CMAKE_DL_LIBS})
target_compile_options(adom PRIVATE -Wall -Wextra)
set_target_properties(adom PROPERTIES POSITION_INDEPENDENT_CODE ON)

# --engine/--physics, shared by adom and adom-server.
add_library(adom_physics_options STATIC cli/physics_options.cc)
target_include_directories(adom_physics_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adom_physics_options PUBLIC adom CLI11::CLI11)

add_executable(adom_cli cli/main.cc cli/experiment_command.cc cli/rig_commands.cc
                        cli/view_command.cc cli/pile_stats_command.cc
                        cli/camera_option.cc cli/task_commands.cc)
set_target_properties(adom_cli PROPERTIES OUTPUT_NAME adom)
target_link_libraries(adom_cli PRIVATE adom adom_physics_options CLI11::CLI11 nlohmann_json::nlohmann_json)
# Selector plug-ins (--plugin-dir) resolve the selector API from the adom binary, as from the server.
set_target_properties(adom_cli PROPERTIES ENABLE_EXPORTS ON)
target_link_options(adom_cli PRIVATE -Wl,--whole-archive $<TARGET_FILE:adom> -Wl,--no-whole-archive)
target_include_directories(adom_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(adom_cli PRIVATE -Wall -Wextra)
