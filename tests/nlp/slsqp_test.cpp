// SPDX-License-Identifier: Apache-2.0
// Tests of the SLSQP solver beyond the HS set: the reverse-communication protocol, options and
// summary, and each known weakness of Kraft's code listed in slsqp.md §12.
#include "tomp/nlp/slsqp.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "hs_problems.hpp"
#include "tomp/error.hpp"
#include "tomp/nlp/minimize.hpp"

namespace {

using testing::HasSubstr;
using tomp::nlp::minimize;
using tomp::nlp::NlpProblem;
using tomp::nlp::Request;
using tomp::nlp::Slsqp;
using tomp::nlp::SlsqpOptions;
using tomp::nlp::SlsqpStatus;
using tomp::testing::nlp_problem_of;
using V = Eigen::VectorXd;
using M = Eigen::MatrixXd;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

tomp::testing::HsProblem hs(const std::string& name) {
  for (auto& p : tomp::testing::hs_problems())
    if (p.name == name) return p;
  throw std::runtime_error("no problem " + name);
}

// --- Reverse communication -------------------------------------------------------------

TEST(SlsqpReverseCommunication, FollowsTheRequestProtocolOnHs65) {
  const auto p = hs("HS65");
  Slsqp solver(p.n, p.num_equalities, p.num_inequalities, p.lower, p.upper);
  Request request = solver.start(p.x0);
  EXPECT_EQ(request, Request::kEvaluateAll);
  EXPECT_TRUE(solver.summary().start_point_clipped);
  EXPECT_EQ(solver.summary().status, SlsqpStatus::kRunning);
  V last_function_x;
  int steps = 0;
  while (request != Request::kDone && steps < 1000) {
    const V x = solver.x();
    EXPECT_TRUE(((x.array() >= p.lower.array()) && (x.array() <= p.upper.array())).all());
    if (request == Request::kEvaluateGradients) {
      // Gradients are only asked at the point whose f and c were just supplied.
      EXPECT_EQ(x, last_function_x);
    }
    if (request != Request::kEvaluateGradients) {
      double f = 0.0;
      V c;
      p.functions(x, f, c);
      solver.set_functions(f, c);
      last_function_x = x;
    }
    if (request != Request::kEvaluateFunctions) {
      V g;
      M a;
      p.gradients(x, g, a);
      solver.set_gradients(g, a);
    }
    EXPECT_EQ(solver.pending_request(), request);
    request = solver.resume();
    EXPECT_NE(request, Request::kEvaluateAll);  // only the start asks for everything
    ++steps;
  }
  const auto& summary = solver.summary();
  ASSERT_EQ(summary.status, SlsqpStatus::kConverged) << summary.message;
  EXPECT_NEAR(summary.objective, p.f_star, 1e-6);
  EXPECT_EQ(solver.x(), summary.x);
  EXPECT_GE(summary.wall_seconds, 0.0);
}

TEST(SlsqpReverseCommunication, ResumeWithoutTheRequestedValuesThrows) {
  Slsqp solver(2, 0, 0, V(), V());
  EXPECT_THROW(solver.resume(), tomp::InvalidArgument);  // not started
  solver.start(V::Zero(2));
  solver.set_functions(1.0, V(0));
  EXPECT_THROW(solver.resume(), tomp::InvalidArgument);  // gradients missing
}

TEST(SlsqpReverseCommunication, WrongSizesThrowNamingTheItem) {
  Slsqp solver(2, 1, 1, V(), V());
  EXPECT_THAT([&] { solver.start(V::Zero(3)); },
              testing::ThrowsMessage<tomp::InvalidArgument>(HasSubstr("x0")));
  solver.start(V::Zero(2));
  EXPECT_THAT([&] { solver.set_functions(0.0, V::Zero(1)); },
              testing::ThrowsMessage<tomp::InvalidArgument>(HasSubstr("c: size 1, expected 2")));
  EXPECT_THAT([&] { solver.set_gradients(V::Zero(2), M::Zero(2, 3)); },
              testing::ThrowsMessage<tomp::InvalidArgument>(HasSubstr("jacobian")));
  EXPECT_THAT([&] { solver.set_gradients(V::Zero(1), M::Zero(2, 2)); },
              testing::ThrowsMessage<tomp::InvalidArgument>(HasSubstr("g: size")));
}

// --- Contract errors (§12.12) -------------------------------------------------------------

TEST(SlsqpContract, MoreEqualitiesThanVariablesIsRejectedBeforeStarting) {
  EXPECT_THAT([] { Slsqp(2, 3, 0, V(), V()); },
              testing::ThrowsMessage<tomp::InvalidArgument>(HasSubstr("num_equalities")));
  NlpProblem problem{1,
                     2,
                     0,
                     {},
                     {},
                     [](const V&, double& f, V& c) {
                       f = 0.0;
                       c.setZero();
                       return true;
                     },
                     {}};
  EXPECT_THROW(minimize(problem, V::Zero(1)), tomp::InvalidArgument);
}

TEST(SlsqpContract, BadBoundsThrowNamingTheVariable) {
  V lower(2), upper(2);
  lower << 0, 2;
  upper << 1, 1;
  EXPECT_THAT([&] { Slsqp(2, 0, 0, lower, upper); },
              testing::ThrowsMessage<tomp::InvalidArgument>(HasSubstr("x[1]")));
  EXPECT_THAT([&] { Slsqp(2, 0, 0, V::Zero(3), V()); },
              testing::ThrowsMessage<tomp::InvalidArgument>(HasSubstr("lower: size 3")));
  EXPECT_THAT([&] { Slsqp(2, 0, 0, V(), V::Constant(1, 1.0)); },
              testing::ThrowsMessage<tomp::InvalidArgument>(HasSubstr("upper: size 1")));
  EXPECT_THAT([&] { Slsqp(0, 0, 0, V(), V()); },
              testing::ThrowsMessage<tomp::InvalidArgument>(HasSubstr("num_variables")));
  EXPECT_THAT([&] { Slsqp(2, 0, -1, V(), V()); },
              testing::ThrowsMessage<tomp::InvalidArgument>(HasSubstr("num_inequalities")));
  V nan_lower = V::Zero(2);
  nan_lower(0) = kNaN;
  EXPECT_THAT([&] { Slsqp(2, 0, 0, nan_lower, V()); },
              testing::ThrowsMessage<tomp::InvalidArgument>(HasSubstr("x[0]")));
}

TEST(SlsqpContract, MinimizeRequiresTheFunctionCallable) {
  NlpProblem problem{2, 0, 0, {}, {}, {}, {}};
  EXPECT_THAT([&] { minimize(problem, V::Zero(2)); },
              testing::ThrowsMessage<tomp::InvalidArgument>(HasSubstr("functions")));
}

TEST(SlsqpOptions, ValidateReportsEveryProblemAtOnce) {
  SlsqpOptions options{.accuracy = -1e-6, .max_iterations = 0};  // acc < 0 was Kraft's exact search
  const auto errors = options.validation_errors();
  EXPECT_EQ(errors.size(), 2u);
  EXPECT_THAT([&] { options.validate(); },
              testing::ThrowsMessage<tomp::InvalidArgument>(
                  testing::AllOf(HasSubstr("accuracy"), HasSubstr("max_iterations"))));
  EXPECT_TRUE(SlsqpOptions{}.validation_errors().empty());
  EXPECT_THROW(Slsqp(1, 0, 0, V(), V(), SlsqpOptions{.armijo_factor = 1.5}), tomp::InvalidArgument);
}

// --- Summary --------------------------------------------------------------------------------

TEST(SlsqpSummary, StatusNamesAreDistinctAndReportsReadable) {
  std::set<std::string> names;
  for (int s = 0; s <= static_cast<int>(SlsqpStatus::kUnbounded); ++s)
    names.insert(std::string(tomp::nlp::to_string(static_cast<SlsqpStatus>(s))));
  EXPECT_EQ(names.size(), static_cast<std::size_t>(SlsqpStatus::kUnbounded) + 1);
  const auto summary = minimize(nlp_problem_of(hs("HS35")), hs("HS35").x0);
  EXPECT_EQ(summary.brief_report().find('\n'), std::string::npos);
  EXPECT_THAT(summary.brief_report(), HasSubstr("Converged"));
  EXPECT_THAT(summary.full_report(), HasSubstr(summary.message));
  EXPECT_THAT(summary.full_report(), HasSubstr("gradient evaluations"));
  const tomp::nlp::SlsqpSummary empty;
  EXPECT_TRUE(std::isnan(empty.objective));
  EXPECT_EQ(empty.status, SlsqpStatus::kNotStarted);
}

TEST(SlsqpSummary, CallbackSeesEveryIteration) {
  std::vector<tomp::nlp::IterationRecord> seen;
  SlsqpOptions options;
  options.callback = [&seen](const tomp::nlp::IterationRecord& r) { seen.push_back(r); };
  const auto summary = minimize(nlp_problem_of(hs("HS14")), hs("HS14").x0, options);
  ASSERT_EQ(summary.status, SlsqpStatus::kConverged);
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.size(), summary.records.size());
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GT(seen[i].iteration, seen[i - 1].iteration);
  for (const auto& r : seen) {
    EXPECT_GT(r.step_length, 0.0);
    EXPECT_LE(r.step_length, 1.0);
    EXPECT_GE(r.line_search_trials, 1);
  }
  EXPECT_NEAR(seen.back().objective, summary.objective, 1e-14);
}

