// SPDX-License-Identifier: Apache-2.0
// Single shooting stays bit-identical through the multiple-shooting refactor: the x, the
// objective and the iteration count of a few solves are compared hex-exact with
// tests/ocp/data/single_shooting_reference.txt, which the build before the refactor wrote
// (TOMP_RECORD_SINGLE_SHOOTING=<file> rewrites it; only for a deliberate change of results:
// it was rewritten since for the trust box on free times and SLSQP's second-order
// correction, and for SLSQP's sizing of B (SlsqpOptions::self_scaling), which change the
// iterates by design; and for the QP on a screened working set of inequality rows
// (linalg::ScreenedLseiSolver), which changes them by rounding only: every iteration count
// stayed, x moved by <= 4e-13 (6e-8 with forward differences); and for LSEI's clearing of
// inequality rows implied by the equality rows, by rounding only: S1 moved by 1.6e-13 in the
// same 9 iterations, every other case stayed bit-identical).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <tomp/loader/problem_file.hpp>
#include <tomp/tomp.hpp>

#include "examples/brachistochrone.hpp"

namespace {

namespace fs = std::filesystem;

/// One line: name, iterations, objective and x in hexadecimal floating point.
std::string fingerprint(const std::string& name, const tomp::ocp::Solution& solution) {
  std::string line = fmt::format("{} {} {:a}", name, solution.iterations, solution.objective);
  for (Eigen::Index j = 0; j < solution.x.size(); ++j) {
    line += fmt::format(" {:a}", solution.x[j]);
  }
  return line;
}

std::map<std::string, std::string> solve_cases() {
  using tomp::examples::brachistochrone_options;
  using tomp::examples::BrachistochroneSetup;
  using tomp::examples::make_brachistochrone;
  std::map<std::string, std::string> lines;
  auto add = [&](const std::string& name,
                 const tomp::ocp::Problem& problem,
                 const tomp::ocp::SolveOptions& options) {
    lines[name] = fingerprint(name, tomp::ocp::solve(problem, options));
  };
  add("brachistochrone-exact", make_brachistochrone(), brachistochrone_options());
  auto forward = brachistochrone_options();
  forward.gradients = tomp::ocp::GradientMethod::kForward;
  forward.threads = 2;
  add("brachistochrone-forward", make_brachistochrone(), forward);
  add("brachistochrone-integral",
      make_brachistochrone({.constraint_method = tomp::ocp::PathMethod::kIntegral}),
      brachistochrone_options());
  add("brachistochrone-constant",
      make_brachistochrone({.order = tomp::control::Interpolation::kConstant}),
      brachistochrone_options());
  const fs::path source(TOMP_SOURCE_DIR);
  for (const auto& file : {source / "tests/data/S1-bryson-denham.toml",
                           source / "tests/data/S2-brachistochrone-free-tf.toml",
                           source / "tests/data/S7-linear-tangent-steering.toml",
                           source / "tests/data/S12-gasoil-parameter-estimation.toml",
                           source / "examples/interior-point.toml",
                           source / "examples/free-final-time.toml"}) {
    const auto loaded = tomp::loader::load_problem_file(file);
    const auto& ocp = std::get<tomp::loader::OcpFile>(loaded.content);
    add(file.stem().string(), ocp.problem, ocp.options);
  }
  return lines;
}

TEST(SingleShootingIdentity, ResultsAreBitIdenticalToTheRecordedOnes) {
  const auto lines = solve_cases();
  if (const char* record = std::getenv("TOMP_RECORD_SINGLE_SHOOTING")) {
    std::ofstream out(record);
    for (const auto& [name, line] : lines) out << line << '\n';
    GTEST_SKIP() << "recorded to " << record;
  }
  std::ifstream in(fs::path(TOMP_SOURCE_DIR) / "tests/ocp/data/single_shooting_reference.txt");
  ASSERT_TRUE(in) << "missing reference file";
  std::map<std::string, std::string> stored;
  for (std::string line; std::getline(in, line);) {
    stored[line.substr(0, line.find(' '))] = line;
  }
  ASSERT_EQ(stored.size(), lines.size());
  for (const auto& [name, line] : lines) {
    EXPECT_EQ(line, stored[name]) << name;
  }
}

}  // namespace
