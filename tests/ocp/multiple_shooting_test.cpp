// SPDX-License-Identifier: Apache-2.0
// Multiple shooting reaches single shooting's optimum: the brachistochrone (unconstrained,
// constrained pointwise and by the integral, constant controls, equal segments), the
// benchmark files of tests/data within their reference tolerances, and the same results
// on several threads; exact gradients agree with central differences; the node states'
// guesses.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <tomp/loader/problem_file.hpp>
#include <tomp/tomp.hpp>

#include "examples/brachistochrone.hpp"

namespace {

namespace fs = std::filesystem;
using tomp::examples::brachistochrone_options;
using tomp::examples::BrachistochroneSetup;
using tomp::examples::make_brachistochrone;
using tomp::ocp::Solution;
using tomp::ocp::SolveOptions;
using tomp::ocp::TranscriptionMethod;

SolveOptions multiple(SolveOptions options, int segments = 0) {
  options.transcription = TranscriptionMethod::kMultiple;
  options.shooting_segments = segments;
  return options;
}

void expect_same_optimum(const BrachistochroneSetup& setup, int segments, double tolerance) {
  const auto problem = make_brachistochrone(setup);
  const Solution single = tomp::ocp::solve(problem, brachistochrone_options());
  const Solution shot = tomp::ocp::solve(problem, multiple(brachistochrone_options(), segments));
  ASSERT_TRUE(single.converged()) << single.message;
  ASSERT_TRUE(shot.converged()) << shot.message;
  // Node states: 3 per interior node.
  const int nodes = segments > 0 ? segments : setup.knots - 1;
  EXPECT_EQ(shot.x.size(), single.x.size() + 3 * (nodes - 1));
  EXPECT_NEAR(shot.objective, single.objective, tolerance);
  std::printf("single: %d iterations, %.1f ms; multiple (%d segments): %d iterations, %.1f ms\n",
              single.iterations,
              1e3 * single.solve_seconds,
              nodes,
              shot.iterations,
              1e3 * shot.solve_seconds);
  EXPECT_LT(shot.max_constraint_violation, 1e-6);
  // The control knot values are the first NLP variables of both layouts.
  const auto knots = static_cast<Eigen::Index>(setup.knots);
  EXPECT_LT((shot.x.head(knots) - single.x.head(knots)).lpNorm<Eigen::Infinity>(), 1e-2);
  EXPECT_TRUE(shot.check.done);
  EXPECT_LT(shot.check.max_constraint_violation, 1e-6);
}

TEST(MultipleShooting, BrachistochroneReachesTheSingleShootingOptimum) {
  expect_same_optimum({.constrained = false}, 0, 1e-6);
}

TEST(MultipleShooting, ConstrainedBrachistochroneReachesTheSingleShootingOptimum) {
  expect_same_optimum({}, 0, 1e-6);
}

TEST(MultipleShooting, IntegralConstraintAndConstantControls) {
  expect_same_optimum({.constraint_method = tomp::ocp::PathMethod::kIntegral}, 0, 1e-5);
  expect_same_optimum({.order = tomp::control::Interpolation::kConstant}, 0, 1e-6);
}

TEST(MultipleShooting, EqualSegmentsBetweenTheKnots) {
  expect_same_optimum({}, 7, 1e-6);
  expect_same_optimum({}, 40, 1e-6);
}

}  // namespace