// --- §12.1 and §12.14: bounds --------------------------------------------------------------

TEST(SlsqpWeakness, IteratesNeverLeaveTheBounds) {
  // The unconstrained minimum (10, -10) lies far outside the box; aggressive first steps.
  V lower(2), upper(2);
  lower << -1, -1;
  upper << 1, 1;
  int outside = 0;
  NlpProblem problem{2, 0, 1, lower, upper, {}, {}};
  problem.functions = [&](const V& x, double& f, V& c) {
    if ((x.array() < lower.array()).any() || (x.array() > upper.array()).any()) ++outside;
    f = 1e3 * (x(0) - 10.0) * (x(0) - 10.0) + (x(1) + 10.0) * (x(1) + 10.0);
    c(0) = 1.0 - x(0) * x(0) - x(1) * x(1) + 0.5;  // a circle slightly larger than the box corner
    return true;
  };
  problem.gradients = [&](const V& x, V& g, M& a) {
    if ((x.array() < lower.array()).any() || (x.array() > upper.array()).any()) ++outside;
    g << 2e3 * (x(0) - 10.0), 2.0 * (x(1) + 10.0);
    a << -2.0 * x(0), -2.0 * x(1);
    return true;
  };
  for (const bool analytic : {true, false}) {
    NlpProblem q = problem;
    if (!analytic) q.gradients = nullptr;
    const auto summary = minimize(q, V::Constant(2, 5.0));  // outside: clipped
    EXPECT_TRUE(summary.start_point_clipped);
    EXPECT_EQ(summary.status, SlsqpStatus::kConverged) << summary.message;
    EXPECT_TRUE((summary.x.array() <= upper.array()).all());
    EXPECT_TRUE((summary.x.array() >= lower.array()).all());
    EXPECT_LT(summary.max_constraint_violation, 1e-6);
  }
  EXPECT_EQ(outside, 0);
}

