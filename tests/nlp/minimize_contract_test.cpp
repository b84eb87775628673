// SPDX-License-Identifier: Apache-2.0
// minimize() with a `functions` callable that breaks its contract: a constraint value or f
// left unwritten (uninitialized memory once: "converged" in release, "infeasible" under
// ASan), or c resized. Each is an InvalidArgument naming `functions` and the entry.
#include <gtest/gtest.h>

#include <string>

#include "tomp/error.hpp"
#include "tomp/nlp/minimize.hpp"

namespace {

using tomp::nlp::NlpProblem;

// min x0^2 + x1^2 s.t. x0 + x1 = 1, x0 >= 0.2.
NlpProblem problem_with(std::function<bool(const Eigen::VectorXd&, double&, Eigen::VectorXd&)> f) {
  NlpProblem problem;
  problem.num_variables = 2;
  problem.num_equalities = 1;
  problem.num_inequalities = 1;
  problem.functions = std::move(f);
  return problem;
}

std::string error_of(const NlpProblem& problem) {
  try {
    (void)tomp::nlp::minimize(problem, Eigen::Vector2d(0.5, 0.5));
  } catch (const tomp::InvalidArgument& e) {
    return e.what();
  }
  return "no InvalidArgument";
}

TEST(MinimizeContract, CorrectFunctionsSolve) {
  const auto summary =
      tomp::nlp::minimize(problem_with([](const Eigen::VectorXd& x, double& f, Eigen::VectorXd& c) {
                            f = x.squaredNorm();
                            c << x[0] + x[1] - 1.0, x[0] - 0.2;
                            return true;
                          }),
                          Eigen::Vector2d(0.5, 0.5));
  EXPECT_NEAR(summary.x[0], 0.5, 1e-6);
}

TEST(MinimizeContract, UnwrittenConstraintNamesFunctionsAndTheEntry) {
  const auto message =
      error_of(problem_with([](const Eigen::VectorXd& x, double& f, Eigen::VectorXd& c) {
        f = x.squaredNorm();
        c[0] = x[0] + x[1] - 1.0;  // c[1] forgotten
        return true;
      }));
  EXPECT_NE(message.find("problem.functions: c[1] was not written"), std::string::npos) << message;
}

TEST(MinimizeContract, UnwrittenObjectiveAndResizedConstraintsAreNamed) {
  const auto no_f =
      error_of(problem_with([](const Eigen::VectorXd& x, double&, Eigen::VectorXd& c) {
        c << x[0] + x[1] - 1.0, x[0] - 0.2;
        return true;
      }));
  EXPECT_NE(no_f.find("problem.functions: f was not written"), std::string::npos) << no_f;
  const auto resized =
      error_of(problem_with([](const Eigen::VectorXd& x, double& f, Eigen::VectorXd& c) {
        f = x.squaredNorm();
        c = Eigen::Vector3d::Zero();
        return true;
      }));
  EXPECT_NE(resized.find("resized to size 3"), std::string::npos) << resized;
}

}  // namespace
