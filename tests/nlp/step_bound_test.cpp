// SPDX-License-Identifier: Apache-2.0
// The optional trust box of SLSQP (SlsqpOptions::step_bound_ratio, step_bound_floor): every
// QP step, ordinary or elastic, stays within |d_i| <= ratio_i * max(|x_i|, floor_i); the box
// does not block convergence, and its multipliers are not part of the KKT check.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "hs_problems.hpp"
#include "tomp/error.hpp"
#include "tomp/nlp/minimize.hpp"
#include "tomp/nlp/slsqp.hpp"

namespace {

using testing::HasSubstr;
using tomp::nlp::minimize;
using tomp::nlp::NlpProblem;
using tomp::nlp::Slsqp;
using tomp::nlp::SlsqpOptions;
using tomp::nlp::SlsqpStatus;
using V = Eigen::VectorXd;
using M = Eigen::MatrixXd;

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Options with the box and a callback that keeps every accepted iterate.
SlsqpOptions boxed(const V& ratio, const V& floor, std::vector<V>& iterates) {
  SlsqpOptions options{.accuracy = 1e-10};
  options.step_bound_ratio = ratio;
  options.step_bound_floor = floor;
  options.callback = [&iterates](const tomp::nlp::IterationRecord& record) {
    iterates.push_back(*record.x);
  };
  return options;
}

/// True when every accepted step from the start x0 stays in the box around its origin.
void expect_steps_in_box(const V& x0,
                         const std::vector<V>& iterates,
                         const V& ratio,
                         const V& floor) {
  V previous = x0;
  for (std::size_t k = 0; k < iterates.size(); ++k) {
    for (Eigen::Index i = 0; i < x0.size(); ++i) {
      const double limit = ratio(i) * std::max(std::abs(previous(i)), floor(i));
      EXPECT_LE(std::abs(iterates[k](i) - previous(i)), limit * (1.0 + 1e-12))
          << "iteration " << k + 1 << ", x[" << i << "]";
    }
    previous = iterates[k];
  }
}

// min (x0 - 200)^2 + (x1 + 50)^2 s.t. 100 - x0 >= 0: the optimum (100, -50) lies far from
// the start (1, 0); the constraint is active there with multiplier 200.
NlpProblem far_optimum() {
  NlpProblem problem{2, 0, 1, {}, {}, {}, {}};
  problem.functions = [](const V& x, double& f, V& c) {
    f = (x(0) - 200.0) * (x(0) - 200.0) + (x(1) + 50.0) * (x(1) + 50.0);
    c << 100.0 - x(0);
    return true;
  };
  problem.gradients = [](const V& x, V& g, M& a) {
    g << 2.0 * (x(0) - 200.0), 2.0 * (x(1) + 50.0);
    a << -1.0, 0.0;
    return true;
  };
  return problem;
}

TEST(SlsqpStepBound, LimitsEveryStepAndStillConvergesToTheSameKktPoint) {
  const V x0 = (V(2) << 1.0, 0.0).finished();
  const auto free = minimize(far_optimum(), x0, {.accuracy = 1e-10});
  ASSERT_EQ(free.status, SlsqpStatus::kConverged) << free.message;

  const V ratio = (V(2) << 0.5, kInf).finished();  // x1 is not boxed
  const V floor = V::Ones(2);
  std::vector<V> iterates;
  const auto summary = minimize(far_optimum(), x0, boxed(ratio, floor, iterates));
  ASSERT_EQ(summary.status, SlsqpStatus::kConverged) << summary.message;
  // x0 at its active constraint; x1 to what the stopping test resolves: a change of f below
  // accuracy * |f| = 1e-6 leaves (x1 + 50)^2 ~ 1e-6.
  EXPECT_NEAR(summary.x(0), 100.0, 1e-9);
  EXPECT_NEAR(summary.x(1), -50.0, 1e-3);
  // The box is not a constraint: the multiplier is the problem's and the KKT check passed.
  ASSERT_EQ(summary.multipliers.size(), 1);
  EXPECT_NEAR(summary.multipliers(0), free.multipliers(0), 1e-6 * 200.0);
  EXPECT_LE(summary.kkt_measure, SlsqpOptions{}.kkt_tolerance);
  // 1 -> 100 at most 1.5-fold per step takes more than the unbounded solve's iterations.
  expect_steps_in_box(x0, iterates, ratio, floor);
  EXPECT_GE(summary.iterations, 12);
  EXPECT_GT(summary.iterations, free.iterations);
}

TEST(SlsqpStepBound, TheFloorLetsAVariableAtZeroMove) {
  const V x0 = (V(2) << 0.0, 0.0).finished();
  const V ratio = V::Constant(2, 0.5);
  const V floor = V::Constant(2, 4.0);
  std::vector<V> iterates;
  const auto summary = minimize(far_optimum(), x0, boxed(ratio, floor, iterates));
  ASSERT_EQ(summary.status, SlsqpStatus::kConverged) << summary.message;
  EXPECT_NEAR(summary.x(0), 100.0, 1e-6);
  ASSERT_FALSE(iterates.empty());
  EXPECT_NEAR(std::abs(iterates.front()(0)), 2.0, 1e-12);  // 0.5 * max(0, 4): the box edge
  expect_steps_in_box(x0, iterates, ratio, floor);
}

TEST(SlsqpStepBound, ElasticStepsStayInTheBoxToo) {
  // x >= 1 and x <= 0 (inconsistent): every step comes from the elastic QP.
  NlpProblem problem{1, 0, 2, {}, {}, {}, {}};
  problem.functions = [](const V& x, double& f, V& c) {
    f = x(0) * x(0);
    c << x(0) - 1.0, -x(0);
    return true;
  };
  problem.gradients = [](const V& x, V& g, M& a) {
    g << 2.0 * x(0);
    a << 1.0, -1.0;
    return true;
  };
  const V x0 = V::Constant(1, 40.0);
  const V ratio = V::Constant(1, 0.25);
  const V floor = V::Ones(1);
  std::vector<V> iterates;
  const auto summary = minimize(problem, x0, boxed(ratio, floor, iterates));
  EXPECT_EQ(summary.status, SlsqpStatus::kInfeasible) << summary.message;
  EXPECT_LE(summary.x(0), 1.0 + 1e-9);
  EXPECT_GE(iterates.size(), 5u);  // 40 -> [0, 1] by at most a quarter per step
  expect_steps_in_box(x0, iterates, ratio, floor);
  for (const auto& record : summary.records) EXPECT_TRUE(record.inconsistent_linearization);
}

TEST(SlsqpStepBound, HsSetConvergesWithABoxOnEveryVariable) {
  // A box on every variable (ratio 1: a variable at most doubles or vanishes per step; 0.5)
  // never blocks convergence: it is relative, so inactive near a solution. Every problem
  // ends at a KKT point with the objective of the solve without the box, within 10 times the
  // accuracy (the stopping test compares changes of f with accuracy * max(1, |f|)).
  const SlsqpOptions plain;
  for (const auto& p : tomp::testing::hs_problems()) {
    NlpProblem problem{p.n, p.num_equalities, p.num_inequalities, p.lower, p.upper, {}, {}};
    problem.functions = [&p](const V& x, double& f, V& c) {
      p.functions(x, f, c);
      return true;
    };
    problem.gradients = [&p](const V& x, V& g, M& a) {
      p.gradients(x, g, a);
      return true;
    };
    const auto reference = minimize(problem, p.x0, plain);
    ASSERT_EQ(reference.status, SlsqpStatus::kConverged) << p.name;
    for (const double ratio : {1.0, 0.5}) {
      SlsqpOptions options;
      options.step_bound_ratio = V::Constant(p.n, ratio);
      const auto summary = minimize(problem, p.x0, options);
      EXPECT_EQ(summary.status, SlsqpStatus::kConverged) << p.name << ": " << summary.message;
      EXPECT_LE(summary.kkt_measure, plain.kkt_tolerance) << p.name;
      EXPECT_LE(summary.max_constraint_violation, plain.feasibility_tolerance) << p.name;
      EXPECT_NEAR(summary.objective,
                  reference.objective,
                  10.0 * plain.accuracy * std::max(1.0, std::abs(reference.objective)))
          << p.name << ", ratio " << ratio;
    }
  }
}

TEST(SlsqpStepBound, BadBoxOptionsAreRejected) {
  EXPECT_TRUE(SlsqpOptions{.step_bound_ratio = V::Constant(2, kInf)}.validation_errors().empty());
  EXPECT_THAT(SlsqpOptions{.step_bound_ratio = V::Zero(2)}.validation_errors(),
              testing::Contains(HasSubstr("step_bound_ratio[0]")));
  EXPECT_THAT(SlsqpOptions{.step_bound_ratio = V::Constant(1, std::nan(""))}.validation_errors(),
              testing::Contains(HasSubstr("step_bound_ratio[0]")));
  EXPECT_THAT((SlsqpOptions{.step_bound_ratio = V::Ones(2), .step_bound_floor = V::Ones(3)})
                  .validation_errors(),
              testing::Contains(HasSubstr("step_bound_floor: 3 entries")));
  EXPECT_THAT((SlsqpOptions{.step_bound_ratio = V::Ones(2), .step_bound_floor = V::Zero(2)})
                  .validation_errors(),
              testing::Contains(HasSubstr("step_bound_floor[1]")));
  EXPECT_THAT([] { Slsqp(3, 0, 0, V(), V(), SlsqpOptions{.step_bound_ratio = V::Ones(2)}); },
              testing::ThrowsMessage<tomp::InvalidArgument>(HasSubstr("step_bound_ratio: size 2")));
}

}  // namespace
