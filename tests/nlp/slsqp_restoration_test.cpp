// SPDX-License-Identifier: Apache-2.0
// Stationary points of the constraint violation that are no local minimum of it (issue 9 c):
// SLSQP probes them before it ends "infeasible", and restarts from a probe with less
// violation (SlsqpOptions::max_restorations).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tomp/nlp/minimize.hpp"
#include "tomp/nlp/slsqp.hpp"

namespace {

using tomp::nlp::minimize;
using tomp::nlp::NlpProblem;
using tomp::nlp::SlsqpOptions;
using tomp::nlp::SlsqpStatus;
using tomp::nlp::SlsqpSummary;
using V = Eigen::VectorXd;
using M = Eigen::MatrixXd;

// The mechanism of the constant-control start of the constrained brachistochrone, in two
// variables: reach u t^2 = 1 (the end state of a control u acting over the time t) in least
// time t, with u in [-1.5, 1], t in [0, 10]. From u < 0 the violation |u t^2 - 1| = 1 + |u| t^2
// falls as t shrinks, and at t = 0 its gradient vanishes (u no longer acts): a stationary
// point of the violation with violation 1, no local minimum (u > 0, t > 0 reaches the
// constraint). The solution: u = 1, t = 1.
NlpProblem degenerate_time() {
  NlpProblem problem{2, 1, 0, V{{-1.5, 0.0}}, V{{1.0, 10.0}}, {}, {}};
  problem.functions = [](const V& x, double& f, V& c) {
    f = x(1);
    c << x(0) * x(1) * x(1) - 1.0;
    return true;
  };
  problem.gradients = [](const V& x, V& g, M& a) {
    g << 0.0, 1.0;
    a << x(1) * x(1), 2.0 * x(0) * x(1);
    return true;
  };
  return problem;
}

bool reached_the_degenerate_point(const SlsqpSummary& summary) {
  return summary.violation_probes > 0;
}

TEST(SlsqpRestoration, AStationaryPointOfTheViolationThatIsNoMinimumIsLeft) {
  const auto summary = minimize(degenerate_time(), V{{-1.0, 0.5}});
  ASSERT_TRUE(reached_the_degenerate_point(summary))
      << "precondition: the start no longer reaches t = 0; " << summary.message;
  ASSERT_EQ(summary.status, SlsqpStatus::kConverged) << summary.message;
  EXPECT_GE(summary.restorations, 1);
  EXPECT_NEAR(summary.x(0), 1.0, 1e-6);
  EXPECT_NEAR(summary.x(1), 1.0, 1e-6);
  EXPECT_LE(summary.max_constraint_violation, 1e-6);
  // The restart is in the records, as a restoration, not as a line-search step.
  const auto restorations = std::count_if(summary.records.begin(),
                                          summary.records.end(),
                                          [](const auto& record) { return record.restoration; });
  EXPECT_EQ(restorations, summary.restorations);
}

TEST(SlsqpRestoration, WithoutRestartsTheStopSaysTheViolationIsNotMinimal) {
  const auto summary =
      minimize(degenerate_time(), V{{-1.0, 0.5}}, SlsqpOptions{.max_restorations = 0});
  ASSERT_TRUE(reached_the_degenerate_point(summary)) << summary.message;
  EXPECT_EQ(summary.status, SlsqpStatus::kLineSearchFailed) << summary.message;
  EXPECT_NE(summary.message.find("no local minimum"), std::string::npos) << summary.message;
  EXPECT_EQ(summary.restorations, 0);
  EXPECT_NEAR(summary.x(1), 0.0, 1e-6);  // the stationary point is returned
  EXPECT_NEAR(summary.max_constraint_violation, 1.0, 1e-6);
}

TEST(SlsqpRestoration, TheProbesAreDeterministic) {
  const auto first = minimize(degenerate_time(), V{{-1.0, 0.5}});
  const auto second = minimize(degenerate_time(), V{{-1.0, 0.5}});
  EXPECT_EQ(first.status, second.status);
  EXPECT_EQ(first.function_evaluations, second.function_evaluations);
  EXPECT_EQ(first.x, second.x);
}

TEST(SlsqpRestoration, ALocalMinimumOfTheViolationStaysInfeasible) {
  // x^2 >= 2 with x in [-1, 1] has no solution; the violation 2 - x^2 is least at the bounds
  // x = +-1 (and greatest at 0). From x = 0.5 the elastic steps reach x = 1, where every
  // probe (inside the bounds) has more violation. That point is returned.
  NlpProblem problem{1, 0, 1, V::Constant(1, -1.0), V::Constant(1, 1.0), {}, {}};
  problem.functions = [](const V& x, double& f, V& c) {
    f = x(0);
    c << x(0) * x(0) - 2.0;
    return true;
  };
  problem.gradients = [](const V& x, V& g, M& a) {
    g << 1.0;
    a << 2.0 * x(0);
    return true;
  };
  const auto summary = minimize(problem, V::Constant(1, 0.5));
  ASSERT_EQ(summary.status, SlsqpStatus::kInfeasible) << summary.message;
  EXPECT_EQ(summary.restorations, 0);
  EXPECT_EQ(summary.violation_probes, 24);  // every probe: none had less
  EXPECT_NE(summary.message.find("local minimum"), std::string::npos) << summary.message;
  EXPECT_NEAR(summary.x(0), 1.0, 1e-9);
  EXPECT_NEAR(summary.max_constraint_violation, 1.0, 1e-8);
}

// The marks the iteration logs append, and the counts the summaries append.
TEST(SlsqpRestoration, LogMarkersAndSummaryCounts) {
  EXPECT_STREQ(tomp::nlp::step_marker(false, false), "");
  EXPECT_STREQ(tomp::nlp::step_marker(true, false), " elastic");
  EXPECT_STREQ(tomp::nlp::step_marker(false, true), " restoration");
  EXPECT_STREQ(tomp::nlp::step_marker(true, true), " restoration");
  EXPECT_EQ(tomp::nlp::feasibility_counts(0, 0), "");
  EXPECT_EQ(tomp::nlp::feasibility_counts(3, 0), " (3 elastic)");
  EXPECT_EQ(tomp::nlp::feasibility_counts(0, 1), " (1 restoration)");
  EXPECT_EQ(tomp::nlp::feasibility_counts(10, 2), " (10 elastic, 2 restorations)");
}

TEST(SlsqpRestoration, BadRestorationLimitIsRejected) {
  EXPECT_FALSE(SlsqpOptions{.max_restorations = -1}.validation_errors().empty());
  EXPECT_TRUE(SlsqpOptions{.max_restorations = 0}.validation_errors().empty());
}

}  // namespace