TEST(SlsqpWeakness, FiniteDifferencesStayInsideTheBounds) {
  V lower = V::Zero(2), upper = V::Ones(2);
  NlpProblem problem{2, 0, 0, lower, upper, {}, {}};
  int outside = 0;
  problem.functions = [&](const V& x, double& f, V& c) {
    if ((x.array() < 0.0).any() || (x.array() > 1.0).any()) ++outside;
    f = std::sqrt(x(0)) + std::sqrt(1.0 - x(1)) + x(0) * x(1);  // NaN outside [0, 1]
    c.resize(0);
    return true;
  };
  V g;
  M a;
  const V at_bounds = V::Ones(2) * 0.0 + V::Unit(2, 1);  // (0, 1): both on a bound
  V x = at_bounds;
  x(0) = 0.25;
  double f0 = 0.0;
  V c0(0);
  problem.functions(x, f0, c0);
  ASSERT_GT(tomp::nlp::finite_difference_gradients(problem, x, f0, c0, {}, g, a), 0);
  EXPECT_NEAR(g(0), 0.5 / std::sqrt(0.25) + 1.0, 1e-6);
  EXPECT_TRUE(std::isfinite(g(1)));  // one-sided backward difference at x2 = 1
  SlsqpOptions central{.central_differences = true};
  x << 0.5, 0.5;
  problem.functions(x, f0, c0);
  ASSERT_GT(tomp::nlp::finite_difference_gradients(problem, x, f0, c0, central, g, a), 0);
  EXPECT_NEAR(g(0), 0.5 / std::sqrt(0.5) + 0.5, 1e-9);
  EXPECT_NEAR(g(1), -0.5 / std::sqrt(0.5) + 0.5, 1e-9);
  EXPECT_EQ(outside, 0);
}

// --- §12.3: inconsistent constraints ---------------------------------------------------------

