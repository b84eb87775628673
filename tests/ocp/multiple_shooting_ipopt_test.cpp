// SPDX-License-Identifier: Apache-2.0
// Multiple shooting with IPOPT (its sparse Jacobian, exact or limited-memory Hessian) reaches
// single shooting's optimum: the brachistochrone (free final time, with and without its state
// constraint, N equal segments) and every benchmark file of tests/data within the file's
// reference tolerance.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <tomp/loader/problem_file.hpp>
#include <tomp/tomp.hpp>

#include "examples/brachistochrone.hpp"

namespace {

namespace fs = std::filesystem;
using tomp::ocp::Solution;
using tomp::ocp::SolveOptions;
using tomp::ocp::TranscriptionMethod;

bool have_ipopt() { return tomp::nlp::is_available(tomp::nlp::NlpSolver::kIpopt); }

SolveOptions multiple_ipopt(SolveOptions options, int segments) {
  options.transcription = TranscriptionMethod::kMultiple;
  options.shooting_segments = segments;
  options.nlp_solver = tomp::nlp::NlpSolver::kIpopt;
  return options;
}

TEST(MultipleShootingIpopt, BrachistochroneReachesTheSingleShootingOptimum) {
  if (!have_ipopt()) GTEST_SKIP() << "built without IPOPT";
  for (const bool constrained : {false, true}) {
    for (const int segments : {0, 7, 40}) {
      SCOPED_TRACE(::testing::Message()
                   << "constrained " << constrained << ", segments " << segments);
      const auto problem = tomp::examples::make_brachistochrone({.constrained = constrained});
      // The optimum compared with: single shooting solved well below the 1e-6 compared here
      // (at the common 1e-6 each solver ends within its own tolerance, possibly on either
      // side of the optimum: SLSQP 5e-7 below, IPOPT 6e-7 above for the constrained case).
      SolveOptions reference_options = tomp::examples::brachistochrone_options();
      reference_options.tolerance = 1e-10;
      const Solution single = tomp::ocp::solve(problem, reference_options);
      int callbacks = 0;
      SolveOptions options = multiple_ipopt(tomp::examples::brachistochrone_options(), segments);
      options.callback = [&](const tomp::ocp::IterationProgress& progress) {
        EXPECT_EQ(progress.iteration, ++callbacks);
      };
      const Solution shot = tomp::ocp::solve(problem, options);
      ASSERT_TRUE(single.converged()) << single.full_report();
      ASSERT_TRUE(shot.converged()) << shot.full_report();
      std::printf("single SLSQP %d it %.1f ms | multiple (%d) IPOPT %d it %.1f ms\n",
                  single.iterations,
                  1e3 * single.solve_seconds,
                  segments,
                  shot.iterations,
                  1e3 * shot.solve_seconds);
      EXPECT_EQ(callbacks, shot.iterations);
      EXPECT_NEAR(shot.objective, single.objective, 1e-6);
      EXPECT_NEAR(shot.parameter("tB"), single.parameter("tB"), 1e-6);
      EXPECT_LT(shot.max_constraint_violation, 1e-6);
      EXPECT_TRUE(shot.check.done);
      EXPECT_LT(shot.check.max_constraint_violation, 1e-6);
    }
  }
}

TEST(MultipleShootingIpopt, DerivativeScalingTakesTheDenseJacobianToTheSameOptimum) {
  // The scaling wraps the dense NLP, so with it IPOPT gets the dense Jacobian (solve.cpp).
  if (!have_ipopt()) GTEST_SKIP() << "built without IPOPT";
  const auto problem = tomp::examples::make_brachistochrone({.constrained = true});
  const SolveOptions sparse = multiple_ipopt(tomp::examples::brachistochrone_options(), 7);
  SolveOptions scaled = sparse;
  scaled.derivative_scaling = true;
  const Solution a = tomp::ocp::solve(problem, sparse);
  const Solution b = tomp::ocp::solve(problem, scaled);
  ASSERT_TRUE(a.converged()) << a.full_report();
  ASSERT_TRUE(b.converged()) << b.full_report();
  EXPECT_NEAR(b.objective, a.objective, 1e-6);
  EXPECT_LT(b.max_constraint_violation, 1e-6);
}

TEST(MultipleShootingIpopt, SolveOptionsReachIpopt) {
  if (!have_ipopt()) GTEST_SKIP() << "built without IPOPT";
  const auto problem = tomp::examples::make_brachistochrone();
  SolveOptions options = multiple_ipopt(tomp::examples::brachistochrone_options(), 0);
  options.max_iterations = 3;  // -> IPOPT's max_iter
  const Solution limited = tomp::ocp::solve(problem, options);
  EXPECT_EQ(limited.status, tomp::ocp::SolveStatus::kIterationLimit) << limited.full_report();
  EXPECT_EQ(limited.iterations, 3);
  options.max_iterations = 0;
  options.ipopt.limited_memory_history = 0;
  EXPECT_THROW(tomp::ocp::solve(problem, options), tomp::InvalidArgument);
}

TEST(MultipleShootingIpopt, TheHessianOptionOfProblemFiles) {
  const fs::path path = fs::path(TOMP_SOURCE_DIR) / "tests/data/S8-goddard-rocket.toml";
  const auto exact = tomp::loader::load_problem_file(path);
  EXPECT_EQ(std::get<tomp::loader::OcpFile>(exact.content).options.ipopt.hessian,
            tomp::nlp::IpoptHessian::kExact);
  const auto limited = tomp::loader::load_problem_file(
      path, std::vector<tomp::loader::Override>{{"ipopt_hessian", "limited_memory"}});
  EXPECT_EQ(std::get<tomp::loader::OcpFile>(limited.content).options.ipopt.hessian,
            tomp::nlp::IpoptHessian::kLimitedMemory);
  EXPECT_THROW(tomp::loader::load_problem_file(
                   path, std::vector<tomp::loader::Override>{{"ipopt_hessian", "bfgs"}}),
               tomp::Error);
}

TEST(MultipleShootingIpopt, BothHessiansReachTheBrachistochroneOptimum) {
  if (!have_ipopt()) GTEST_SKIP() << "built without IPOPT";
  const auto problem = tomp::examples::make_brachistochrone({.constrained = true});
  SolveOptions options = multiple_ipopt(tomp::examples::brachistochrone_options(), 0);
  const Solution exact = tomp::ocp::solve(problem, options);
  options.ipopt.hessian = tomp::nlp::IpoptHessian::kLimitedMemory;
  const Solution limited = tomp::ocp::solve(problem, options);
  ASSERT_TRUE(exact.converged()) << exact.full_report();
  ASSERT_TRUE(limited.converged()) << limited.full_report();
  EXPECT_NEAR(exact.objective, limited.objective, 1e-6);
  // Different steps: the option reaches IPOPT.
  ASSERT_FALSE(exact.history.empty());
  ASSERT_FALSE(limited.history.empty());
  EXPECT_NE(exact.history.front().objective, limited.history.front().objective);
}

class MultipleShootingIpoptFile : public testing::TestWithParam<const char*> {};

TEST_P(MultipleShootingIpoptFile, ReachesTheReferenceLikeSingleShooting) {
  if (!have_ipopt()) GTEST_SKIP() << "built without IPOPT";
  const fs::path path = fs::path(TOMP_SOURCE_DIR) / "tests/data" / GetParam();
  const auto loaded = tomp::loader::load_problem_file(
      path,
      std::vector<tomp::loader::Override>{{"transcription", "multiple"}, {"nlp_solver", "ipopt"}});
  const auto& ocp = std::get<tomp::loader::OcpFile>(loaded.content);
  const Solution shot = tomp::ocp::solve(ocp.problem, ocp.options);
  std::printf("%s: multiple IPOPT %s %d it %.1f ms obj %.8g (reference %.8g +- %.2g)\n",
              GetParam(),
              tomp::ocp::to_string(shot.status),
              shot.iterations,
              1e3 * shot.solve_seconds,
              shot.objective,
              loaded.reference->objective,
              loaded.reference->tolerance);
  ASSERT_TRUE(shot.converged()) << shot.full_report();
  EXPECT_NEAR(shot.objective, loaded.reference->objective, loaded.reference->tolerance);
  EXPECT_LT(shot.max_constraint_violation, 1e-5);
}

// Every file: S8 Goddard, S11 hanging chain and S13 hang glider converge with the exact
// Hessian (IpoptOptions::hessian, the default); with the limited-memory one they stopped at
// the iteration limit (docs/nlp.md, "Multiple shooting with IPOPT").
INSTANTIATE_TEST_SUITE_P(TestData,
                         MultipleShootingIpoptFile,
                         testing::Values("S1-bryson-denham.toml",
                                         "S2-brachistochrone-free-tf.toml",
                                         "S3-double-integrator-rest-to-rest.toml",
                                         "S4-zermelo-uniform-current.toml",
                                         "S5-van-der-pol.toml",
                                         "S6-rayleigh-unconstrained.toml",
                                         "S7-linear-tangent-steering.toml",
                                         "S8-goddard-rocket.toml",
                                         "S9-robot-arm-min-time.toml",
                                         "S10-catalyst-mixing.toml",
                                         "S11-hanging-chain.toml",
                                         "S12-gasoil-parameter-estimation.toml",
                                         "S13-hang-glider.toml",
                                         "S14-lotka-volterra-fishing.toml"));

}  // namespace
