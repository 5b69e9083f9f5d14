# SPDX-License-Identifier: Apache-2.0
add_library(adom_server_lib STATIC session.cc pile_service.cc create_session.cc
            rig_request.cc malformed_request.cc server.cc
            session_removal.cc run_task.cc)
target_include_directories(adom_server_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adom_server_lib PUBLIC adom adom_grpc adom_health_proto gRPC::grpc++ gRPC::grpc++_reflection ${CMAKE_DL_LIBS})
target_compile_options(adom_server_lib PRIVATE -Wall -Wextra)

add_executable(adom_server main.cc)
set_target_properties(adom_server PROPERTIES OUTPUT_NAME adom-server ENABLE_EXPORTS ON)
# Plug-ins resolve the selector API (registry, best_of, ...) from the server itself.
target_link_options(adom_server PRIVATE -Wl,--whole-archive $<TARGET_FILE:adom> -Wl,--no-whole-archive)
target_link_libraries(adom_server PRIVATE adom_server_lib adom_physics_options CLI11::CLI11)

# The example plug-in: built against the headers only, like a third party's.
add_library(adom_plugin_top_first MODULE plugins/top_first.cc)
target_include_directories(adom_plugin_top_first PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(adom_plugin_top_first PRIVATE Eigen3::Eigen)
set_target_properties(adom_plugin_top_first PROPERTIES PREFIX "" OUTPUT_NAME top_first
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)

# An example planner plug-in (adom/plugin.h), built the same way.
add_library(adom_plugin_highest_first MODULE plugins/highest_first.cc)
target_include_directories(adom_plugin_highest_first PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(adom_plugin_highest_first PRIVATE Eigen3::Eigen)
set_target_properties(adom_plugin_highest_first PROPERTIES PREFIX "" OUTPUT_NAME highest_first
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)

# An example camera driver plug-in (adom/rig_drivers.h), built the same way.
add_library(adom_plugin_one_box_camera MODULE plugins/one_box_camera.cc)
target_include_directories(adom_plugin_one_box_camera PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(adom_plugin_one_box_camera PRIVATE Eigen3::Eigen)
set_target_properties(adom_plugin_one_box_camera PROPERTIES PREFIX "" OUTPUT_NAME one_box_camera
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)