TEST(SlsqpWeakness, InconsistentInequalitiesReportInfeasible) {
  // x >= 1 and x <= 0.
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
  const auto summary = minimize(problem, V::Constant(1, 3.0));
  EXPECT_EQ(summary.status, SlsqpStatus::kInfeasible) << summary.message;
  EXPECT_FALSE(summary.converged());
  // The least-violation points are x in [0, 1] (total violation 1); x0 = 3 had violation 3.
  EXPECT_NEAR(summary.max_constraint_violation, 1.0, 0.5);
  EXPECT_LE(summary.x(0), 1.0 + 1e-9);
}

TEST(SlsqpWeakness, InconsistentEqualitiesReportInfeasible) {
  NlpProblem problem{2, 2, 0, {}, {}, {}, {}};
  problem.functions = [](const V& x, double& f, V& c) {
    f = x.squaredNorm();
    c << x(0) + x(1) - 1.0, x(0) + x(1) - 2.0;
    return true;
  };
  problem.gradients = [](const V& x, V& g, M& a) {
    g = 2.0 * x;
    a << 1, 1, 1, 1;
    return true;
  };
  const auto summary = minimize(problem, V::Zero(2));
  EXPECT_EQ(summary.status, SlsqpStatus::kInfeasible) << summary.message;
}

TEST(SlsqpWeakness, ConstraintIncompatibleWithTheBoundsReportsInfeasible) {
  NlpProblem problem{1, 0, 1, V::Zero(1), V::Ones(1), {}, {}};
  problem.functions = [](const V& x, double& f, V& c) {
    f = x(0);
    c << x(0) - 2.0;
    return true;
  };
  problem.gradients = [](const V&, V& g, M& a) {
    g << 1.0;
    a << 1.0;
    return true;
  };
  const auto summary = minimize(problem, V::Constant(1, 0.5));
  EXPECT_EQ(summary.status, SlsqpStatus::kInfeasible) << summary.message;
  EXPECT_NEAR(summary.x(0), 1.0, 1e-9);  // least violation inside the bounds
}

// --- §12.4: dependent equality constraints -------------------------------------------------

TEST(SlsqpWeakness, RedundantEqualityConstraintsDoNotStopTheSolver) {
  // HS28 with its constraint duplicated, and HS48 with a third row = sum of the two.
  {
    const auto p = hs("HS28");
    NlpProblem q{3, 2, 0, {}, {}, {}, {}};
    q.functions = [p](const V& x, double& f, V& c) {
      V c1;
      p.functions(x, f, c1);
      c << c1(0), 2.0 * c1(0);
      return true;
    };
    q.gradients = [p](const V& x, V& g, M& a) {
      M a1;
      p.gradients(x, g, a1);
      a.row(0) = a1.row(0);
      a.row(1) = 2.0 * a1.row(0);
      return true;
    };
    const auto summary = minimize(q, p.x0);
    EXPECT_EQ(summary.status, SlsqpStatus::kConverged) << summary.message;
    EXPECT_NEAR(summary.objective, 0.0, 1e-6);
  }
  {
    const auto p = hs("HS48");
    NlpProblem q{5, 3, 0, {}, {}, {}, {}};
    q.functions = [p](const V& x, double& f, V& c) {
      V c1;
      p.functions(x, f, c1);
      c << c1(0), c1(1), c1(0) + c1(1);
      return true;
    };
    q.gradients = [p](const V& x, V& g, M& a) {
      M a1;
      p.gradients(x, g, a1);
      a.topRows(2) = a1;
      a.row(2) = a1.row(0) + a1.row(1);
      return true;
    };
    const auto summary = minimize(q, p.x0);
    EXPECT_EQ(summary.status, SlsqpStatus::kConverged) << summary.message;
    EXPECT_NEAR(summary.objective, 0.0, 1e-6);
    EXPECT_LT(summary.max_constraint_violation, 1e-6);
  }
}

TEST(SlsqpWeakness, ZeroEqualityRowIsHarmless) {
  // c2 = 0 identically (zero gradient row), as in a constraint that became inactive.
  const auto p = hs("HS6");
  NlpProblem q{2, 2, 0, {}, {}, {}, {}};
  q.functions = [p](const V& x, double& f, V& c) {
    V c1;
    p.functions(x, f, c1);
    c << c1(0), 0.0;
    return true;
  };
  q.gradients = [p](const V& x, V& g, M& a) {
    M a1;
    p.gradients(x, g, a1);
    a.setZero();
    a.row(0) = a1.row(0);
    return true;
  };
  const auto summary = minimize(q, p.x0);
  EXPECT_EQ(summary.status, SlsqpStatus::kConverged) << summary.message;
  EXPECT_NEAR(summary.objective, 0.0, 1e-6);
}

