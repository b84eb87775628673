// SPDX-License-Identifier: Apache-2.0
// Problem files solved end to end: the brachistochrone files against the C++ model of
// examples/brachistochrone.hpp (same discretization, same result), HS65 to its f*, and every
// benchmark file of tests/data loads.
#include <gtest/gtest.h>

#include <filesystem>
#include <tomp/loader/problem_file.hpp>
#include <tomp/tomp.hpp>

#include "examples/brachistochrone.hpp"

namespace {

namespace fs = std::filesystem;
using tomp::loader::load_problem_file;

fs::path example(const char* name) { return fs::path(TOMP_SOURCE_DIR) / "examples" / name; }

void expect_same_as_cpp(const char* file, bool constrained, double reference) {
  const auto loaded = load_problem_file(example(file));
  ASSERT_TRUE(loaded.is_ocp());
  const auto& ocp_file = std::get<tomp::loader::OcpFile>(loaded.content);
  const tomp::ocp::Solution from_file = tomp::ocp::solve(ocp_file.problem, ocp_file.options);
  const tomp::ocp::Solution from_cpp =
      tomp::ocp::solve(tomp::examples::make_brachistochrone({.constrained = constrained}),
                       tomp::examples::brachistochrone_options());
  ASSERT_TRUE(from_file.converged()) << from_file.message;
  ASSERT_TRUE(from_cpp.converged()) << from_cpp.message;
  EXPECT_NEAR(from_file.objective, reference, 1e-4);
  EXPECT_NEAR(from_file.objective, from_cpp.objective, 1e-8);
  EXPECT_EQ(from_file.iterations, from_cpp.iterations);
  ASSERT_EQ(from_file.x.size(), from_cpp.x.size());
  EXPECT_LT((from_file.x - from_cpp.x).lpNorm<Eigen::Infinity>(), 1e-8);
}

TEST(SolveFile, BrachistochroneMatchesTheCppModel) {
  expect_same_as_cpp("brachistochrone.toml", false, 1.7725);
}

TEST(SolveFile, ConstrainedBrachistochroneMatchesTheCppModel) {
  expect_same_as_cpp("brachistochrone-constrained.toml", true, 1.7952);
}

TEST(SolveFile, Hs65ReachesItsOptimum) {
  const auto loaded = load_problem_file(example("hs65.toml"));
  ASSERT_FALSE(loaded.is_ocp());
  const auto& nlp_file = std::get<tomp::loader::NlpFile>(loaded.content);
  const auto summary = tomp::nlp::minimize(nlp_file.problem, nlp_file.guess, nlp_file.options);
  EXPECT_EQ(summary.status, tomp::nlp::SlsqpStatus::kConverged);
  EXPECT_NEAR(summary.objective, 0.9535288567, 1e-8);
  EXPECT_NEAR(summary.x(0), 3.650462, 1e-5);
  EXPECT_NEAR(summary.x(2), 4.620417, 1e-5);
}

TEST(SolveFile, EveryBenchmarkFileLoads) {
  int count = 0;
  for (const char* dir : {"", "robustness"}) {
    for (const auto& entry : fs::directory_iterator(fs::path(TOMP_TEST_DATA_DIR) / dir)) {
      if (entry.path().extension() != ".toml") continue;
      SCOPED_TRACE(entry.path().string());
      const auto loaded = load_problem_file(entry.path());
      EXPECT_TRUE(loaded.is_ocp());
      EXPECT_TRUE(loaded.reference.has_value());
      EXPECT_FALSE(loaded.title.empty());
      ++count;
    }
  }
  EXPECT_EQ(count, 19);
}

}  // namespace
