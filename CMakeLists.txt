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
option(TOMP_WITH_IPOPT "Build the IPOPT backend of the NLP interface (IPOPT found by pkg-config)" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(tompWarnings)
include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)  # problem files (src/loader)
find_package(nlohmann_json 3 REQUIRED)  # JSON result files (src/io), header-only
if(TOMP_WITH_IPOPT)
  # The IPOPT backend (src/nlp/ipopt.cpp); Debian: coinor-libipopt-dev. IPOPT ships a .pc file
  # only. The prefix is tomp's own, so that a consumer's PkgConfig::IPOPT cannot collide.
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(tomp_ipopt REQUIRED IMPORTED_TARGET ipopt)
endif()

configure_file(cmake/version.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/include/tomp/version.hpp" @ONLY)

file(GLOB_RECURSE tomp_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(tomp ${tomp_sources})
add_library(tomp::tomp ALIAS tomp)
# The modules' include graph, checked at every build: a wrong include is a build error.
add_custom_target(tomp_layering ALL
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_layering.cmake
  COMMENT "Checking the modules' include graph (cmake/check_layering.cmake)"
  VERBATIM)
add_dependencies(tomp tomp_layering)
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
  PRIVATE fmt::fmt tomlplusplus::tomlplusplus)
# Warnings and the header-only nlohmann-json (src/io only) as private compile settings, not as
# linked targets: the build-tree export (below) would otherwise carry them as link dependencies.
target_compile_options(tomp PRIVATE $<TARGET_PROPERTY:tomp_warnings,INTERFACE_COMPILE_OPTIONS>)
target_include_directories(tomp SYSTEM PRIVATE
  $<TARGET_PROPERTY:nlohmann_json::nlohmann_json,INTERFACE_INCLUDE_DIRECTORIES>)
set_target_properties(tomp PROPERTIES POSITION_INDEPENDENT_CODE ON)
# IPOPT stays private: no public header includes it; only is_available() tells users.
if(TOMP_WITH_IPOPT)
  target_link_libraries(tomp PRIVATE PkgConfig::tomp_ipopt)
  target_compile_definitions(tomp PRIVATE TOMP_HAVE_IPOPT=1)
else()
  target_compile_definitions(tomp PRIVATE TOMP_HAVE_IPOPT=0)
endif()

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
# The same package from the build tree: CMAKE_PREFIX_PATH=build/release finds tompConfig.cmake
# here, beside a targets file that points into the source and build folders.
export(EXPORT tompTargets NAMESPACE tomp:: FILE "${CMAKE_CURRENT_BINARY_DIR}/tompTargets.cmake")

# pkg-config: tomp.pc, relocatable (the prefix is found from the .pc file's own place, so
# `cmake --install --prefix DIR` works for any DIR). A static libtomp needs fmt and toml++ at
# link time (and IPOPT when built with it), so they are plain requirements then; a shared one hides them (Requires.private).
file(RELATIVE_PATH TOMP_PC_PREFIX_FROM_PCFILEDIR "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
string(REGEX REPLACE "/$" "" TOMP_PC_PREFIX_FROM_PCFILEDIR "${TOMP_PC_PREFIX_FROM_PCFILEDIR}")
set(TOMP_PC_PRIVATE_DEPENDENCIES "fmt, tomlplusplus")
if(TOMP_WITH_IPOPT)
  string(APPEND TOMP_PC_PRIVATE_DEPENDENCIES ", ipopt")
endif()
if(BUILD_SHARED_LIBS)
  set(TOMP_PC_REQUIRES "eigen3 >= 3.4")
  set(TOMP_PC_REQUIRES_PRIVATE "${TOMP_PC_PRIVATE_DEPENDENCIES}")
else()
  set(TOMP_PC_REQUIRES "eigen3 >= 3.4, ${TOMP_PC_PRIVATE_DEPENDENCIES}")
  set(TOMP_PC_REQUIRES_PRIVATE "")
endif()
configure_file(cmake/tomp.pc.in "${CMAKE_CURRENT_BINARY_DIR}/tomp.pc" @ONLY)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/tomp.pc" DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