// --- §12.5: conditioning of B --------------------------------------------------------------

TEST(SlsqpWeakness, BadlyConditionedHessianStillConverges) {
  NlpProblem problem{3, 0, 0, {}, {}, {}, {}};
  const V scale = (V(3) << 1e6, 1.0, 1e-4).finished();
  problem.functions = [scale](const V& x, double& f, V& c) {
    f = (scale.array() * (x.array() - 1.0).square()).sum();
    c.resize(0);
    return true;
  };
  problem.gradients = [scale](const V& x, V& g, M& a) {
    g = 2.0 * scale.array() * (x.array() - 1.0);
    a.resize(0, 3);
    return true;
  };
  const auto summary = minimize(problem, V::Zero(3), {.max_iterations = 200});
  EXPECT_EQ(summary.status, SlsqpStatus::kConverged) << summary.message;
  EXPECT_NEAR(summary.x(0), 1.0, 1e-6);
  EXPECT_NEAR(summary.x(1), 1.0, 1e-3);
}

// --- §12.6: NaN and Inf --------------------------------------------------------------------

NlpProblem nan_beyond(double limit) {
  NlpProblem problem{1, 0, 0, {}, {}, {}, {}};
  problem.functions = [limit](const V& x, double& f, V& c) {
    f = x(0) < limit ? (x(0) - 1.0) * (x(0) - 1.0) : kNaN;
    c.resize(0);
    return true;
  };
  problem.gradients = [](const V& x, V& g, M& a) {
    g << 2.0 * (x(0) - 1.0);
    a.resize(0, 1);
    return true;
  };
  return problem;
}

TEST(SlsqpWeakness, NanAtATrialPointBacktracks) {
  NlpProblem problem = nan_beyond(1.2);
  int nan_evaluations = 0;
  const auto inner = problem.functions;
  problem.functions = [&](const V& x, double& f, V& c) {
    inner(x, f, c);
    if (std::isnan(f)) ++nan_evaluations;
    return true;
  };
  // From x0 = -3 the first full step (B = I) goes to x = 5, where f is NaN.
  const auto summary = minimize(problem, V::Constant(1, -3.0));
  EXPECT_GT(nan_evaluations, 0);
  EXPECT_EQ(summary.status, SlsqpStatus::kConverged) << summary.message;
  EXPECT_NEAR(summary.x(0), 1.0, 1e-6);
  EXPECT_TRUE(std::isfinite(summary.objective));
}

TEST(SlsqpWeakness, FailedEvaluationIsTreatedLikeNan) {
  NlpProblem problem = nan_beyond(kInf);
  const auto inner = problem.functions;
  problem.functions = [&](const V& x, double& f, V& c) {
    inner(x, f, c);
    return x(0) < 1.2;  // "cannot evaluate" beyond 1.2
  };
  const auto summary = minimize(problem, V::Constant(1, -3.0));
  EXPECT_EQ(summary.status, SlsqpStatus::kConverged) << summary.message;
  EXPECT_NEAR(summary.x(0), 1.0, 1e-6);
}

TEST(SlsqpWeakness, NanAtTheStartGivesAStatus) {
  const auto summary = minimize(nan_beyond(0.0), V::Constant(1, 0.5));
  EXPECT_EQ(summary.status, SlsqpStatus::kNonFiniteStart);
  EXPECT_THAT(summary.message, HasSubstr("starting point"));
  EXPECT_EQ(summary.iterations, 0);
}

TEST(SlsqpWeakness, NanEverywhereButTheStartFailsWithNumericalError) {
  NlpProblem problem = nan_beyond(kInf);
  problem.functions = [](const V& x, double& f, V& c) {
    f = x(0) == -3.0 ? 16.0 : kNaN;
    c.resize(0);
    return true;
  };
  const auto summary = minimize(problem, V::Constant(1, -3.0));
  EXPECT_EQ(summary.status, SlsqpStatus::kNumericalError) << summary.message;
  EXPECT_EQ(summary.x(0), -3.0);  // the last accepted point, not a NaN trial
  EXPECT_EQ(summary.objective, 16.0);
}

