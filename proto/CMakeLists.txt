# SPDX-License-Identifier: Apache-2.0
# protobuf_generate names its outputs relative to this folder, so generated includes read
# "adom/v1/scene.pb.h" (see TOOLCHAIN-NOTES).
set(ADOM_PROTOS
  adom/v1/scene.proto
  adom/v1/results.proto
  adom/v1/task.proto
  adom/v1/experiment.proto
  adom/v1/rig.proto
)
add_library(adom_proto STATIC ${ADOM_PROTOS})
protobuf_generate(TARGET adom_proto LANGUAGE cpp)
target_include_directories(adom_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(adom_proto PUBLIC protobuf::libprotobuf)
set_target_properties(adom_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The service: its messages and its gRPC stubs, for the server, the client and their tests only.
add_library(adom_grpc STATIC adom/v1/pile_service.proto)
protobuf_generate(TARGET adom_grpc LANGUAGE cpp)
protobuf_generate(TARGET adom_grpc LANGUAGE grpc GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
                  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>")
target_link_libraries(adom_grpc PUBLIC adom_proto gRPC::grpc++)
set_target_properties(adom_grpc PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Python stubs for scripted clients (examples/python), importable as `adom.v1` from
# build/python. Debian's python3-grpc-tools bundles a protoc too old for proto3 `optional`, so
# the system protoc and grpc_python_plugin generate them (TOOLCHAIN-NOTES).
find_program(ADOM_GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)
set(ADOM_PYTHON_OUT ${PROJECT_BINARY_DIR}/python)
set(ADOM_PYTHON_STUBS ${ADOM_PYTHON_OUT}/adom/__init__.py ${ADOM_PYTHON_OUT}/adom/v1/__init__.py
                      ${ADOM_PYTHON_OUT}/adom/v1/pile_service_pb2_grpc.py)
foreach(proto ${ADOM_PROTOS} adom/v1/pile_service.proto)
  get_filename_component(stem ${proto} NAME_WE)
  list(APPEND ADOM_PYTHON_STUBS ${ADOM_PYTHON_OUT}/adom/v1/${stem}_pb2.py)
endforeach()
add_custom_command(
  OUTPUT ${ADOM_PYTHON_STUBS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${ADOM_PYTHON_OUT}/adom/v1
  COMMAND protobuf::protoc -I ${CMAKE_CURRENT_SOURCE_DIR} --python_out=${ADOM_PYTHON_OUT}
          --grpc_out=${ADOM_PYTHON_OUT} --plugin=protoc-gen-grpc=${ADOM_GRPC_PYTHON_PLUGIN}
          ${ADOM_PROTOS} adom/v1/pile_service.proto
  COMMAND ${CMAKE_COMMAND} -E touch ${ADOM_PYTHON_OUT}/adom/__init__.py
          ${ADOM_PYTHON_OUT}/adom/v1/__init__.py
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  DEPENDS ${ADOM_PROTOS} adom/v1/pile_service.proto
  COMMENT "Generating the Python stubs in ${ADOM_PYTHON_OUT}")
add_custom_target(adom_python ALL DEPENDS ${ADOM_PYTHON_STUBS})
# The installable adom package around the stubs (`pip install build/python`): the small client
# class and the project file, at the project's version.
configure_file(${PROJECT_SOURCE_DIR}/python/pyproject.toml.in ${ADOM_PYTHON_OUT}/pyproject.toml @ONLY)
configure_file(${PROJECT_SOURCE_DIR}/python/adom/client.py ${ADOM_PYTHON_OUT}/adom/client.py COPYONLY)
# The same package as a wheel, build/dist/adom-VERSION-py3-none-any.whl: what a venv of any
# Python installs (README, "Python").
set(ADOM_WHEEL ${PROJECT_BINARY_DIR}/dist/adom-${PROJECT_VERSION}-py3-none-any.whl)
add_custom_command(
  OUTPUT ${ADOM_WHEEL}
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/build-wheel ${ADOM_PYTHON_OUT} ${PROJECT_BINARY_DIR}/dist
  DEPENDS ${ADOM_PYTHON_STUBS} ${ADOM_PYTHON_OUT}/pyproject.toml ${ADOM_PYTHON_OUT}/adom/client.py
          ${PROJECT_SOURCE_DIR}/scripts/build-wheel
  COMMENT "Building the adom wheel in ${PROJECT_BINARY_DIR}/dist")
add_custom_target(adom_python_wheel ALL DEPENDS ${ADOM_WHEEL})
