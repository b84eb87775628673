# SPDX-License-Identifier: Apache-2.0
# The `tomp` command-line tool: solve, check and bench problem files.
find_package(CLI11 2 REQUIRED)
file(GLOB tomp_cli_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(tomp_cli ${tomp_cli_sources})
set_target_properties(tomp_cli PROPERTIES OUTPUT_NAME tomp)
target_link_libraries(tomp_cli PRIVATE tomp fmt::fmt CLI11::CLI11 nlohmann_json::nlohmann_json tomp_warnings)
install(TARGETS tomp_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
