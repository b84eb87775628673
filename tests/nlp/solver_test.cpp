// SPDX-License-Identifier: Apache-2.0
// The NLP backend interface (tomp/nlp/solver.hpp): names and statuses, and SLSQP behind the
// interface giving bit for bit the results of the reverse-communication Slsqp.
#include "tomp/nlp/solver.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>

#include "nlp/hs_problems.hpp"
#include "tomp/error.hpp"
#include "tomp/nlp/minimize.hpp"
#include "tomp/nlp/slsqp.hpp"

namespace {

using tomp::nlp::NlpProblem;
using tomp::nlp::NlpSolver;
using tomp::nlp::SlsqpStatus;
using tomp::nlp::SolverStatus;
using tomp::testing::nlp_problem_of;
using V = Eigen::VectorXd;
using M = Eigen::MatrixXd;

bool bitwise_equal(const V& a, const V& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(a(i)) != std::bit_cast<std::uint64_t>(b(i))) return false;
  }
  return true;
}

TEST(NlpSolverNames, RoundTripAndRejectUnknownNames) {
  for (const NlpSolver solver : {NlpSolver::kSlsqp, NlpSolver::kIpopt}) {
    EXPECT_EQ(tomp::nlp::parse_nlp_solver(tomp::nlp::to_string(solver)), solver);
  }
  EXPECT_EQ(tomp::nlp::to_string(NlpSolver::kSlsqp), "slsqp");
  EXPECT_EQ(tomp::nlp::to_string(NlpSolver::kIpopt), "ipopt");
  EXPECT_THAT([] { tomp::nlp::parse_nlp_solver("IPOPT"); },
              ::testing::ThrowsMessage<tomp::InvalidArgument>(
                  ::testing::HasSubstr(R"(expected one of "slsqp", "ipopt")")));
  for (const SolverStatus status : {SolverStatus::kConverged,
                                    SolverStatus::kIterationLimit,
                                    SolverStatus::kLineSearchFailed,
                                    SolverStatus::kInfeasible,
                                    SolverStatus::kNumericalError,
                                    SolverStatus::kInterrupted,
                                    SolverStatus::kUnbounded,
                                    SolverStatus::kSubproblemFailed}) {
    EXPECT_EQ(tomp::nlp::parse_solver_status(tomp::nlp::to_string(status)), status);
  }
  EXPECT_EQ(tomp::nlp::to_string(SolverStatus::kLineSearchFailed), "line_search_failed");
  EXPECT_THROW(tomp::nlp::parse_solver_status("Converged"), tomp::InvalidArgument);
  EXPECT_TRUE(tomp::nlp::is_available(NlpSolver::kSlsqp));
}

TEST(NlpSolverStatus, SlsqpStatusesMapOntoTheNeutralOnes) {
  EXPECT_EQ(tomp::nlp::status_of(SlsqpStatus::kConverged), SolverStatus::kConverged);
  EXPECT_EQ(tomp::nlp::status_of(SlsqpStatus::kIterationLimit), SolverStatus::kIterationLimit);
  EXPECT_EQ(tomp::nlp::status_of(SlsqpStatus::kLineSearchFailed), SolverStatus::kLineSearchFailed);
  EXPECT_EQ(tomp::nlp::status_of(SlsqpStatus::kInfeasible), SolverStatus::kInfeasible);
  EXPECT_EQ(tomp::nlp::status_of(SlsqpStatus::kInterrupted), SolverStatus::kInterrupted);
  EXPECT_EQ(tomp::nlp::status_of(SlsqpStatus::kUnbounded), SolverStatus::kUnbounded);
  for (const auto s : {SlsqpStatus::kQpIterationLimit,
                       SlsqpStatus::kSingularHessian,
                       SlsqpStatus::kSingularEqualities,
                       SlsqpStatus::kRankDeficient}) {
    EXPECT_EQ(tomp::nlp::status_of(s), SolverStatus::kSubproblemFailed) << to_string(s);
  }
  for (const auto s : {SlsqpStatus::kNumericalError,
                       SlsqpStatus::kNonFiniteStart,
                       SlsqpStatus::kNonFiniteGradient,
                       SlsqpStatus::kNotStarted,
                       SlsqpStatus::kRunning}) {
    EXPECT_EQ(tomp::nlp::status_of(s), SolverStatus::kNumericalError) << to_string(s);
  }
}

