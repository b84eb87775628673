# SPDX-License-Identifier: Apache-2.0
# tomp: optimal control by direct shooting (Kraft's TOMP, ACM Algorithm 733), in C++20.
cmake_minimum_required(VERSION 3.25)
project(tomp VERSION 0.1.0 DESCRIPTION "Optimal control by direct shooting" LANGUAGES CXX)

option(TOMP_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(TOMP_BUILD_BENCHMARKS "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(TOMP_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(TOMP_BUILD_APPS "Build the tomp command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(TOMP_WERROR "Treat warnings in tomp's own code as errors" OFF)
option(TOMP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(tompWarnings)
include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)  # problem files (src/loader)
find_package(nlohmann_json 3 REQUIRED)  # JSON result files (src/io), header-only

configure_file(cmake/version.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/include/tomp/version.hpp" @ONLY)

file(GLOB_RECURSE tomp_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(tomp ${tomp_sources})
add_library(tomp::tomp ALIAS tomp)
target_compile_features(tomp PUBLIC cxx_std_20)
target_include_directories(tomp
  PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tomp
  PUBLIC Eigen3::Eigen
  PRIVATE fmt::fmt tomlplusplus::tomlplusplus $<BUILD_INTERFACE:tomp_warnings>
    # Header-only and used only inside src/io: not a dependency of the installed package.
    $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
set_target_properties(tomp PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(TOMP_BUILD_TESTS)
  enable_testing()
endif()
if(TOMP_BUILD_APPS AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/apps/tomp/CMakeLists.txt")
  add_subdirectory(apps/tomp)
endif()
if(TOMP_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(TOMP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(TOMP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Installation: headers, library and an exported CMake package (find_package(tomp)).
include(CMakePackageConfigHelpers)
install(TARGETS tomp EXPORT tompTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/tomp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/include/tomp/version.hpp"
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tomp)
install(EXPORT tompTargets NAMESPACE tomp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tomp)
configure_package_config_file(cmake/tompConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/tompConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tomp)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/tompConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES
  "${CMAKE_CURRENT_BINARY_DIR}/tompConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/tompConfigVersion.cmake"
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tomp)