TEST(SlsqpWeakness, NonFiniteGradientGivesASpecificStatus) {
  NlpProblem problem = nan_beyond(kInf);
  problem.gradients = [](const V& x, V& g, M& a) {
    g << (x(0) > 0.0 ? kNaN : 2.0 * (x(0) - 1.0));
    a.resize(0, 1);
    return true;
  };
  const auto summary = minimize(problem, V::Constant(1, -3.0));
  EXPECT_EQ(summary.status, SlsqpStatus::kNonFiniteGradient) << summary.message;
  const auto at_start = minimize(problem, V::Constant(1, 2.0));
  EXPECT_EQ(at_start.status, SlsqpStatus::kNonFiniteGradient);
}

// --- §12.7: scale-dependent stopping --------------------------------------------------------

TEST(SlsqpWeakness, LargeObjectivesConvergeAndScaledConstraintsAreSatisfied) {
  NlpProblem problem{2, 1, 0, {}, {}, {}, {}};
  problem.functions = [](const V& x, double& f, V& c) {
    f = 1e8 * ((x(0) - 1.0) * (x(0) - 1.0) + (x(1) - 2.0) * (x(1) - 2.0)) + 1e9;
    c << 1e10 * (x(0) + x(1) - 1.0);
    return true;
  };
  problem.gradients = [](const V& x, V& g, M& a) {
    g << 2e8 * (x(0) - 1.0), 2e8 * (x(1) - 2.0);
    a << 1e10, 1e10;
    return true;
  };
  const auto summary = minimize(problem, V::Zero(2));
  EXPECT_EQ(summary.status, SlsqpStatus::kConverged) << summary.message;
  EXPECT_NEAR(summary.x(0), 0.0, 1e-5);
  EXPECT_NEAR(summary.x(1), 1.0, 1e-5);
  EXPECT_LT(summary.max_constraint_violation, 1e-6);  // in the units of c
}

// --- §12.8 and §12.2: inaccurate gradients --------------------------------------------------

TEST(SlsqpWeakness, SlightlyInaccurateGradientsStillConverge) {
  for (const char* name : {"HS14", "HS35", "HS65", "HS113"}) {
    const auto p = hs(name);
    NlpProblem q = nlp_problem_of(p);
    q.gradients = [p](const V& x, V& g, M& a) {
      p.gradients(x, g, a);
      // Deterministic relative error of about 1e-7 (finite-difference quality).
      for (Eigen::Index i = 0; i < g.size(); ++i)
        g(i) *= 1.0 + 1e-7 * std::sin(1e3 * x(i) + static_cast<double>(i));
      return true;
    };
    const auto summary = minimize(q, p.x0);
    EXPECT_EQ(summary.status, SlsqpStatus::kConverged) << name << ": " << summary.message;
    EXPECT_TRUE(tomp::testing::hs_solved(p, summary.objective, summary.max_constraint_violation))
        << name << " f = " << summary.objective;
  }
}

// --- §12.9: NNLS limit ------------------------------------------------------------------------

TEST(SlsqpWeakness, QpIterationLimitHasItsOwnStatus) {
  const auto p = hs("HS118");
  const auto summary = minimize(nlp_problem_of(p), p.x0, {.nnls_max_iterations = 1});
  EXPECT_EQ(summary.status, SlsqpStatus::kQpIterationLimit) << summary.message;
  const auto fine = minimize(nlp_problem_of(p), p.x0);  // the default limit is large enough
  EXPECT_EQ(fine.status, SlsqpStatus::kConverged);
}

// --- §12.11: iteration limit and counters -----------------------------------------------------

TEST(SlsqpWeakness, IterationLimitIsReportedWithSeparateCounters) {
  const auto p = hs("HS1u");
  const auto summary = minimize(nlp_problem_of(p), p.x0, {.max_iterations = 3});
  EXPECT_EQ(summary.status, SlsqpStatus::kIterationLimit);
  EXPECT_EQ(summary.iterations, 3);
  EXPECT_GE(summary.function_evaluations, 4);  // start + at least one trial per iteration
  EXPECT_EQ(summary.gradient_evaluations, 4);  // start + one per accepted step
  EXPECT_GE(summary.hessian_resets, 1);
  EXPECT_THAT(summary.message, HasSubstr("iteration limit"));
}

// --- §12.15: stalls ---------------------------------------------------------------------------

