# SPDX-License-Identifier: Apache-2.0
# One GoogleTest binary per module folder: tests/<module>/*_test.cpp -> tomp_<module>_tests.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB test_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(dir IN LISTS test_dirs)
  if(NOT IS_DIRECTORY "${dir}")
    continue()
  endif()
  get_filename_component(module "${dir}" NAME)
  file(GLOB sources CONFIGURE_DEPENDS "${dir}/*_test.cpp")
  if(NOT sources)
    continue()
  endif()
  if(module STREQUAL "cli" AND NOT TARGET tomp_cli)
    continue()  # the command-line tool is not built (TOMP_BUILD_APPS=OFF)
  endif()
  set(target tomp_${module}_tests)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE tomp fmt::fmt GTest::gtest GTest::gmock GTest::gtest_main tomp_warnings)
  target_include_directories(${target} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}")
  target_compile_definitions(${target} PRIVATE
    TOMP_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    TOMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(module STREQUAL "io" OR module STREQUAL "cli")
    target_link_libraries(${target} PRIVATE nlohmann_json::nlohmann_json)  # parse results back
  endif()
  if(module STREQUAL "cli")
    # The end-to-end tests run the built binary.
    add_dependencies(${target} tomp_cli)
    target_compile_definitions(${target} PRIVATE
      TOMP_CLI_BINARY="$<TARGET_FILE:tomp_cli>" TOMP_VERSION="${PROJECT_VERSION}")
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS ${module})
endforeach()

# A user project builds against tomp from the build tree, the installed package and pkg-config.
# Not under sanitizers: the consumer is built with plain flags.
if(NOT TOMP_SANITIZE)
  add_test(NAME consumer.find_package
    COMMAND ${CMAKE_COMMAND}
      -DTOMP_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
      -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
  set_tests_properties(consumer.find_package PROPERTIES LABELS consumer TIMEOUT 600)
endif()

# The modules' include graph (cmake/check_layering.cmake, also run at every build): the tree
# follows it, and the check reports a wrong public and a wrong private include.
add_test(NAME layering.TheSourceTreeFollowsTheModuleGraph
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
    -P ${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake)
add_test(NAME layering.AWrongIncludeIsReported
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layering
    -P ${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake)
set_tests_properties(layering.AWrongIncludeIsReported PROPERTIES
  PASS_REGULAR_EXPRESSION
  "include/tomp/ode/wrong.hpp: includes \"tomp/ocp/solve.hpp\".*src/nlp/wrong.cpp: includes \"../ocp/simulator.hpp\"")
set_tests_properties(layering.TheSourceTreeFollowsTheModuleGraph layering.AWrongIncludeIsReported
  PROPERTIES LABELS layering)
