// SPDX-License-Identifier: Apache-2.0
// The Manutec r3 problem files (examples/manutec-r3*.toml, the model in [definitions]) give
// the results of the C++ model of examples/manutec_r3.hpp: same iterations, tf and NLP
// vector to 1e-8; the load mass is a constant of the file (--set L=...).
#include <gtest/gtest.h>

#include <filesystem>
#include <tomp/loader/problem_file.hpp>
#include <tomp/tomp.hpp>

#include "examples/manutec_r3.hpp"

namespace {

namespace fs = std::filesystem;

tomp::loader::OcpFile load(const char* name, std::vector<tomp::loader::Override> overrides = {}) {
  const auto loaded =
      tomp::loader::load_problem_file(fs::path(TOMP_SOURCE_DIR) / "examples" / name, overrides);
  EXPECT_TRUE(loaded.is_ocp());
  EXPECT_TRUE(loaded.reference.has_value());
  return std::get<tomp::loader::OcpFile>(loaded.content);
}

void expect_same(const tomp::ocp::Solution& from_file, const tomp::ocp::Solution& from_cpp) {
  ASSERT_TRUE(from_file.converged()) << from_file.full_report();
  ASSERT_TRUE(from_cpp.converged()) << from_cpp.full_report();
  EXPECT_EQ(from_file.iterations, from_cpp.iterations);
  EXPECT_NEAR(from_file.parameter("tf"), from_cpp.parameter("tf"), 1e-8);
  ASSERT_EQ(from_file.x.size(), from_cpp.x.size());
  EXPECT_LT((from_file.x - from_cpp.x).lpNorm<Eigen::Infinity>(), 1e-8);
}

TEST(ManutecR3File, UnconstrainedGivesTheCppResult) {
  const auto file = load("manutec-r3.toml");
  expect_same(tomp::ocp::solve(file.problem, file.options),
              tomp::ocp::solve(tomp::examples::make_manutec_r3({.knots = 11}),
                               tomp::examples::manutec_r3_options()));
}

TEST(ManutecR3File, ConstrainedGivesTheCppResult) {
  const auto file = load("manutec-r3-constrained.toml");
  expect_same(tomp::ocp::solve(file.problem, file.options),
              tomp::ocp::solve(tomp::examples::make_manutec_r3({.constrained = true, .knots = 11}),
                               tomp::examples::manutec_r3_options()));
}

TEST(ManutecR3File, TheLoadIsAConstantOfTheFile) {
  const auto file = load("manutec-r3.toml", {{.name = "L", .value = "10"}});
  expect_same(tomp::ocp::solve(file.problem, file.options),
              tomp::ocp::solve(tomp::examples::make_manutec_r3({.load = 10.0, .knots = 11}),
                               tomp::examples::manutec_r3_options()));
}

}  // namespace
