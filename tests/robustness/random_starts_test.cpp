// SPDX-License-Identifier: Apache-2.0
// 50 random starts of the constrained brachistochrone (issue 12): θ knots uniform in
// [−π/2, π/2], t_B uniform in [1, 3], 21 linear knots, a fixed seed. Every start must end at
// a KKT point — "converged" — never with a false "infeasible" (the problem is feasible from
// every start: a straight path below the line exists). The distribution of end values and
// iterations is printed so the note can quote it.
//
// Without the trust box on free times (SolveOptions::time_step_ratio = 0) four starts (2, 33,
// 35, 46) end a false "infeasible": their first line searches accept t_B -> 0, where every
// derivative of x(t_B) vanishes, and the elastic QP finds no step at that stationary point of
// the violation. With the box (the default) t_B at most halves per iteration and every start
// converges.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "examples/brachistochrone.hpp"

namespace {

using tomp::examples::brachistochrone_options;
using tomp::examples::BrachistochroneSetup;
using tomp::examples::make_brachistochrone;

TEST(RandomStarts, ConstrainedBrachistochroneEndsAtKktPointsFromEveryStart) {
  constexpr int kStarts = 50;
  constexpr int kKnots = 21;
  std::mt19937_64 generator(20261215);
  std::uniform_real_distribution<double> theta(-std::numbers::pi / 2, std::numbers::pi / 2);
  std::uniform_real_distribution<double> tb(1.0, 3.0);

  std::map<std::string, int> statuses;
  std::vector<double> objectives;
  std::vector<int> iterations;
  int at_global = 0;
  for (int start = 0; start < kStarts; ++start) {
    auto problem = make_brachistochrone({.constrained = true, .knots = kKnots});
    std::vector<double> knots(kKnots);
    for (double& value : knots) value = theta(generator);
    problem.set_control_guess(tomp::ocp::Control{0}, knots);
    problem.set_parameter_guess(tomp::ocp::Parameter{0}, tb(generator));
    auto options = brachistochrone_options();
    options.check_solution = false;
    const auto solution = tomp::ocp::solve(problem, options);
    ++statuses[tomp::ocp::to_string(solution.status)];
    EXPECT_EQ(solution.status, tomp::ocp::SolveStatus::kConverged)
        << "start " << start << ": " << solution.message;
    if (solution.converged()) {
      EXPECT_LE(solution.max_constraint_violation, options.feasibility_tolerance)
          << "start " << start;
      EXPECT_LE(solution.kkt, options.kkt_tolerance) << "start " << start;
      objectives.push_back(solution.objective);
      iterations.push_back(solution.iterations);
      at_global += std::abs(solution.objective - 1.7952) < 2e-3 ? 1 : 0;
    }
  }
  std::sort(objectives.begin(), objectives.end());
  std::sort(iterations.begin(), iterations.end());
  std::printf("random starts: %d of %d at the optimum 1.7952 (±2e-3)\n", at_global, kStarts);
  for (const auto& [status, count] : statuses) std::printf("  %-20s %d\n", status.c_str(), count);
  if (!objectives.empty()) {
    std::printf("  objective: min %.6f median %.6f max %.6f\n",
                objectives.front(),
                objectives[objectives.size() / 2],
                objectives.back());
    std::printf("  iterations: min %d median %d max %d\n",
                iterations.front(),
                iterations[iterations.size() / 2],
                iterations.back());
  }
}

}  // namespace
