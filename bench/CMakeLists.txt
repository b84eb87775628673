# SPDX-License-Identifier: Apache-2.0
# Each bench/*.cpp is one program that prints a table (peers in the same run).
# Every program accepts --smoke: a seconds-long run that CI executes as a test.
find_package(benchmark REQUIRED)
find_package(NLopt QUIET)
find_package(Boost 1.74 QUIET)

file(GLOB bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(source IN LISTS bench_sources)
  get_filename_component(name "${source}" NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE tomp fmt::fmt benchmark::benchmark tomp_warnings)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}")
  # Benchmarks that read problem files (model_tape) find examples/ through it.
  target_compile_definitions(${name} PRIVATE TOMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(NLopt_FOUND)
    target_link_libraries(${name} PRIVATE NLopt::nlopt)
    target_compile_definitions(${name} PRIVATE TOMP_HAVE_NLOPT=1)
  endif()
  if(Boost_FOUND)
    target_link_libraries(${name} PRIVATE Boost::headers)
    target_compile_definitions(${name} PRIVATE TOMP_HAVE_BOOST=1)
  endif()
  if(TOMP_BUILD_TESTS)
    add_test(NAME bench.${name}.smoke COMMAND ${name} --smoke)
    set_tests_properties(bench.${name}.smoke PROPERTIES LABELS bench TIMEOUT 300)
  endif()
endforeach()
