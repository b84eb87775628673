// SPDX-License-Identifier: Apache-2.0
// Size limits of problem files (issue 12): grid sizes, thread counts, the check's
// refinement, expression length and depth, and the dense QP's memory estimate are each an
// input error that says how large and why (exact messages), and the limits can be met.
#include <gtest/gtest.h>

#include <string>
#include <tomp/loader/limits.hpp>
#include <tomp/loader/problem_file.hpp>
#include <tomp/ocp/size_estimate.hpp>
#include <variant>
#include <vector>

namespace {

std::string error_of(const std::string& text, std::vector<tomp::loader::Override> overrides = {}) {
  try {
    tomp::loader::parse_problem_file(text, "t.toml", overrides);
  } catch (const tomp::Error& error) {
    return error.what();
  }
  return "no error";
}

/// A small problem: one state, one control of `control` (the inside of its inline table).
std::string problem(const std::string& control, const std::string& extra = "") {
  return "[time]\nfinal = 1.0\n[states]\nx = { initial = 0.0 }\n[controls]\nu = { " + control +
         " }\n[dynamics]\nx = \"u\"\n[objective]\nlagrange = \"u^2\"\n" + extra;
}

TEST(LoaderLimits, KnotsAboveTheLimit) {
  EXPECT_EQ(error_of(problem("knots = 100001")),
            "t.toml: controls.u.knots: 100001 knots exceed the limit of 100000 (a dense SLSQP "
            "handles a few thousand variables)");
  // An absurd count must not overflow int on the way.
  EXPECT_NE(error_of(problem("knots = 9000000000")).find("9000000000 knots exceed the limit"),
            std::string::npos);
}

TEST(LoaderLimits, GridListAboveTheLimit) {
  std::string grid = "grid = [";
  for (long i = 0; i <= tomp::loader::kMaxGridPoints; ++i) {
    grid += std::to_string(static_cast<double>(i) / tomp::loader::kMaxGridPoints) + ",";
  }
  grid += "1.5]";
  const std::string message = error_of(problem(grid));
  EXPECT_NE(message.find("t.toml: controls.u.grid: 100002 knots exceed the limit of 100000"),
            std::string::npos)
      << message.substr(0, 300);
}

TEST(LoaderLimits, PathPointsAboveTheLimit) {
  const std::string message =
      error_of(problem("", "[[path]]\nexpr = \"x\"\nupper = 1.0\npoints = 100001\n"));
  EXPECT_NE(message.find("t.toml: path[1].points: 100001 points exceed the limit of 100000"),
            std::string::npos)
      << message;
}

TEST(LoaderLimits, OptionsAboveTheirLimits) {
  EXPECT_NE(
      error_of(problem("", "[options]\ncommunication_points = 100001\n"))
          .find("communication_points: 100001 exceeds the limit of 100000 (points of a grid)"),
      std::string::npos)
      << error_of(problem("", "[options]\ncommunication_points = 100001\n"));
  EXPECT_NE(error_of(problem("", "[options]\noutput_points = 1000000000000\n"))
                .find("output_points: 1000000000000 exceeds the limit of 100000"),
            std::string::npos);
  EXPECT_NE(error_of(problem("", "[options]\nthreads = 2000\n"))
                .find("threads: 2000 exceeds the limit of 256 (more threads than that only "
                      "contend for the cores)"),
            std::string::npos)
      << error_of(problem("", "[options]\nthreads = 2000\n"));
  EXPECT_NE(error_of(problem("", "[options]\ncheck_refinement = 5000\n"))
                .find("check_refinement: 5000 exceeds the limit of 1000"),
            std::string::npos);
  EXPECT_NE(error_of(problem("", "[options]\nmax_memory_mb = 0\n")).find("must be positive"),
            std::string::npos);
  // At the limits: accepted.
  EXPECT_EQ(error_of(problem("", "[options]\nthreads = 256\ncommunication_points = 100\n")),
            "no error");
}

TEST(LoaderLimits, OverridesAreBoundedToo) {
  EXPECT_NE(error_of(problem(""), {{"threads", "100000"}}).find("exceeds the limit of 256"),
            std::string::npos)
      << error_of(problem(""), {{"threads", "100000"}});
}

TEST(LoaderLimits, ExpressionTooDeepInAFile) {
  const std::string deep = std::string(600, '(') + "u" + std::string(600, ')');
  const std::string message = error_of(
      "[time]\nfinal = 1.0\n[states]\nx = { initial = 0.0 }\n[controls]\nu = { }\n"
      "[dynamics]\nx = \"" +
      deep + "\"\n[objective]\nlagrange = \"u^2\"\n");
  EXPECT_NE(message.find("t.toml: dynamics.x: expression nested more than 500 levels deep"),
            std::string::npos)
      << message.substr(0, 200);
}

TEST(LoaderLimits, DenseWorkspaceEstimateRejectsHugeProblems) {
  // 5000 knots of a bounded control with a path constraint: the issue's 3 GB case.
  const std::string text = problem("knots = 5000, lower = -1.0, upper = 1.0",
                                   "[[path]]\nexpr = \"x\"\nupper = 1.0\npoints = 5000\n");
  const std::string message = error_of(text);
  EXPECT_NE(message.find("t.toml: problem too large for the dense SLSQP: n = 5000 variables, 0 "
                         "equality and 5000 inequality rows, 10000 finite bounds: about"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("above max_memory_mb = 2048"), std::string::npos) << message;
  // The option raises the limit.
  EXPECT_EQ(error_of(text, {{"max_memory_mb", "100000"}}), "no error");
}

TEST(SizeEstimate, GrowsWithTheSquareOfTheVariables) {
  const auto small = tomp::ocp::estimate_dense_workspace(1000, 0, 1000, 2000);
  const auto large = tomp::ocp::estimate_dense_workspace(2000, 0, 2000, 4000);
  EXPECT_GT(large.bytes, 3.9 * small.bytes);
  EXPECT_LT(large.bytes, 4.1 * small.bytes);
  // (m + 2n) x n held six times and n x n six times: 5000 variables with 5000 rows and
  // 10000 bounds need more than 2.4 GB of doubles.
  const auto issue = tomp::ocp::estimate_dense_workspace(5000, 0, 5000, 10000);
  EXPECT_GT(issue.megabytes(), 2.4e9 / (1024.0 * 1024.0));
  EXPECT_EQ(issue.variables, 5000);
  EXPECT_EQ(issue.inequalities, 5000);
  EXPECT_EQ(issue.bounds, 10000);
  EXPECT_NO_THROW(tomp::ocp::check_size(small, 2048));
  EXPECT_THROW(tomp::ocp::check_size(issue, 2048), tomp::InvalidArgument);
}

}  // namespace
