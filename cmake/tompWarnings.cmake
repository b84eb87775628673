# SPDX-License-Identifier: Apache-2.0
# Warning and sanitizer flags for tomp's own targets, as an interface target linked
# privately (never global flags, never forced on a consumer).
add_library(tomp_warnings INTERFACE)
target_compile_options(tomp_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wold-style-cast
  -Wnon-virtual-dtor -Woverloaded-virtual
  $<$<BOOL:${TOMP_WERROR}>:-Werror>
  # GCC 12 reports a false -Wrestrict inside std::string's operator+(const char*, string&&)
  # at -O2 (GCC bug 105651, fixed in GCC 13); the tests build strings that way.
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)
if(TOMP_SANITIZE)
  # Applied to every target of this build (library, tests, tools) so the runtime is consistent.
  # float-cast-overflow is not part of GCC's -fsanitize=undefined; a double -> integer
  # conversion out of range (a step count of 1 / 1e-300) is undefined behaviour we test for.
  set(tomp_sanitizers address,undefined,float-cast-overflow)
  add_compile_options(-fsanitize=${tomp_sanitizers} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${tomp_sanitizers} -fno-sanitize-recover=all)
  add_compile_definitions(TOMP_ENABLE_ASSERTS=1)
endif()
