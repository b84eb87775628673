# SPDX-License-Identifier: Apache-2.0
# Each examples/*.cpp is a program solving one classic problem.
file(GLOB example_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(source IN LISTS example_sources)
  get_filename_component(name "${source}" NAME_WE)
  add_executable(example_${name} ${source})
  set_target_properties(example_${name} PROPERTIES OUTPUT_NAME ${name})
  target_link_libraries(example_${name} PRIVATE tomp fmt::fmt tomp_warnings)
  if(TOMP_BUILD_TESTS)
    add_test(NAME example.${name} COMMAND example_${name})
    set_tests_properties(example.${name} PROPERTIES LABELS example TIMEOUT 300)
  endif()
endforeach()
# The robot's refinement route as well (the default run above covers the chain).
if(TOMP_BUILD_TESTS)
  add_test(NAME example.manutec_r3.refine COMMAND example_manutec_r3 --knots 6,11,21 --refine 1e-3)
  set_tests_properties(example.manutec_r3.refine PROPERTIES LABELS example TIMEOUT 300)
endif()