// The reverse-communication loop written out, as a user of Slsqp would.
tomp::nlp::SlsqpSummary by_hand(const tomp::testing::HsProblem& p,
                                const tomp::nlp::SlsqpOptions& options) {
  tomp::nlp::Slsqp solver(p.n, p.num_equalities, p.num_inequalities, p.lower, p.upper, options);
  double f = 0.0;
  V c(p.m()), g(p.n);
  M a(p.m(), p.n);
  for (auto request = solver.start(p.x0); request != tomp::nlp::Request::kDone;
       request = solver.resume()) {
    if (request != tomp::nlp::Request::kEvaluateGradients) {
      p.functions(solver.x(), f, c);
      solver.set_functions(f, c);
    }
    if (request != tomp::nlp::Request::kEvaluateFunctions) {
      p.gradients(solver.x(), g, a);
      solver.set_gradients(g, a);
    }
  }
  return solver.summary();
}

class SlsqpBehindTheInterface : public ::testing::TestWithParam<tomp::testing::HsProblem> {};

TEST_P(SlsqpBehindTheInterface, IsBitIdenticalToTheReverseCommunicationSolver) {
  const auto& p = GetParam();
  tomp::nlp::SolverOptions options;
  options.common.accuracy = 1e-8;
  int callbacks = 0;
  options.common.callback = [&](const tomp::nlp::IterationRecord&) { ++callbacks; };
  const auto reference = by_hand(p, options.common);
  const auto summary = tomp::nlp::make_solver(options)->solve(nlp_problem_of(p), p.x0);
  EXPECT_EQ(summary.solver, NlpSolver::kSlsqp);
  EXPECT_EQ(summary.status, tomp::nlp::status_of(reference.status));
  EXPECT_EQ(summary.backend_status, tomp::nlp::to_string(reference.status));
  EXPECT_TRUE(bitwise_equal(summary.x, reference.x)) << p.name;
  EXPECT_TRUE(bitwise_equal(summary.multipliers, reference.multipliers)) << p.name;
  EXPECT_EQ(std::bit_cast<std::uint64_t>(summary.objective),
            std::bit_cast<std::uint64_t>(reference.objective));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(summary.kkt_measure),
            std::bit_cast<std::uint64_t>(reference.kkt_measure));
  EXPECT_EQ(summary.iterations, reference.iterations);
  EXPECT_EQ(summary.function_evaluations, reference.function_evaluations);
  EXPECT_EQ(summary.gradient_evaluations, reference.gradient_evaluations);
  EXPECT_EQ(summary.hessian_resets, reference.hessian_resets);
  EXPECT_EQ(summary.records.size(), reference.records.size());
  EXPECT_EQ(callbacks, 2 * static_cast<int>(reference.records.size()));
  // minimize() with either kind of options is the same solve too.
  const auto through_minimize = tomp::nlp::minimize(nlp_problem_of(p), p.x0, options);
  EXPECT_TRUE(bitwise_equal(through_minimize.x, reference.x)) << p.name;
  const auto slsqp_minimize = tomp::nlp::minimize(nlp_problem_of(p), p.x0, options.common);
  EXPECT_TRUE(bitwise_equal(slsqp_minimize.x, reference.x)) << p.name;
}

INSTANTIATE_TEST_SUITE_P(Hs,
                         SlsqpBehindTheInterface,
                         ::testing::ValuesIn(tomp::testing::hs_problems()),
                         [](const ::testing::TestParamInfo<tomp::testing::HsProblem>& param) {
                           return param.param.name;
                         });