TEST(SlsqpWeakness, FlatObjectiveIsNotStoppedAtANonStationaryPoint) {
  // HS3: the QP step in x1 is tiny from the start (gradient 2e-4); the absolute test of
  // Kraft's code stops at f ~ 1e-3. The KKT check keeps iterating until f ~ 0.
  const auto p = hs("HS3");
  const auto summary = minimize(nlp_problem_of(p), p.x0);
  EXPECT_EQ(summary.status, SlsqpStatus::kConverged);
  EXPECT_LT(summary.objective, 1e-6);
  EXPECT_LT(summary.kkt_measure, SlsqpOptions{}.kkt_tolerance);
}

TEST(SlsqpWeakness, StartingAtTheSolutionConvergesImmediately) {
  const auto p = hs("HS28");
  V x_star(3);
  x_star << 0.5, -0.5, 0.5;
  const auto summary = minimize(nlp_problem_of(p), x_star);
  EXPECT_EQ(summary.status, SlsqpStatus::kConverged);
  EXPECT_EQ(summary.iterations, 1);
  EXPECT_EQ(summary.function_evaluations, 1);
}

}  // namespace

// --- Line search: the Maratos effect ------------------------------------------------------

// Powell's example (Nocedal and Wright, Example 15.4): min 2 (x1^2 + x2^2 - 1) - x1 on the
// unit circle, solution (1, 0) with multiplier 3/2. B = I is the exact Hessian of the
// Lagrangian there, so every QP step is a Newton step; from a point on the circle the full
// step leaves it (the violation grows quadratically) and the l1 merit function rejects it.
NlpProblem powell_circle() {
  NlpProblem q{2, 1, 0, V(), V(), {}, {}};
  q.functions = [](const V& x, double& f, V& c) {
    const double r2 = x.squaredNorm();
    f = 2.0 * (r2 - 1.0) - x(0);
    c.resize(1);
    c(0) = r2 - 1.0;
    return true;
  };
  q.gradients = [](const V& x, V& g, M& a) {
    g = 4.0 * x;
    g(0) -= 1.0;
    a.resize(1, 2);
    a.row(0) = 2.0 * x.transpose();
    return true;
  };
  return q;
}

TEST(SlsqpLineSearch, SecondOrderCorrectionAcceptsFullStepsOnCurvedConstraints) {
  const V x0 = (V(2) << std::cos(0.3), std::sin(0.3)).finished();
  const auto with = minimize(powell_circle(), x0);
  SlsqpOptions off;
  off.second_order_correction = false;
  const auto without = minimize(powell_circle(), x0, off);
  ASSERT_EQ(with.status, SlsqpStatus::kConverged) << with.message;
  ASSERT_EQ(without.status, SlsqpStatus::kConverged) << without.message;
  EXPECT_NEAR(with.x(0), 1.0, 1e-6);
  EXPECT_NEAR(with.x(1), 0.0, 1e-6);
  EXPECT_GT(with.second_order_corrections, 0);
  EXPECT_EQ(without.second_order_corrections, 0);
  // Without the correction the full step is cut back; with it every step is a full one.
  double shortest_without = 1.0;
  for (const auto& r : without.records)
    shortest_without = std::min(shortest_without, r.step_length);
  EXPECT_LT(shortest_without, 1.0);
  for (const auto& r : with.records) EXPECT_EQ(r.step_length, 1.0) << "iteration " << r.iteration;
  EXPECT_LT(with.iterations, without.iterations);
}

// From farther along the circle one correction is not enough: the corrected point still
// fails the Armijo test, with less violation than the full step. Correcting the correction
// (SlsqpOptions::max_second_order_corrections) lets the full steps through.
TEST(SlsqpLineSearch, RepeatedCorrectionsAcceptFullStepsWhereOneIsNotEnough) {
  const V x0 = (V(2) << std::cos(0.8), std::sin(0.8)).finished();
  const auto repeated = minimize(powell_circle(), x0);
  SlsqpOptions single;
  single.max_second_order_corrections = 1;
  const auto once = minimize(powell_circle(), x0, single);
  ASSERT_EQ(repeated.status, SlsqpStatus::kConverged) << repeated.message;
  ASSERT_EQ(once.status, SlsqpStatus::kConverged) << once.message;
  EXPECT_NEAR(repeated.x(0), 1.0, 1e-6);
  EXPECT_NEAR(repeated.x(1), 0.0, 1e-6);
  EXPECT_NEAR(once.x(0), 1.0, 1e-6);
  double shortest_once = 1.0;
  for (const auto& r : once.records) shortest_once = std::min(shortest_once, r.step_length);
  EXPECT_LT(shortest_once, 1.0);
  for (const auto& r : repeated.records)
    EXPECT_EQ(r.step_length, 1.0) << "iteration " << r.iteration;
  EXPECT_LT(repeated.iterations, once.iterations);
  // A line search with two corrections tried them both: more corrections than iterations
  // that needed one are possible only with the repetition.
  int corrected_line_searches = 0;
  for (const auto& r : repeated.records) corrected_line_searches += r.line_search_trials > 1;
  EXPECT_GT(repeated.second_order_corrections, corrected_line_searches);
}

