// SPDX-License-Identifier: Apache-2.0
// Scaling of the shooting NLP from its first derivatives (SolveOptions::derivative_scaling,
// src/ocp/scaling.hpp): the factors, the wrapper around the NLP, and solves whose results
// and tolerances are in the transcription's units with the scaling on.
#include "src/ocp/scaling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <tomp/tomp.hpp>
#include <vector>

namespace {

using tomp::ocp::Problem;
using tomp::ocp::SolveOptions;
using tomp::ocp::detail::NlpScaling;

TEST(OcpScaling, ObjectiveAndLargeRowsAreDividedByTheirLargestDerivative) {
  const Eigen::Vector3d g(0.5, -4.0, 1.0);
  Eigen::MatrixXd jacobian(3, 3);
  jacobian << 10.0, -20.0, 0.0,  // large: divided by 20
      0.1, 0.2, -0.3,            // small: never scaled up
      0.0, 0.0, 0.0;             // no derivative at the start: 1
  const auto scaling = NlpScaling::from_derivatives(g, jacobian);
  EXPECT_DOUBLE_EQ(scaling.objective(), 0.25);
  EXPECT_DOUBLE_EQ(scaling.rows()[0], 1.0 / 20.0);
  EXPECT_DOUBLE_EQ(scaling.rows()[1], 1.0);
  EXPECT_DOUBLE_EQ(scaling.rows()[2], 1.0);
  // The solver's feasibility tolerance bounds the unscaled violation of every row.
  EXPECT_DOUBLE_EQ(scaling.solver_feasibility_tolerance(1e-6), 1e-6 / 20.0);
}

TEST(OcpScaling, FactorsAreClampedAndASmallObjectiveGradientIsScaledUp) {
  Eigen::MatrixXd jacobian(1, 2);
  jacobian << 1e9, 1.0;
  const auto tiny = NlpScaling::from_derivatives(Eigen::Vector2d(1e-9, 0.0), jacobian);
  EXPECT_DOUBLE_EQ(tiny.objective(), NlpScaling::kMaxFactor);
  EXPECT_DOUBLE_EQ(tiny.rows()[0], 1.0 / NlpScaling::kMaxFactor);
  const auto small = NlpScaling::from_derivatives(Eigen::Vector2d(0.05, 0.0), jacobian);
  EXPECT_DOUBLE_EQ(small.objective(), 20.0);
  const auto zero = NlpScaling::from_derivatives(Eigen::Vector2d::Zero(), jacobian);
  EXPECT_DOUBLE_EQ(zero.objective(), 1.0);
  const auto identity = NlpScaling::identity(4);
  EXPECT_DOUBLE_EQ(identity.objective(), 1.0);
  EXPECT_EQ(identity.rows(), Eigen::VectorXd::Ones(4));
  EXPECT_DOUBLE_EQ(identity.solver_feasibility_tolerance(1e-6), 1e-6);
}

// f = x0^2 + 10 x1, c = (100 x0 - x1, x0 + x1 - 1): the wrapper scales values and
// derivatives, answers the start's derivatives from the ones given and keeps the last
// evaluation unscaled.
TEST(OcpScaling, TheWrappedNlpIsScaledAndReusesTheStartDerivatives) {
  int gradient_calls = 0;
  tomp::nlp::NlpProblem inner{2, 1, 1, Eigen::Vector2d(-5, -5), Eigen::Vector2d(5, 5), {}, {}};
  inner.functions = [](const Eigen::VectorXd& x, double& f, Eigen::VectorXd& c) {
    f = x[0] * x[0] + 10.0 * x[1];
    c << 100.0 * x[0] - x[1], x[0] + x[1] - 1.0;
    return true;
  };
  inner.gradients = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g, Eigen::MatrixXd& a) {
    ++gradient_calls;
    g << 2.0 * x[0], 10.0;
    a << 100.0, -1.0, 1.0, 1.0;
    return true;
  };
  const Eigen::Vector2d start(1.0, 2.0);
  Eigen::VectorXd g0(2);
  Eigen::MatrixXd a0(2, 2);
  ASSERT_TRUE(inner.gradients(start, g0, a0));
  const auto scaling = NlpScaling::from_derivatives(g0, a0);
  ASSERT_DOUBLE_EQ(scaling.objective(), 0.1);
  ASSERT_DOUBLE_EQ(scaling.rows()[0], 0.01);
  ASSERT_DOUBLE_EQ(scaling.rows()[1], 1.0);
  const auto outer = scaling.wrap(inner, start, g0, a0);
  EXPECT_EQ(outer.lower, inner.lower);
  EXPECT_EQ(outer.upper, inner.upper);