// HS71-like with a sparse structure: min x0 x3 (x0 + x1 + x2) + x2 s.t. the product >= 25 and
// the sum of squares = 40, 1 <= x <= 5. Row 0 (squares) and row 1 (product) are dense here,
// so the structure below lists all 8 entries, in a shuffled order.
struct Hs71 {
  NlpProblem problem;
  tomp::nlp::JacobianStructure structure;
};

Hs71 hs71() {
  Hs71 out;
  out.problem = NlpProblem{4, 1, 1, V::Constant(4, 1.0), V::Constant(4, 5.0), {}, {}};
  out.problem.functions = [](const V& x, double& f, V& c) {
    f = x(0) * x(3) * (x(0) + x(1) + x(2)) + x(2);
    c(0) = x.squaredNorm() - 40.0;
    c(1) = x(0) * x(1) * x(2) * x(3) - 25.0;
    return true;
  };
  out.structure.rows = {1, 0, 1, 0, 1, 0, 1, 0};
  out.structure.cols = {3, 3, 2, 2, 1, 1, 0, 0};
  out.structure.gradients = [](const V& x, V& g, V& values) {
    g(0) = x(3) * (2.0 * x(0) + x(1) + x(2));
    g(1) = x(0) * x(3);
    g(2) = x(0) * x(3) + 1.0;
    g(3) = x(0) * (x(0) + x(1) + x(2));
    const double p = x(0) * x(1) * x(2) * x(3);
    for (int j = 0; j < 4; ++j) {
      values(2 * (3 - j)) = p / x(j);        // product row
      values(2 * (3 - j) + 1) = 2.0 * x(j);  // squares row
    }
    return true;
  };
  return out;
}

TEST(NlpSolverStructure, SlsqpUsesTheStructuresGradients) {
  const auto [problem, structure] = hs71();
  const V x0{{1.0, 5.0, 5.0, 1.0}};
  const auto summary = tomp::nlp::minimize(problem, x0, tomp::nlp::SolverOptions{}, structure);
  EXPECT_EQ(summary.status, SolverStatus::kConverged) << summary.message;
  EXPECT_NEAR(summary.objective, 17.0140173, 1e-6);
  EXPECT_EQ(summary.finite_difference_evaluations, 0);
}

TEST(NlpSolverStructure, InvalidStructuresAreRejected) {
  auto [problem, structure] = hs71();
  const V x0{{1.0, 5.0, 5.0, 1.0}};
  auto expect_rejected = [&](tomp::nlp::JacobianStructure s, const char* text) {
    EXPECT_THAT([&] { tomp::nlp::minimize(problem, x0, tomp::nlp::SolverOptions{}, s); },
                ::testing::ThrowsMessage<tomp::InvalidArgument>(::testing::HasSubstr(text)));
  };
  auto out_of_range = structure;
  out_of_range.rows[0] = 2;
  expect_rejected(out_of_range, "outside the 2 x 4 Jacobian");
  auto twice = structure;
  twice.cols[0] = 2;
  expect_rejected(twice, "entry (1, 2) appears twice");
  auto unequal = structure;
  unequal.cols.pop_back();
  expect_rejected(unequal, "8 rows but 7 cols");
  tomp::nlp::JacobianStructure no_entries;
  no_entries.gradients = structure.gradients;
  expect_rejected(no_entries, "has no entries");
}

TEST(NlpSolverFactory, ValidatesTheCommonOptions) {
  tomp::nlp::SolverOptions options;
  options.common.accuracy = -1.0;
  EXPECT_THROW(tomp::nlp::make_solver(options), tomp::InvalidArgument);
  options.common.accuracy = 1e-6;
  EXPECT_EQ(tomp::nlp::make_solver(options)->kind(), NlpSolver::kSlsqp);
}

}  // namespace