TEST(SlsqpOptions, AtLeastOneSecondOrderCorrection) {
  EXPECT_THAT(SlsqpOptions{.max_second_order_corrections = 0}.validation_errors(),
              testing::ElementsAre(HasSubstr("max_second_order_corrections")));
  EXPECT_TRUE(SlsqpOptions{.max_second_order_corrections = 1}.validation_errors().empty());
}

// --- BFGS sizing (SlsqpOptions::self_scaling) ----------------------------------------------

// f = 1/2 sum h_i (x_i - 1)^2 subject to sum x = n / 2: B = I overestimates every curvature
// h_i (in [lo, hi]), and with different h_i the updates reach one direction per step.
NlpProblem diagonal_quadratic(int n, double lo, double hi) {
  V h(n);
  for (int i = 0; i < n; ++i) h(i) = lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1));
  NlpProblem problem{n, 1, 0, {}, {}, {}, {}};
  problem.functions = [h, n](const V& x, double& f, V& c) {
    f = 0.5 * (h.array() * (x.array() - 1.0).square()).sum();
    c.resize(1);
    c(0) = x.sum() - 0.5 * n;
    return true;
  };
  problem.gradients = [h, n](const V& x, V& g, M& a) {
    g = h.array() * (x.array() - 1.0);
    a.setOnes(1, n);
    return true;
  };
  return problem;
}

TEST(SlsqpHessian, SizingShrinksAnOverestimatedHessian) {
  const int n = 12;
  const double lo = 1e-3, hi = 1e-1;
  const auto problem = diagonal_quadratic(n, lo, hi);
  const V x0 = V::LinSpaced(n, -2.0, 3.0);
  SlsqpOptions kraft;
  kraft.self_scaling = false;
  kraft.max_iterations = 200;
  kraft.accuracy = 1e-12;
  SlsqpOptions sized = kraft;
  sized.self_scaling = true;
  const auto off = minimize(problem, x0, kraft);
  const auto on = minimize(problem, x0, sized);
  ASSERT_EQ(off.status, SlsqpStatus::kConverged) << off.message;
  ASSERT_EQ(on.status, SlsqpStatus::kConverged) << on.message;
  // The solution: x_i = 1 + lambda / h_i with sum x = n / 2.
  V inverse_h(n);
  for (int i = 0; i < n; ++i)
    inverse_h(i) = 1.0 / (lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1)));
  const V x_star = V::Ones(n) + (-0.5 * n / inverse_h.sum()) * inverse_h;
  EXPECT_LT((on.x - x_star).lpNorm<Eigen::Infinity>(), 1e-5);
  EXPECT_LT((off.x - x_star).lpNorm<Eigen::Infinity>(), 1e-5);
  EXPECT_LT(on.iterations, off.iterations) << on.iterations << " vs " << off.iterations;
}

TEST(SlsqpHessian, SizingNeverEnlargesB) {
  // Every curvature h_i in [2, 8] exceeds that of B = I, and BFGS updates on a quadratic keep
  // B <= the Hessian: y's >= s'Bs along every step, where the sizing leaves B alone (up to
  // rounding when B has become exact along a step), so both runs take the same path.
  const int n = 6;
  const auto problem = diagonal_quadratic(n, 2.0, 8.0);
  const V x0 = V::LinSpaced(n, -2.0, 3.0);
  SlsqpOptions kraft;
  kraft.self_scaling = false;
  const auto off = minimize(problem, x0, kraft);
  const auto on = minimize(problem, x0, SlsqpOptions{});
  ASSERT_EQ(on.status, SlsqpStatus::kConverged) << on.message;
  EXPECT_EQ(on.iterations, off.iterations);
  EXPECT_LT((on.x - off.x).lpNorm<Eigen::Infinity>(), 1e-12);
}
