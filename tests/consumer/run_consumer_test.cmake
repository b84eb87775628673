# SPDX-License-Identifier: Apache-2.0
# A user project meets tomp in three ways, each checked here by building and running the README
# example (main.cpp):
#   1. find_package(tomp) from the build tree (CMAKE_PREFIX_PATH = the build folder);
#   2. find_package(tomp) from an installed package (cmake --install into a scratch prefix);
#   3. pkg-config --cflags --libs tomp from the same installed package.
# The installed `tomp` binary must run and solve a problem file too (when it was built).
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")

function(run_checked what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

function(consumer_with_cmake label prefix_path)
  set(build "${WORK_DIR}/build-${label}")
  run_checked("configuring the consumer (${label})"
    ${CMAKE_COMMAND} -S "${CONSUMER_SOURCE_DIR}" -B "${build}"
    -DCMAKE_PREFIX_PATH=${prefix_path} -DCMAKE_BUILD_TYPE=Release)
  run_checked("building the consumer (${label})" ${CMAKE_COMMAND} --build "${build}")
  run_checked("the consumer (${label})" "${build}/consumer")
  message(STATUS "consumer (${label}) printed: ${last_output}")
endfunction()

# 1. The build tree.
consumer_with_cmake(build-tree "${TOMP_BINARY_DIR}")

# 2. The installed package.
run_checked("cmake --install" ${CMAKE_COMMAND} --install "${TOMP_BINARY_DIR}" --prefix "${prefix}")
consumer_with_cmake(installed "${prefix}")

# 3. pkg-config, against the installed package (the .pc file locates its prefix itself).
find_program(PKG_CONFIG pkg-config REQUIRED)
file(GLOB_RECURSE pc_files "${prefix}/*/tomp.pc")
if(NOT pc_files)
  message(FATAL_ERROR "tomp.pc was not installed under ${prefix}")
endif()
list(GET pc_files 0 pc_file)
get_filename_component(pc_dir "${pc_file}" DIRECTORY)
set(ENV{PKG_CONFIG_PATH} "${pc_dir}")
run_checked("pkg-config --cflags --libs tomp" ${PKG_CONFIG} --cflags --libs tomp)
string(STRIP "${last_output}" pc_flags)
separate_arguments(pc_flags UNIX_COMMAND "${pc_flags}")
message(STATUS "pkg-config --cflags --libs tomp: ${pc_flags}")
run_checked("compiling with the pkg-config flags"
  ${CXX_COMPILER} -std=c++20 -O1 "${CONSUMER_SOURCE_DIR}/main.cpp" ${pc_flags}
  -o "${WORK_DIR}/consumer-pkg-config")
run_checked("the consumer (pkg-config)" "${WORK_DIR}/consumer-pkg-config")
message(STATUS "consumer (pkg-config) printed: ${last_output}")

# The installed command-line tool.
if(EXISTS "${prefix}/bin/tomp")
  run_checked("installed tomp --version" "${prefix}/bin/tomp" --version)
  message(STATUS "installed tomp --version: ${last_output}")
  run_checked("installed tomp solve"
    "${prefix}/bin/tomp" solve "${CONSUMER_SOURCE_DIR}/../../examples/brachistochrone.toml" --quiet)
  message(STATUS "installed tomp solve printed: ${last_output}")
endif()
