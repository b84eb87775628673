// SPDX-License-Identifier: Apache-2.0
// Static NLP files: variables, bounds, objective sense, constraint rows in NlpProblem's order
// (equalities first, then c >= 0), exact gradients, options, and solves to f*.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <tomp/loader/problem_file.hpp>
#include <tomp/nlp.hpp>

namespace {

using tomp::loader::NlpFile;

NlpFile load(const std::string& text, std::vector<tomp::loader::Override> overrides = {}) {
  auto file = tomp::loader::parse_problem_file(text, "n.toml", overrides);
  EXPECT_FALSE(file.is_ocp());
  return std::get<NlpFile>(std::move(file.content));
}

const char* kMixed = R"toml(
title = "HS14-like"
[constants]
w = 2.0
[variables]
x1 = { guess = 2.0 }
x2 = { guess = 2.0, lower = "-w", upper = 5 }
[definitions]
r = "x1 - 2*x2"
[objective]
minimize = "(x1 - 2)^2 + (x2 - 1)^2"
[[constraints]]
expr = "-x1^2/4 - x2^2 + 1"
lower = 0
[[constraints]]
expr = "r"
equals = -1
[[constraints]]
expr = "x1 + x2"
lower = -10
upper = 10
[options]
tolerance = 1e-10
max_line_search_trials = 20
)toml";

TEST(NlpFile, Layout) {
  const NlpFile file = load(kMixed);
  EXPECT_EQ(file.variable_names, (std::vector<std::string>{"x1", "x2"}));
  EXPECT_EQ(file.guess, Eigen::Vector2d(2.0, 2.0));
  EXPECT_EQ(file.problem.lower(1), -2.0);
  EXPECT_EQ(file.problem.upper(1), 5.0);
  EXPECT_TRUE(std::isinf(file.problem.lower(0)));
  EXPECT_EQ(file.problem.num_equalities, 1);
  EXPECT_EQ(file.problem.num_inequalities, 3);
  EXPECT_EQ(file.constraint_names,
            (std::vector<std::string>{
                "r = -1", "-x1^2/4 - x2^2 + 1 >= 0", "x1 + x2 >= -10", "x1 + x2 <= 10"}));
  EXPECT_EQ(file.options.accuracy, 1e-10);
  EXPECT_EQ(file.options.max_iterations, 200);
  EXPECT_EQ(file.options.max_line_search_trials, 20);
  Eigen::VectorXd c(4);
  double f = 0.0;
  ASSERT_TRUE(file.problem.functions(Eigen::Vector2d(1.0, 3.0), f, c));
  EXPECT_DOUBLE_EQ(f, 1.0 + 4.0);
  EXPECT_DOUBLE_EQ(c(0), 1.0 - 6.0 + 1.0);
  EXPECT_DOUBLE_EQ(c(1), -0.25 - 9.0 + 1.0);
  EXPECT_DOUBLE_EQ(c(2), 4.0 + 10.0);
  EXPECT_DOUBLE_EQ(c(3), 10.0 - 4.0);
  Eigen::VectorXd g(2);
  Eigen::MatrixXd jacobian(4, 2);
  ASSERT_TRUE(file.problem.gradients(Eigen::Vector2d(1.0, 3.0), g, jacobian));
  EXPECT_DOUBLE_EQ(g(0), -2.0);
  EXPECT_DOUBLE_EQ(g(1), 4.0);
  EXPECT_DOUBLE_EQ(jacobian(0, 1), -2.0);
  EXPECT_DOUBLE_EQ(jacobian(1, 0), -0.5);
  EXPECT_DOUBLE_EQ(jacobian(3, 0), -1.0);
}

TEST(NlpFile, SolvesToTheKnownOptimum) {
  const NlpFile file = load(kMixed);
  const auto summary = tomp::nlp::minimize(file.problem, file.guess, file.options);
  EXPECT_TRUE(summary.converged()) << summary.message;
  EXPECT_NEAR(summary.objective, 1.393464981, 1e-8);  // HS14's f*
}

TEST(NlpFile, MaximizeNegatesTheMinimizedObjective) {
  const NlpFile file = load(R"toml(
[variables]
x = { guess = 0.0, lower = -1, upper = 3 }
[objective]
maximize = "-(x - 1)^2 + 4"
)toml");
  EXPECT_TRUE(file.maximize);
  const auto summary = tomp::nlp::minimize(file.problem, file.guess, file.options);
  EXPECT_TRUE(summary.converged());
  EXPECT_NEAR(-summary.objective, 4.0, 1e-10);
  EXPECT_NEAR(summary.x(0), 1.0, 1e-6);
}

TEST(NlpFile, BoundOnlyRosenbrock) {
  const NlpFile file = load(R"toml(
[variables]
x1 = { guess = -2.0 }
x2 = { guess = 1.0, lower = -1.5 }
[objective]
minimize = "100*(x2 - x1^2)^2 + (1 - x1)^2"
[options]
tolerance = 1e-12
)toml");
  EXPECT_EQ(file.problem.num_equalities + file.problem.num_inequalities, 0);
  const auto summary = tomp::nlp::minimize(file.problem, file.guess, file.options);
  EXPECT_TRUE(summary.converged()) << summary.message;
  EXPECT_LT(summary.objective, 1e-10);
}

TEST(NlpFile, GradientsOption) {
  const NlpFile exact = load(kMixed);
  EXPECT_TRUE(static_cast<bool>(exact.problem.gradients));
  const NlpFile forward = load(kMixed, {{"gradients", "forward"}});
  EXPECT_FALSE(static_cast<bool>(forward.problem.gradients));
  EXPECT_FALSE(forward.options.central_differences);
  const NlpFile central = load(kMixed, {{"gradients", "central"}, {"max_iterations", "50"}});
  EXPECT_TRUE(central.options.central_differences);
  EXPECT_EQ(central.options.max_iterations, 50);
  const auto summary = tomp::nlp::minimize(central.problem, central.guess, central.options);
  EXPECT_NEAR(summary.objective, 1.393464981, 1e-6);
}

TEST(NlpFile, OverrideOfAConstant) {
  const NlpFile file = load(kMixed, {{"w", "0.5"}});
  EXPECT_EQ(file.problem.lower(1), -0.5);
}

}  // namespace
