// SPDX-License-Identifier: Apache-2.0
// The time-optimal Manutec r3 problem (Kraft 1994, Section 4.2) from the plain guess (zero
// torques, tf = 1): the unconstrained optimum near the paper's 0.599 s, the constrained one
// at least as good as an independent solve of the same discretization (0.8235 s at 11
// knots) and feasible on the communication grid; the a-posteriori check reports every
// speed limit on its own, and solve_refined brings the excess between communication points
// under a tolerance.
#include <gtest/gtest.h>

#include <cmath>

#include "examples/manutec_r3.hpp"

namespace {

using tomp::examples::make_manutec_r3;
using tomp::examples::ManutecR3Model;
using tomp::ocp::Solution;

tomp::ocp::SolveOptions options() {
  auto options = tomp::examples::manutec_r3_options();
  options.check_refinement = 50;  // 2001 samples for the 41-point communication grid
  return options;
}

/// Largest violation of the state bounds by the trajectory at the communication points
/// (s = j / 40), which are samples of the output grid (s = j / 200).
double violation_on_communication_grid(const Solution& solution) {
  const auto& states = solution.trajectory.states;
  const double a = solution.initial_time, b = solution.final_time;
  double worst = 0.0;
  int found = 0;
  for (Eigen::Index k = 0; k < states.cols(); ++k) {
    const double s = (solution.trajectory.time[static_cast<std::size_t>(k)] - a) / (b - a);
    if (std::abs(s * 40.0 - std::round(s * 40.0)) > 1e-9) continue;
    ++found;
    for (int i = 0; i < 3; ++i) {
      worst = std::max(worst, std::abs(states(i, k)) - ManutecR3Model::kAngleLimit[i]);
      worst = std::max(worst, std::abs(states(3 + i, k)) - ManutecR3Model::kSpeedLimit[i]);
    }
  }
  EXPECT_EQ(found, 41);
  return worst;
}

TEST(ManutecR3Solve, UnconstrainedAtElevenKnotsIsNearThePapersOptimum) {
  const auto solution = tomp::ocp::solve(make_manutec_r3({.knots = 11}), options());
  ASSERT_TRUE(solution.converged()) << solution.full_report();
  EXPECT_NEAR(solution.parameter("tf"), 0.599, 0.005);
  EXPECT_LT(solution.max_constraint_violation, 1e-6);
  // The end pose is reached at rest.
  const auto last = solution.trajectory.states.cols() - 1;
  EXPECT_NEAR(solution.trajectory.states(2, last), -1.8929, 1e-6);
  EXPECT_NEAR(solution.trajectory.states(4, last), 0.0, 1e-6);
}

class ManutecR3Constrained : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    eleven_ = new Solution(
        tomp::ocp::solve(make_manutec_r3({.constrained = true, .knots = 11}), options()));
    twenty_one_ = new Solution(
        tomp::ocp::solve(make_manutec_r3({.constrained = true, .knots = 21}), *eleven_, options()));
  }
  static void TearDownTestSuite() {
    delete eleven_;
    delete twenty_one_;
  }
  static Solution* eleven_;
  static Solution* twenty_one_;
};
Solution* ManutecR3Constrained::eleven_ = nullptr;
Solution* ManutecR3Constrained::twenty_one_ = nullptr;

TEST_F(ManutecR3Constrained, ElevenKnotsFromThePlainGuess) {
  ASSERT_TRUE(eleven_->converged()) << eleven_->full_report();
  EXPECT_LE(eleven_->parameter("tf"), 0.825);
  EXPECT_LT(eleven_->max_constraint_violation, 1e-6);
  EXPECT_LT(violation_on_communication_grid(*eleven_), 1e-6);
}

TEST_F(ManutecR3Constrained, TwentyOneKnotsWarmStartedFromEleven) {
  ASSERT_TRUE(twenty_one_->converged()) << twenty_one_->full_report();
  EXPECT_LE(twenty_one_->parameter("tf"), 0.821);
  EXPECT_LT(twenty_one_->parameter("tf"), eleven_->parameter("tf"));
  EXPECT_LT(violation_on_communication_grid(*twenty_one_), 1e-6);
}

TEST_F(ManutecR3Constrained, TheSpeedLimitsAreActiveAndTheAngleLimitsAreNot) {
  ASSERT_TRUE(eleven_->converged());
  const auto& states = eleven_->trajectory.states;
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(states.row(i).cwiseAbs().maxCoeff(), ManutecR3Model::kAngleLimit[i] - 0.1);
  }
  for (const int i : {1, 2}) {  // joints 2 and 3 run at their speed limits
    EXPECT_GT(states.row(3 + i).cwiseAbs().maxCoeff(), ManutecR3Model::kSpeedLimit[i] - 1e-6);
  }
}

