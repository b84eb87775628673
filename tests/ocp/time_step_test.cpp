// SPDX-License-Identifier: Apache-2.0
// The trust box on free times (SolveOptions::time_step_ratio, issue 9 class 1): a
// minimum-time problem whose full QP steps collapse the final time to ~0 (where the
// trajectory no longer depends on the control and the solve ends "infeasible") converges
// with the box; which NLP variables count as time parameters; the option's validation.
#include "src/ocp/time_step.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <tomp/tomp.hpp>
#include <vector>

namespace {

using tomp::ocp::Problem;
using tomp::ocp::SolveOptions;
using tomp::ocp::SolveStatus;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Rest to rest over a unit distance in minimum time, |u| <= 1 (continuous optimum tf = 2),
// from u = 0 and tf = 10: the second full QP step of the solve without the box takes tf from
// 9 to ~1e-14.
Problem double_integrator() {
  Problem p;
  p.add_state("x", {.initial = 0.0, .final = 1.0});
  p.add_state("v", {.initial = 0.0, .final = 0.0});
  p.add_control("u", {.lower = -1.0, .upper = 1.0, .guess = 0.0, .knots = 21});
  const auto tf = p.add_parameter("tf", {.guess = 10.0, .lower = 0.0, .upper = 100.0});
  p.set_final_time(tf);
  p.set_dynamics([](const auto&, const auto& z, const auto& u, const auto&, auto& dz) {
    dz[0] = z[1];
    dz[1] = u[0];
  });
  p.set_mayer_cost([](const auto& end) { return end.parameter(0); });
  return p;
}

/// The final time of every accepted iterate (NLP variable 21: after the 21 knots of u).
std::vector<double> final_times(const Problem& problem, SolveOptions options, SolveStatus& status) {
  std::vector<double> times;
  options.check_solution = false;
  options.callback = [&times](const tomp::ocp::IterationProgress& progress) {
    times.push_back(progress.x[21]);
    return tomp::nlp::CallbackAction::kContinue;
  };
  status = tomp::ocp::solve(problem, options).status;
  return times;
}

TEST(OcpTimeStep, MinimumTimeFromAStartWhoseFullStepCollapsesTheFinalTimeConverges) {
  const Problem problem = double_integrator();
  // The precondition: without the box an accepted step shrinks tf below a tenth.
  SolveStatus status_without = SolveStatus::kConverged;
  const auto without = final_times(problem, {.time_step_ratio = 0.0}, status_without);
  double smallest_ratio = 1.0, previous = 10.0;
  for (const double tf : without) {
    smallest_ratio = std::min(smallest_ratio, tf / previous);
    previous = tf;
  }
  EXPECT_LT(smallest_ratio, 0.1) << "the start no longer collapses tf without the box";

  const SolveOptions options;  // the box is on by default
  const auto solution = tomp::ocp::solve(problem, options);
  ASSERT_EQ(solution.status, SolveStatus::kConverged) << solution.message;
  EXPECT_LE(solution.kkt, options.kkt_tolerance);
  EXPECT_LE(solution.max_constraint_violation, options.feasibility_tolerance);
  // Above the continuous optimum 2, and close to it (piecewise-linear u on 20 intervals).
  EXPECT_GE(solution.objective, 2.0);
  EXPECT_LT(solution.objective, 2.05);

  // Every step moved tf by at most half of max(|tf|, floor): the floor is 1% of the start
  // value 10 (scale 1), so 0.1 here.
  SolveStatus status = SolveStatus::kInfeasible;
  const auto times = final_times(problem, options, status);
  ASSERT_EQ(status, SolveStatus::kConverged);
  previous = 10.0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    EXPECT_LE(std::abs(times[k] - previous), 0.5 * std::max(previous, 0.1) * (1.0 + 1e-12))
        << "iteration " << k + 1;
    previous = times[k];
  }
}

TEST(OcpTimeStep, TheParametersTheTimesDependOnAreBoxed) {
  // a = p0 (free initial time), b = p0 + p1 * p2 (p2 scales the horizon), p3 is no time.
  Problem p;
  p.add_state("x", {.initial = 0.0});
  p.add_control("u", {.guess = 0.0, .knots = 3});
  const auto a = p.add_parameter("a", {.guess = 0.0, .lower = -1.0, .upper = 1.0});
  p.add_parameter("h", {.guess = 2.0, .lower = 0.5, .upper = 4.5, .scale = 4.0});
  p.add_parameter("s", {.guess = 3.0});
  p.add_parameter("k", {.guess = 1.0});
  p.set_initial_time(a);
  p.set_final_time([](const auto& q) { return q[0] + q[1] * q[2]; });
  p.set_dynamics([](const auto&, const auto&, const auto& u, const auto& q, auto& dz) {
    dz[0] = q[3] * u[0];
  });
  p.set_lagrange_cost([](const auto&, const auto& z, const auto& u, const auto&) {
    return z[0] * z[0] + u[0] * u[0];
  });
  const SolveOptions options{.time_step_ratio = 0.25};
  const tomp::ocp::detail::Transcription tr(p, options);
  ASSERT_EQ(tr.num_variables(), 7);  // 3 knots, 4 parameters
  const auto box = tomp::ocp::detail::time_step_bound(tr, options, tr.guess());
  ASSERT_EQ(box.ratio.size(), 7);
  ASSERT_EQ(box.floor.size(), 7);
  for (int j = 0; j < 3; ++j) EXPECT_EQ(box.ratio[j], kInf) << "knot " << j;
  EXPECT_EQ(box.ratio[3], 0.25);
  EXPECT_EQ(box.ratio[4], 0.25);
  EXPECT_EQ(box.ratio[5], 0.25);
  EXPECT_EQ(box.ratio[6], kInf);
  // Floors: 1% of max(|x0|, 1) in scaled units (h: 2 / 4 scaled, s: 3 unscaled).
  EXPECT_DOUBLE_EQ(box.floor[3], 1e-2);
  EXPECT_DOUBLE_EQ(box.floor[4], 1e-2);
  EXPECT_DOUBLE_EQ(box.floor[5], 3e-2);

  // Off, or no free time: no box at all.
  EXPECT_EQ(
      tomp::ocp::detail::time_step_bound(tr, {.time_step_ratio = 0.0}, tr.guess()).ratio.size(), 0);
  Problem fixed = double_integrator();
  fixed.set_final_time(3.0);
  const tomp::ocp::detail::Transcription fixed_tr(fixed, options);
  EXPECT_EQ(tomp::ocp::detail::time_step_bound(fixed_tr, options, fixed_tr.guess()).ratio.size(),
            0);
}

TEST(OcpTimeStep, BadRatiosAreRejected) {
  for (const double bad : {-0.5, kInf, std::nan("")}) {
    const SolveOptions options{.time_step_ratio = bad};
    EXPECT_THAT(
        [&] { options.validate(); },
        testing::ThrowsMessage<tomp::InvalidArgument>(testing::HasSubstr("time_step_ratio")))
        << bad;
  }
  EXPECT_NO_THROW((SolveOptions{.time_step_ratio = 0.0}.validate()));
  EXPECT_NO_THROW((SolveOptions{.time_step_ratio = 2.0}.validate()));
}

}  // namespace
