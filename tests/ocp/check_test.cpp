// SPDX-License-Identifier: Apache-2.0
// The a-posteriori check reports every path constraint on its own, in its own units, and
// solve_refined adds communication points where the check fails: on the brachistochrone
// with a coarse (6-point) grid for y <= 0.4 x + 0.2, which the path cuts between points.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tomp/tomp.hpp"

namespace {

using tomp::ocp::Solution;

/// The constrained brachistochrone; the corner constraint on `points` points with `scale`,
/// and a loose second constraint y <= 1 that always holds.
tomp::ocp::Problem brachistochrone(int points, double scale) {
  tomp::ocp::Problem problem;
  problem.add_state("x", {.initial = 0.0, .final = 1.0});
  problem.add_state("y", {.initial = 0.0});
  problem.add_state("v", {.initial = 0.0});
  problem.add_control("theta",
                      {.lower = -2 * std::numbers::pi, .upper = 2 * std::numbers::pi, .knots = 21});
  const auto tb = problem.add_parameter("tB", {.guess = 2.0, .lower = 0.0, .upper = 10.0});
  problem.set_final_time(tb);
  problem.set_dynamics([](const auto&, const auto& z, const auto& u, const auto&, auto& dz) {
    using std::cos, std::sin;
    dz[0] = z[2] * cos(u[0]);
    dz[1] = z[2] * sin(u[0]);
    dz[2] = sin(u[0]);
  });
  problem.set_mayer_cost([](const auto& end) { return end.parameter(0); });
  problem.add_path_constraint(
      "corner",
      [](const auto&, const auto& z, const auto&, const auto&) { return 0.4 * z[0] + 0.2 - z[1]; },
      {.lower = 0.0, .points = points, .scale = scale});
  problem.add_path_constraint(
      "y <= 1",
      [](const auto&, const auto& z, const auto&, const auto&) { return z[1]; },
      {.upper = 1.0, .points = points});
  return problem;
}

tomp::ocp::SolveOptions options() { return {.tolerance = 1e-6, .ode_tolerance = 1e-8}; }

TEST(SolutionCheck, ReportsEveryPathConstraintInItsOwnUnits) {
  const double scale = 10.0;
  const auto solution = tomp::ocp::solve(brachistochrone(6, scale), options());
  ASSERT_TRUE(solution.converged()) << solution.full_report();
  const auto& check = solution.check;
  ASSERT_TRUE(check.done);
  ASSERT_EQ(check.constraints.size(), 2U);
  const auto& corner = check.constraints[0];
  const auto& loose = check.constraints[1];
  EXPECT_EQ(corner.name, "corner");
  EXPECT_FALSE(corner.state_bound);
  EXPECT_GT(corner.worst_violation, 1e-3);
  // The single worst entry compares after the scale, the entry keeps the units of ξ.
  EXPECT_EQ(check.worst_constraint, "corner");
  EXPECT_DOUBLE_EQ(check.max_path_violation * scale, corner.worst_violation);
  EXPECT_DOUBLE_EQ(corner.worst_bound, 0.0);
  EXPECT_NEAR(corner.worst_value, -corner.worst_violation, 1e-15);
  EXPECT_FALSE(corner.regions.empty());
  // The loose constraint holds; its smallest margin is at the end, where y is largest.
  EXPECT_EQ(loose.worst_violation, 0.0);
  EXPECT_TRUE(loose.regions.empty());
  EXPECT_NEAR(loose.worst_time, solution.final_time, 1e-12);
  EXPECT_DOUBLE_EQ(loose.worst_bound, 1.0);
  EXPECT_LT(loose.worst_value, 1.0);
  const auto report = check.report();
  EXPECT_NE(report.find("corner"), std::string::npos);
  EXPECT_NE(report.find("y <= 1"), std::string::npos);
}

TEST(SolutionCheck, ViolatedStretchesLieBetweenTheCommunicationPoints) {
  const auto solution = tomp::ocp::solve(brachistochrone(6, 1.0), options());
  ASSERT_TRUE(solution.converged());
  const double a = solution.initial_time, b = solution.final_time;
  for (const auto& region : solution.check.constraints[0].regions) {
    // Each stretch lies strictly inside one interval of the 6-point grid (s = k / 5).
    const double begin = (region.begin_time - a) / (b - a) * 5.0;
    const double end = (region.end_time - a) / (b - a) * 5.0;
    EXPECT_EQ(std::floor(begin), std::floor(end));
    EXPECT_GT(begin - std::floor(begin), 0.0);
  }
}

TEST(SolveRefined, AddsPointsUntilTheCheckPasses) {
  const auto problem = brachistochrone(6, 1.0);
  const double tolerance = 1e-4;
  const auto refined = tomp::ocp::solve_refined(problem, options(), {.tolerance = tolerance});
  ASSERT_TRUE(refined.solution.converged()) << refined.solution.full_report();
  ASSERT_GE(refined.rounds.size(), 2U);
  EXPECT_GT(refined.rounds.front().max_violation, tolerance);
  EXPECT_TRUE(refined.satisfied);
  EXPECT_LE(refined.rounds.back().max_violation, tolerance);
  EXPECT_LE(refined.solution.check.constraints[0].worst_violation, tolerance);
  // Points go to the violated constraint only.
  ASSERT_EQ(refined.extra_communication_points.size(), 1U);
  EXPECT_EQ(refined.extra_communication_points[0].constraint, "corner");
  int added = 0, iterations = 0;
  for (const auto& round : refined.rounds) {
    added += round.added_points;
    iterations += round.iterations;
  }
  EXPECT_EQ(static_cast<std::size_t>(added), refined.extra_communication_points[0].points.size());
  EXPECT_EQ(iterations, refined.total_iterations);
  // Holding the constraint everywhere costs time: close to the 41-point optimum, 1.795.
  EXPECT_GT(refined.solution.parameter("tB"), refined.rounds.front().objective);
  EXPECT_NEAR(refined.solution.parameter("tB"), 1.795, 3e-3);
}

TEST(SolveRefined, StopsAfterMaxRounds) {
  const auto refined = tomp::ocp::solve_refined(
      brachistochrone(6, 1.0), options(), {.tolerance = 1e-9, .max_rounds = 1});
  EXPECT_EQ(refined.rounds.size(), 2U);
  EXPECT_FALSE(refined.satisfied);
  EXPECT_THROW(tomp::ocp::solve_refined(brachistochrone(6, 1.0), options(), {.tolerance = 0.0}),
               tomp::InvalidArgument);
}

}  // namespace
