// SPDX-License-Identifier: Apache-2.0
// Issue 9 c: the constrained brachistochrone from a constant-control start (theta = -1 or
// -0.75 at every knot, t_B = 0.5). Every step is elastic and shrinks t_B toward 0, where the
// end state no longer depends on theta: a stationary point of the violation that is no
// local minimum of it. The solve used to end "infeasible" there (t_B ~ 1e-16); SLSQP now
// probes such a point and restarts from a probe with less violation.
#include <gtest/gtest.h>

#include <algorithm>

#include "examples/brachistochrone.hpp"

namespace {

using tomp::examples::make_brachistochrone;
using tomp::ocp::SolveStatus;

class ConstantControlStart : public testing::TestWithParam<double> {};

TEST_P(ConstantControlStart, DoesNotEndWithAFalseInfeasible) {
  const auto problem = make_brachistochrone({.theta_guess = GetParam(), .tb_guess = 0.5});
  const auto solution = tomp::ocp::solve(problem, tomp::examples::brachistochrone_options());
  EXPECT_NE(solution.status, SolveStatus::kInfeasible) << solution.full_report();
  ASSERT_EQ(solution.status, SolveStatus::kConverged) << solution.full_report();
  EXPECT_LT(solution.max_constraint_violation, 1e-6);
  // A local optimum: not below the global one, 1.7952 (Kraft 1994, Table 1).
  EXPECT_GE(solution.parameter("tB"), 1.7952 - 1e-4);
  EXPECT_NEAR(solution.trajectory.states(0, solution.trajectory.states.cols() - 1), 1.0, 1e-6);
  // The restart is reported: counted, and marked in the history (and so in the log).
  EXPECT_GE(solution.restorations, 1);
  EXPECT_TRUE(std::ranges::any_of(solution.history, [](const auto& r) { return r.restoration; }));
  EXPECT_NE(solution.full_report().find(" restoration"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Theta, ConstantControlStart, testing::Values(-1.0, -0.75));

}  // namespace