TEST_F(ManutecR3Constrained, TheCheckReportsEveryBoundOnItsOwn) {
  const auto& check = eleven_->check;
  ASSERT_TRUE(check.done);
  EXPECT_EQ(check.grid_points, 2001);
  ASSERT_EQ(check.constraints.size(), 6U);
  const char* names[] = {
      "q1 bounds", "q2 bounds", "q3 bounds", "qd1 bounds", "qd2 bounds", "qd3 bounds"};
  double worst = 0.0;
  int violated = 0;
  for (std::size_t k = 0; k < 6; ++k) {
    const auto& entry = check.constraints[k];
    EXPECT_EQ(entry.name, names[k]);
    EXPECT_TRUE(entry.state_bound);
    worst = std::max(worst, entry.worst_violation);
    violated += entry.worst_violation > 0.0 ? 1 : 0;
    // Each reported stretch lies inside [a, b] and holds its peak.
    for (const auto& region : entry.regions) {
      EXPECT_LE(region.begin_time, region.worst_time);
      EXPECT_LE(region.worst_time, region.end_time);
      EXPECT_GT(region.worst_violation, 0.0);
      EXPECT_LE(region.worst_violation, entry.worst_violation);
    }
    EXPECT_EQ(entry.regions.empty(), entry.worst_violation == 0.0) << entry.name;
  }
  // Between the communication points both active speed limits are exceeded a little,
  // and the angle limits keep a margin (the time of the smallest margin is reported).
  EXPECT_GT(check.constraints[4].worst_violation, 1e-4);
  EXPECT_GT(check.constraints[5].worst_violation, 1e-5);
  EXPECT_GE(violated, 2);
  EXPECT_EQ(check.max_path_violation, worst);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(check.constraints[k].worst_violation, 0.0);
    EXPECT_TRUE(std::isfinite(check.constraints[k].worst_time));
  }
  const auto report = eleven_->full_report();
  for (const char* name : names) EXPECT_NE(report.find(name), std::string::npos) << name;
}

TEST_F(ManutecR3Constrained, RefinementBringsTheExcessUnderTheTolerance) {
  ASSERT_TRUE(eleven_->converged());
  const double tolerance = 1e-3;
  ASSERT_GT(eleven_->check.max_path_violation, tolerance);  // else there is nothing to show
  const auto problem = make_manutec_r3({.constrained = true, .knots = 11});
  const auto refined =
      tomp::ocp::solve_refined(problem, *eleven_, options(), {.tolerance = tolerance});
  ASSERT_TRUE(refined.solution.converged()) << refined.solution.full_report();
  EXPECT_TRUE(refined.satisfied);
  ASSERT_GE(refined.rounds.size(), 1U);
  EXPECT_LE(refined.solution.check.max_path_violation, tolerance);
  for (const auto& entry : refined.solution.check.constraints) {
    EXPECT_LE(entry.worst_violation, tolerance) << entry.name;
  }
  std::size_t added = 0;
  for (const auto& extra : refined.extra_communication_points) added += extra.points.size();
  EXPECT_GT(added, 0U);
  // Holding the limits between the points costs a little time, not much.
  EXPECT_GE(refined.solution.parameter("tf"), eleven_->parameter("tf") - 1e-6);
  EXPECT_LT(refined.solution.parameter("tf"), eleven_->parameter("tf") + 0.01);
}

TEST(ManutecR3Solve, ExtraCommunicationPointsOfAnUnknownConstraintAreRejected) {
  auto bad = options();
  bad.extra_communication_points = {{.constraint = "qd7 bounds", .points = {0.5}}};
  EXPECT_THROW(tomp::ocp::solve(make_manutec_r3({.constrained = true, .knots = 6}), bad),
               tomp::InvalidArgument);
  bad.extra_communication_points = {{.constraint = "qd2 bounds", .points = {1.5}}};
  EXPECT_THROW(tomp::ocp::solve(make_manutec_r3({.constrained = true, .knots = 6}), bad),
               tomp::InvalidArgument);
  // The unconstrained problem has no bounded state to add points to.
  bad.extra_communication_points = {{.constraint = "qd2 bounds", .points = {0.5}}};
  EXPECT_THROW(tomp::ocp::solve(make_manutec_r3({.knots = 6}), bad), tomp::InvalidArgument);
}

TEST(ManutecR3Solve, ExtraCommunicationPointsAreImposed) {
  // The 6-knot solution exceeds the qd3 limit between communication points; a point at
  // the peak makes the limit hold there.
  auto opts = options();
  const auto problem = make_manutec_r3({.constrained = true, .knots = 6});
  const auto first = tomp::ocp::solve(problem, opts);
  ASSERT_TRUE(first.converged());
  const auto& qd3 = first.check.constraints[5];
  ASSERT_GT(qd3.worst_violation, 1e-5);
  const double s = (qd3.worst_time - first.initial_time) / (first.final_time - first.initial_time);
  opts.extra_communication_points = {{.constraint = "qd3 bounds", .points = {s}}};
  const auto second = tomp::ocp::solve(problem, first, opts);
  ASSERT_TRUE(second.converged()) << second.full_report();
  // The sample at s now obeys the bound to the NLP's tolerance.
  EXPECT_LT(second.max_constraint_violation, 1e-6);
  EXPECT_LT(second.check.constraints[5].worst_violation, qd3.worst_violation);
}

}  // namespace