  Eigen::VectorXd g(2);
  Eigen::MatrixXd a(2, 2);
  ASSERT_TRUE(outer.gradients(start, g, a));
  EXPECT_EQ(gradient_calls, 1);  // answered from g0 and a0
  EXPECT_DOUBLE_EQ(g[0], 0.2);
  EXPECT_DOUBLE_EQ(g[1], 1.0);
  EXPECT_DOUBLE_EQ(a(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(a(0, 1), -0.01);
  EXPECT_DOUBLE_EQ(a(1, 1), 1.0);
  const Eigen::Vector2d other(3.0, 0.0);
  ASSERT_TRUE(outer.gradients(other, g, a));
  EXPECT_EQ(gradient_calls, 2);
  EXPECT_DOUBLE_EQ(g[0], 0.6);

  double f = 0.0;
  Eigen::VectorXd c(2);
  ASSERT_TRUE(outer.functions(other, f, c));
  EXPECT_DOUBLE_EQ(f, 0.9);
  EXPECT_DOUBLE_EQ(c[0], 3.0);
  EXPECT_DOUBLE_EQ(c[1], 2.0);
  const auto last = scaling.last_evaluation(other);
  ASSERT_TRUE(last.has_value());
  EXPECT_DOUBLE_EQ(last->objective, 9.0);
  EXPECT_DOUBLE_EQ(last->constraints[0], 300.0);
  EXPECT_FALSE(scaling.last_evaluation(start).has_value());
}

// Minimum energy to x(1) = 1 at rest, with the end condition written as 1000 (x(1) - 1) = 0:
// a row whose derivatives are ~1e3 times the objective's. The solver's feasibility tolerance
// must then bound the unscaled row, and the result is the one without scaling.
Problem badly_scaled_transfer() {
  Problem problem;
  problem.add_state("x", {.initial = 0.0});
  problem.add_state("v", {.initial = 0.0, .final = 0.0});
  problem.add_control("u", {.guess = 0.0, .knots = 21});
  problem.set_dynamics([](const auto&, const auto& z, const auto& u, const auto&, auto& dz) {
    dz[0] = z[1];
    dz[1] = u[0];
  });
  problem.set_lagrange_cost(
      [](const auto&, const auto&, const auto& u, const auto&) { return 0.5 * u[0] * u[0]; });
  problem.add_boundary_constraint("1000 (x(1) - 1)",
                                  [](const auto& end) { return 1000.0 * (end.final(0) - 1.0); },
                                  {.equals = 0.0});
  return problem;
}

TEST(OcpScaling, ASolveWithScalingMeetsTheTolerancesInTheUnscaledUnits) {
  const Problem problem = badly_scaled_transfer();
  const auto plain = tomp::ocp::solve(problem, {.check_solution = false});
  std::vector<tomp::ocp::IterationProgress> history;
  SolveOptions options{.derivative_scaling = true, .check_solution = false};
  options.callback = [&](const tomp::ocp::IterationProgress& progress) {
    history.push_back(progress);
    return tomp::nlp::CallbackAction::kContinue;
  };
  const auto scaled = tomp::ocp::solve(problem, options);
  ASSERT_TRUE(plain.converged()) << plain.message;
  ASSERT_TRUE(scaled.converged()) << scaled.message;
  EXPECT_NEAR(scaled.objective, plain.objective, 1e-6 * std::abs(plain.objective));
  EXPECT_LE(scaled.max_constraint_violation, options.feasibility_tolerance);
  // The progress records are unscaled too: the last one is the final point.
  ASSERT_FALSE(history.empty());
  EXPECT_DOUBLE_EQ(history.back().objective, scaled.objective);
  EXPECT_DOUBLE_EQ(history.back().violation, scaled.max_constraint_violation);
  EXPECT_EQ(history.back().x.size(), scaled.x.size());
}

TEST(OcpScaling, MaximizationKeepsTheStatedSign) {
  Problem problem = badly_scaled_transfer();
  problem.set_lagrange_cost(
      [](const auto&, const auto&, const auto& u, const auto&) { return -0.5 * u[0] * u[0]; });
  problem.set_maximize(true);
  const auto plain = tomp::ocp::solve(problem, {.check_solution = false});
  const auto scaled =
      tomp::ocp::solve(problem, {.derivative_scaling = true, .check_solution = false});
  ASSERT_TRUE(plain.converged()) << plain.message;
  ASSERT_TRUE(scaled.converged()) << scaled.message;
  EXPECT_LT(scaled.objective, 0.0);
  EXPECT_NEAR(scaled.objective, plain.objective, 1e-6 * std::abs(plain.objective));
}

}  // namespace
