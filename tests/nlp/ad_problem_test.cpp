// SPDX-License-Identifier: Apache-2.0
// nlp::make_ad_problem: exact gradients from a model generic over the scalar, and bound-only
// NLPs (no constraints), including a gradient callable that returns the 0x0 Jacobian of
// ad::jacobian of an empty vector.
#include "tomp/nlp/ad_problem.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <tomp/ad.hpp>
#include <tomp/nlp.hpp>

namespace {

using tomp::nlp::make_ad_problem;
using tomp::nlp::minimize;

struct Hs65 {
  template <class T>
  T operator()(const Eigen::Matrix<T, Eigen::Dynamic, 1>& x,
               Eigen::Matrix<T, Eigen::Dynamic, 1>& c) const {
    c[0] = 48.0 - x[0] * x[0] - x[1] * x[1] - x[2] * x[2];
    const T a = x[0] - x[1];
    const T b = x[0] + x[1] - 10.0;
    const T d = x[2] - 5.0;
    return a * a + b * b / 9.0 + d * d;
  }
};

// Many variables: the gradients need several dual passes (n > kAdDirections).
struct ChainedRosenbrock {
  template <class T>
  T operator()(const Eigen::Matrix<T, Eigen::Dynamic, 1>& x,
               Eigen::Matrix<T, Eigen::Dynamic, 1>& /*c*/) const {
    T f = 0.0;
    for (Eigen::Index i = 0; i + 1 < x.size(); ++i) {
      const T a = x[i + 1] - x[i] * x[i];
      const T b = 1.0 - x[i];
      f += 100.0 * a * a + b * b;
    }
    return f;
  }
};

TEST(AdProblem, GradientsAreExact) {
  Eigen::VectorXd lower(3), upper(3);
  lower << -4.5, -4.5, -5.0;
  upper << 4.5, 4.5, 5.0;
  const auto problem = make_ad_problem(
      Hs65{}, {.num_variables = 3, .num_inequalities = 1, .lower = lower, .upper = upper});
  Eigen::VectorXd x(3), g(3);
  x << 1.0, 2.0, 3.0;
  Eigen::MatrixXd jacobian(1, 3);
  ASSERT_TRUE(problem.gradients(x, g, jacobian));
  EXPECT_DOUBLE_EQ(g(0), 2 * (1.0 - 2.0) + 2 * (1.0 + 2.0 - 10.0) / 9.0);
  EXPECT_DOUBLE_EQ(g(1), -2 * (1.0 - 2.0) + 2 * (1.0 + 2.0 - 10.0) / 9.0);
  EXPECT_DOUBLE_EQ(g(2), 2 * (3.0 - 5.0));
  EXPECT_DOUBLE_EQ(jacobian(0, 0), -2.0);
  EXPECT_DOUBLE_EQ(jacobian(0, 1), -4.0);
  EXPECT_DOUBLE_EQ(jacobian(0, 2), -6.0);
  Eigen::VectorXd x0(3);
  x0 << -5.0, 5.0, 0.0;
  const auto summary = minimize(problem, x0, {.accuracy = 1e-10});
  EXPECT_TRUE(summary.converged());
  EXPECT_NEAR(summary.objective, 0.9535288567, 1e-8);
}

TEST(AdProblem, BoundOnlyWithSeveralPasses) {
  const int n = 20;
  const auto problem = make_ad_problem(ChainedRosenbrock{}, {.num_variables = n});
  Eigen::VectorXd x = Eigen::VectorXd::Constant(n, 0.5), g(n);
  Eigen::MatrixXd jacobian;
  ASSERT_TRUE(problem.gradients(x, g, jacobian));
  EXPECT_EQ(jacobian.rows(), 0);
  EXPECT_EQ(jacobian.cols(), n);
  // Interior entry: d/dx_i of the two terms that contain x_i.
  const double expected = 200 * (0.5 - 0.25) + (-400 * 0.5 * (0.5 - 0.25) - 2 * 0.5);
  EXPECT_DOUBLE_EQ(g(5), expected);
  const auto summary = minimize(problem, Eigen::VectorXd::Zero(n), {.max_iterations = 500});
  EXPECT_TRUE(summary.converged()) << summary.message;
  EXPECT_LT(summary.objective, 1e-8);
}

TEST(Minimize, BoundOnlyAcceptsTheEmptyJacobianOfAdJacobian) {
  // A hand-written gradient callable in the style of ad/eigen.hpp: jacobian(c) of an empty
  // vector of duals is 0x0, which minimize() takes as the 0 x n it stands for.
  tomp::nlp::NlpProblem problem;
  problem.num_variables = 2;
  problem.lower = Eigen::Vector2d(-1.0, 0.5);
  problem.upper = Eigen::Vector2d(1.0, 2.0);
  problem.functions = [](const Eigen::VectorXd& x, double& f, Eigen::VectorXd&) {
    f = (x(0) - 2.0) * (x(0) - 2.0) + (x(1) - 1.0) * (x(1) - 1.0);
    return true;
  };
  problem.gradients = [](const Eigen::VectorXd& x, Eigen::VectorXd& g, Eigen::MatrixXd& jac) {
    using D = tomp::ad::Dual<2>;
    const auto xd = tomp::ad::seed<D>(x);
    const D f = (xd(0) - 2.0) * (xd(0) - 2.0) + (xd(1) - 1.0) * (xd(1) - 1.0);
    g << f.derivative(0), f.derivative(1);
    jac = tomp::ad::jacobian(Eigen::Matrix<D, Eigen::Dynamic, 1>(0));
    return true;
  };
  const auto summary = minimize(problem, Eigen::Vector2d(0.0, 0.0));
  EXPECT_TRUE(summary.converged()) << summary.message;
  EXPECT_NEAR(summary.x(0), 1.0, 1e-8);
  EXPECT_NEAR(summary.x(1), 1.0, 1e-6);
}

}  // namespace
