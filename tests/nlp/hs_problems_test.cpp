// SPDX-License-Identifier: Apache-2.0
// Every Hock–Schittkowski problem of hs-problems.md: the hand-derived gradients agree with
// central differences, and SLSQP reaches f* (pass criterion of hs-problems.md) from the
// standard start, with analytic and with finite-difference gradients, never evaluating
// outside the bounds.
#include "hs_problems.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tomp/nlp/minimize.hpp"

namespace {

using tomp::testing::HsProblem;

class HsProblemTest : public ::testing::TestWithParam<HsProblem> {};

// A point near x0 moved strictly inside the bounds (derivative checks need both sides).
Eigen::VectorXd interior_point(const HsProblem& p, const Eigen::VectorXd& x) {
  Eigen::VectorXd y = x;
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    const double lo = p.lower(i), hi = p.upper(i);
    if (std::isfinite(lo) && std::isfinite(hi)) {
      y(i) = std::clamp(y(i), lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo));
    } else if (std::isfinite(lo)) {
      y(i) = std::max(y(i), lo + 0.5);
    } else if (std::isfinite(hi)) {
      y(i) = std::min(y(i), hi - 0.5);
    }
  }
  return y;
}

TEST_P(HsProblemTest, AnalyticGradientsMatchCentralDifferences) {
  const HsProblem& p = GetParam();
  for (int point = 0; point < 2; ++point) {
    // x0 (moved inside the bounds) and a perturbed point.
    Eigen::VectorXd x = interior_point(p, p.x0);
    if (point == 1) {
      for (Eigen::Index i = 0; i < x.size(); ++i) x(i) += 0.01 * static_cast<double>(i + 1);
      x = interior_point(p, x);
    }
    Eigen::VectorXd g;
    Eigen::MatrixXd a;
    p.gradients(x, g, a);
    ASSERT_EQ(g.size(), p.n);
    ASSERT_EQ(a.rows(), p.m());
    ASSERT_EQ(a.cols(), p.n);
    for (Eigen::Index i = 0; i < p.n; ++i) {
      const double h = 1e-6 * std::max(1.0, std::abs(x(i)));
      Eigen::VectorXd xp = x, xm = x;
      xp(i) += h;
      xm(i) -= h;
      double fp = 0.0, fm = 0.0;
      Eigen::VectorXd cp, cm;
      p.functions(xp, fp, cp);
      p.functions(xm, fm, cm);
      const double dg = (fp - fm) / (2.0 * h);
      EXPECT_NEAR(g(i), dg, 1e-6 * std::max(1.0, std::abs(dg))) << p.name << " df/dx" << i + 1;
      for (Eigen::Index j = 0; j < p.m(); ++j) {
        const double dc = (cp(j) - cm(j)) / (2.0 * h);
        EXPECT_NEAR(a(j, i), dc, 1e-6 * std::max(1.0, std::abs(dc)))
            << p.name << " dc" << j + 1 << "/dx" << i + 1;
      }
    }
  }
}

void solve_and_check(const HsProblem& p, bool analytic) {
  int outside = 0;
  int evaluations = 0;
  auto inside = [&p](const Eigen::VectorXd& x) {
    return ((x.array() >= p.lower.array()) && (x.array() <= p.upper.array())).all();
  };
  tomp::nlp::NlpProblem problem{
      p.n, p.num_equalities, p.num_inequalities, p.lower, p.upper, {}, {}};
  problem.functions = [&](const Eigen::VectorXd& x, double& f, Eigen::VectorXd& c) {
    ++evaluations;
    if (!inside(x)) ++outside;
    p.functions(x, f, c);
    return true;
  };
  if (analytic) {
    problem.gradients = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g, Eigen::MatrixXd& a) {
      if (!inside(x)) ++outside;
      p.gradients(x, g, a);
      return true;
    };
  }
  const auto summary = tomp::nlp::minimize(problem, p.x0, tomp::nlp::SlsqpOptions{});
  double f = 0.0;
  Eigen::VectorXd c;
  p.functions(summary.x, f, c);
  const double violation = tomp::testing::hs_max_violation(p, c);
  EXPECT_EQ(summary.status, tomp::nlp::SlsqpStatus::kConverged)
      << p.name << ": " << summary.brief_report() << " / " << summary.message;
  EXPECT_TRUE(tomp::testing::hs_solved(p, f, violation))
      << p.name << (analytic ? " analytic" : " finite differences") << ": f = " << f
      << " f* = " << p.f_star << " violation = " << violation;
  EXPECT_NEAR(summary.objective, f, 1e-12 * std::max(1.0, std::abs(f)));
  EXPECT_NEAR(summary.max_constraint_violation, violation, 1e-12);
  EXPECT_EQ(outside, 0) << p.name << ": evaluations outside the bounds";
  EXPECT_TRUE(inside(summary.x));
  EXPECT_LE(summary.kkt_measure, tomp::nlp::SlsqpOptions{}.kkt_tolerance) << p.name;
  EXPECT_EQ(summary.multipliers.size(), p.m());
  EXPECT_EQ(summary.function_evaluations + summary.finite_difference_evaluations, evaluations);
  if (!analytic) {
    EXPECT_GT(summary.finite_difference_evaluations, 0);
  }
}

TEST_P(HsProblemTest, ConvergesWithAnalyticGradients) { solve_and_check(GetParam(), true); }

TEST_P(HsProblemTest, ConvergesWithFiniteDifferenceGradients) {
  solve_and_check(GetParam(), false);
}

INSTANTIATE_TEST_SUITE_P(Hs,
                         HsProblemTest,
                         ::testing::ValuesIn(tomp::testing::hs_problems()),
                         [](const ::testing::TestParamInfo<HsProblem>& param) {
                           return param.param.name;
                         });

}  // namespace
