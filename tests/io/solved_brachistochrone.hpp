// SPDX-License-Identifier: Apache-2.0
// One solve of the constrained brachistochrone (examples/brachistochrone.hpp), shared by the io
// tests as a real Solution with states, a control, a parameter and the a-posteriori check.
#pragma once

#include "examples/brachistochrone.hpp"

namespace tomp::io::testing {

/// The problem and its solution, computed once per test binary.
struct SolvedBrachistochrone {
  ocp::Problem problem;
  ocp::Solution solution;
};

inline const SolvedBrachistochrone& solved_brachistochrone() {
  static const SolvedBrachistochrone solved = [] {
    SolvedBrachistochrone s{examples::make_brachistochrone(), {}};
    auto options = examples::brachistochrone_options();
    options.output_points = 51;
    s.solution = ocp::solve(s.problem, options);
    return s;
  }();
  return solved;
}

}  // namespace tomp::io::testing
