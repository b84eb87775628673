// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: SLSQP on random small dense problems (see slsqp_case.hpp). A failed
// invariant aborts, so libFuzzer keeps the input as a crash.
#include <cstdio>
#include <cstdlib>

#include "slsqp_case.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string failure = tomp::fuzz::run_slsqp_case(data, size);
  if (!failure.empty()) {
    std::fprintf(stderr, "slsqp fuzz case failed: %s\n", failure.c_str());
    std::abort();
  }
  return 0;
}
