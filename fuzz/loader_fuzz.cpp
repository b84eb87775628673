// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the loader case (see loader_case.hpp). A broken invariant aborts, so
// libFuzzer keeps the input as a crash.
#include <cstdio>
#include <cstdlib>

#include "loader_case.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string failure = tomp::fuzz::run_loader_case(data, size);
  if (!failure.empty()) {
    std::fprintf(stderr, "loader fuzz case failed: %s\n", failure.c_str());
    std::abort();
  }
  return 0;
}
