# SPDX-License-Identifier: Apache-2.0
# The modules' include graph (../shared/design/architecture.md, "Modules"): every
# `#include "tomp/<module>..."` in include/tomp/<m>/, include/tomp/<m>.hpp and src/<m>/ must
# name <m> itself, a module <m> may know about, or one of the shared headers (error, assert,
# version); a relative include into another module's src/ folder is never allowed. Run at
# every build (target tomp_layering): a wrong include is a build error.
#   cmake -DROOT=<source dir> -P cmake/check_layering.cmake
cmake_minimum_required(VERSION 3.25)  # the project's policies (IN_LIST)
if(NOT DEFINED ROOT)
  message(FATAL_ERROR "check_layering: pass -DROOT=<source dir>")
endif()
get_filename_component(ROOT "${ROOT}" ABSOLUTE)
if(NOT IS_DIRECTORY "${ROOT}/include/tomp" OR NOT IS_DIRECTORY "${ROOT}/src")
  # A wrong folder would otherwise pass: no files, no violations.
  message(FATAL_ERROR "check_layering: ${ROOT} has no include/tomp and src folders")
endif()

set(shared_headers error assert version)
# What each module may include besides itself (arrows point one way: ad and linalg at the
# bottom, loader and io at the top; apps/ may include everything).
set(allowed_ad "")
set(allowed_linalg "")
set(allowed_control ad)
set(allowed_ode ad)
set(allowed_nlp ad linalg)
set(allowed_ocp ad linalg control ode nlp)
set(allowed_model ad)
set(allowed_loader ad control ode nlp ocp model)
set(allowed_io ad control ode nlp ocp)
set(modules ad linalg control ode nlp ocp model loader io)

set(violations "")
foreach(module IN LISTS modules)
  file(GLOB_RECURSE files
    "${ROOT}/include/tomp/${module}/*.hpp"
    "${ROOT}/src/${module}/*.hpp"
    "${ROOT}/src/${module}/*.cpp")
  if(EXISTS "${ROOT}/include/tomp/${module}.hpp")
    list(APPEND files "${ROOT}/include/tomp/${module}.hpp")
  endif()
  set(allowed ${module} ${allowed_${module}} ${shared_headers})
  foreach(file IN LISTS files)
    file(STRINGS "${file}" includes REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
    foreach(line IN LISTS includes)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]*)\".*$" "\\1" header "${line}")
      file(RELATIVE_PATH shown "${ROOT}" "${file}")
      if(header MATCHES "^tomp/([a-z_]+)(/|\\.hpp$)")
        set(target "${CMAKE_MATCH_1}")
        if(NOT target IN_LIST allowed)
          string(APPEND violations
            "\n  ${shown}: includes \"${header}\" (module ${module} may include: ${allowed})")
        endif()
      elseif(header MATCHES "^\\.\\./")
        string(APPEND violations
          "\n  ${shown}: includes \"${header}\" (another module's private header)")
      endif()
    endforeach()
  endforeach()
endforeach()

if(violations)
  message(FATAL_ERROR "layering: includes against the module graph "
                      "(cmake/check_layering.cmake):${violations}")
endif()
