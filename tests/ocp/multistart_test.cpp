// SPDX-License-Identifier: Apache-2.0
// Multistart (SolveOptions::starts): further starts spread over the bounds find a better
// minimum than the guess leads to; the first start is the single solve; the result does
// not depend on the number of threads; a stop ends it; every start is reported.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <tomp/tomp.hpp>

namespace {

using tomp::ocp::Problem;
using tomp::ocp::SolveOptions;
using tomp::ocp::SolveStatus;

// x' = u on [0, 1], x(0) = 0, |u| <= 2, minimize (x(1)^2 - 1)^2 + 0.1 x(1) + 0.01 ∫u^2:
// two local minima, x(1) ≈ +1 (cost ≈ 0.11) and x(1) ≈ -1 (cost ≈ -0.09, the global one).
// The guess u = 0.5 lies in the basin of the worse one.
Problem two_minima() {
  Problem problem;
  problem.add_state("x", {.initial = 0.0});
  problem.add_control("u", {.lower = -2.0, .upper = 2.0, .guess = 0.5, .knots = 3});
  problem.set_dynamics(
      [](const auto&, const auto&, const auto& u, const auto&, auto& dx) { dx[0] = u[0]; });
  problem.set_lagrange_cost(
      [](const auto&, const auto&, const auto& u, const auto&) { return 0.01 * u[0] * u[0]; });
  problem.set_mayer_cost([](const auto& end) {
    const auto x = end.final(0);
    return (x * x - 1.0) * (x * x - 1.0) + 0.1 * x;
  });
  return problem;
}

SolveOptions with_starts(int starts, int threads = 1) {
  SolveOptions options;
  options.starts = starts;
  options.threads = threads;
  return options;
}

TEST(Multistart, FindsTheBetterOfTwoMinima) {
  const auto single = tomp::ocp::solve(two_minima(), SolveOptions{});
  ASSERT_TRUE(single.converged()) << single.message;
  ASSERT_GT(single.objective, 0.05) << "the guess leads to the worse minimum";
  EXPECT_TRUE(single.starts.empty());
  EXPECT_EQ(single.best_start, -1);

  const auto multi = tomp::ocp::solve(two_minima(), with_starts(8));
  ASSERT_TRUE(multi.converged()) << multi.message;
  EXPECT_LT(multi.objective, -0.05) << "the global minimum near x(1) = -1";
  ASSERT_EQ(multi.starts.size(), 8u);
  for (std::size_t k = 0; k < multi.starts.size(); ++k) {
    EXPECT_EQ(multi.starts[k].start, static_cast<int>(k) + 1);
    if (multi.starts[k].status == SolveStatus::kConverged) {
      EXPECT_LE(multi.objective, multi.starts[k].objective) << "start " << k + 1;
    }
  }
  // Start 1 is the single solve from the guess.
  EXPECT_EQ(multi.starts[0].objective, single.objective);
  EXPECT_EQ(multi.starts[0].iterations, single.iterations);
  const auto& best = multi.starts[static_cast<std::size_t>(multi.best_start)];
  EXPECT_NE(best.start, 1);
  EXPECT_EQ(best.objective, multi.objective);
  EXPECT_EQ(best.iterations, multi.iterations);
  EXPECT_NE(multi.message.find("best of 8 starts"), std::string::npos) << multi.message;
  EXPECT_NE(multi.full_report().find("starts:                   8"), std::string::npos);
}

TEST(Multistart, ResultsDoNotDependOnTheThreads) {
  const auto serial = tomp::ocp::solve(two_minima(), with_starts(6, 1));
  const auto parallel = tomp::ocp::solve(two_minima(), with_starts(6, 3));
  ASSERT_EQ(serial.starts.size(), parallel.starts.size());
  for (std::size_t k = 0; k < serial.starts.size(); ++k) {
    EXPECT_EQ(serial.starts[k].status, parallel.starts[k].status) << k;
    EXPECT_EQ(serial.starts[k].objective, parallel.starts[k].objective) << k;
    EXPECT_EQ(serial.starts[k].iterations, parallel.starts[k].iterations) << k;
  }
  EXPECT_EQ(serial.best_start, parallel.best_start);
  EXPECT_EQ(serial.x, parallel.x);
}

TEST(Multistart, TheSameStartsOnEveryRun) {
  const auto first = tomp::ocp::solve(two_minima(), with_starts(5));
  const auto second = tomp::ocp::solve(two_minima(), with_starts(5));
  ASSERT_EQ(first.starts.size(), second.starts.size());
  for (std::size_t k = 0; k < first.starts.size(); ++k) {
    EXPECT_EQ(first.starts[k].objective, second.starts[k].objective) << k;
  }
}

TEST(Multistart, AStopEndsTheRunningStartAndStartsNoOther) {
  auto options = with_starts(8);
  int start_seen = -1;
  options.callback = [&](const tomp::ocp::IterationProgress& progress) {
    start_seen = progress.start;
    return progress.iteration >= 2 ? tomp::nlp::CallbackAction::kStop
                                   : tomp::nlp::CallbackAction::kContinue;
  };
  const auto solution = tomp::ocp::solve(two_minima(), options);
  EXPECT_EQ(solution.status, SolveStatus::kInterrupted);
  ASSERT_EQ(solution.starts.size(), 1u);
  EXPECT_EQ(solution.starts[0].status, SolveStatus::kInterrupted);
  EXPECT_NE(solution.message.find("interrupted: 1 of 8 starts ran"), std::string::npos)
      << solution.message;
  EXPECT_TRUE(std::isfinite(solution.objective)) << "the last iterate is kept";
  EXPECT_EQ(start_seen, 1) << "the callback learns which start an iterate belongs to";
}

TEST(Multistart, LogsEveryStart) {
  std::ostringstream serial_log;
  auto options = with_starts(3);
  options.log = &serial_log;
  (void)tomp::ocp::solve(two_minima(), options);
  EXPECT_NE(serial_log.str().find("start 1 of 3\n"), std::string::npos);
  EXPECT_NE(serial_log.str().find("start 3 of 3: converged"), std::string::npos);
  const auto lines = [](const std::string& text) {
    return std::count(text.begin(), text.end(), '\n');
  };
  EXPECT_GT(lines(serial_log.str()), 10) << "a serial run logs the iterations of each start";

  std::ostringstream parallel_log;
  options = with_starts(3, 2);
  options.log = &parallel_log;
  (void)tomp::ocp::solve(two_minima(), options);
  EXPECT_NE(parallel_log.str().find("start 2 of 3: "), std::string::npos);
  EXPECT_EQ(lines(parallel_log.str()), 3)
      << "parallel starts log one line each, not interleaved iterations";
}

TEST(Multistart, StartsOutOfRangeAreRejected) {
  for (const int starts : {0, -1, SolveOptions::kMaxStarts + 1}) {
    try {
      (void)tomp::ocp::solve(two_minima(), with_starts(starts));
      ADD_FAILURE() << "no exception for starts = " << starts;
    } catch (const tomp::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("starts = "), std::string::npos) << e.what();
    }
  }
}

TEST(Multistart, AWrongStartVectorIsRejectedAsForASingleStart) {
  auto options = with_starts(3);
  options.start = Eigen::VectorXd::Zero(2);
  EXPECT_THROW((void)tomp::ocp::solve(two_minima(), options), tomp::InvalidArgument);
}

}  // namespace
