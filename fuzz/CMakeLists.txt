# SPDX-License-Identifier: Apache-2.0
# libFuzzer targets, a project of its own because they need clang (-fsanitize=fuzzer) while
# the library builds with GCC: `make fuzz` configures it with clang++-14 and runs every
# target for a bounded time (fuzz/run.sh). The library sources are compiled here once more
# with the fuzzer's coverage instrumentation and the sanitizers.
#
# Targets: slsqp (random small dense NLPs), expression (parser, checker, compiler and tape
# evaluation of one expression), loader (parse_problem_file on arbitrary text). Another target:
# add `tomp_add_fuzzer(<name>)` with fuzz/<name>_fuzz.cpp and list the name in fuzz/run.sh;
# its regression corpus goes to tests/fuzz/data/<name>/ with a replay test in
# tests/fuzz/corpus_test.cpp.
cmake_minimum_required(VERSION 3.25)
project(tomp_fuzz VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()

set(tomp_root "${CMAKE_CURRENT_SOURCE_DIR}/..")
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)

set(PROJECT_VERSION_MAJOR 0)
configure_file("${tomp_root}/cmake/version.hpp.in" "${CMAKE_CURRENT_BINARY_DIR}/include/tomp/version.hpp" @ONLY)

set(tomp_fuzz_sanitizers -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all)
file(GLOB_RECURSE tomp_sources CONFIGURE_DEPENDS "${tomp_root}/src/*.cpp")
add_library(tomp_fuzzed STATIC ${tomp_sources})
target_compile_features(tomp_fuzzed PUBLIC cxx_std_20)
target_include_directories(tomp_fuzzed
  PUBLIC "${tomp_root}/include" "${CMAKE_CURRENT_BINARY_DIR}/include"
  PRIVATE "${tomp_root}/src")
target_compile_definitions(tomp_fuzzed PUBLIC TOMP_ENABLE_ASSERTS=1)
target_compile_options(tomp_fuzzed PUBLIC -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer-no-link ${tomp_fuzz_sanitizers})
target_link_libraries(tomp_fuzzed PUBLIC Eigen3::Eigen fmt::fmt tomlplusplus::tomlplusplus)

# tomp_add_fuzzer(name): the executable <name>_fuzz from <name>_fuzz.cpp.
function(tomp_add_fuzzer name)
  add_executable(${name}_fuzz "${name}_fuzz.cpp")
  target_link_libraries(${name}_fuzz PRIVATE tomp_fuzzed)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer ${tomp_fuzz_sanitizers})
endfunction()

tomp_add_fuzzer(slsqp)
tomp_add_fuzzer(expression)
tomp_add_fuzzer(loader)
