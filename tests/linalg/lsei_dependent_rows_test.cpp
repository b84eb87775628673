// SPDX-License-Identifier: Apache-2.0
// LSEI with inequality rows that depend on the equality rows (a state bound or path
// constraint sampled where a final condition fixes the same state: a copy of an equality
// row). Implied by the equalities, such a row is cleared: the solution is the one without
// it and its multiplier is 0, even when rounding puts it a hair outside; contradicting them,
// the QP is incompatible. Both eliminations: orthogonal (few equality rows) and by pivots
// (many continuity-like rows).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "tomp/linalg/lsei.hpp"

namespace {

using tomp::linalg::LseiSolver;
using tomp::linalg::LsqStatus;

struct Qp {
  Eigen::MatrixXd e, c, g;
  Eigen::VectorXd f, d, h;
};

// SLSQP-shaped: E upper triangular n x n, `mc` equality rows. With `chain`, the equality rows
// are a chain with triangular pivots (row k's pivot column k + 1 is zero in earlier rows),
// as multiple shooting's continuity rows, so LSEI eliminates them by pivots.
Qp random_qp(std::mt19937& rng, int n, int mc, bool chain) {
  std::normal_distribution<double> normal;
  Qp p;
  p.e = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    p.e(i, i) = 1.0 + std::abs(normal(rng));
    for (int j = i + 1; j < n; ++j) p.e(i, j) = 0.3 * normal(rng);
  }
  p.f = Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); });
  p.c = Eigen::MatrixXd::Zero(mc, n);
  for (int r = 0; r < mc; ++r) {
    if (chain) {
      p.c(r, r + 1) = 1.0;
      p.c(r, r) = -0.8 * normal(rng);
    } else {
      p.c.row(r) = Eigen::RowVectorXd::NullaryExpr(n, [&] { return normal(rng); });
    }
  }
  p.d = Eigen::VectorXd::NullaryExpr(mc, [&] { return 0.3 * normal(rng); });
  // Two general rows, inactive or active as they come.
  p.g = Eigen::MatrixXd::NullaryExpr(2, n, [&] { return normal(rng); });
  p.h = Eigen::VectorXd::Constant(2, -0.5);
  return p;
}

// p with copies of equality rows appended to G: row c_k x >= d_k + offset, k = `rows`.
Qp with_copies(const Qp& p, const std::vector<int>& rows, double offset) {
  Qp q = p;
  const auto mg = p.g.rows();
  const auto extra = static_cast<Eigen::Index>(rows.size());
  q.g.conservativeResize(mg + extra, Eigen::NoChange);
  q.h.conservativeResize(mg + extra);
  for (Eigen::Index i = 0; i < extra; ++i) {
    const int k = rows[static_cast<std::size_t>(i)];
    q.g.row(mg + i) = p.c.row(k);
    q.h(mg + i) = p.d(k) + offset * (1.0 + std::abs(p.d(k)));
  }
  return q;
}

LsqStatus solve(const Qp& p, Eigen::VectorXd& x, Eigen::VectorXd& lambda, int* pivot_rows) {
  LseiSolver lsei;
  const LsqStatus status = lsei.solve(p.e, p.f, p.c, p.d, p.g, p.h, x, lambda);
  if (pivot_rows != nullptr) *pivot_rows = lsei.pivot_rows();
  return status;
}

void expect_copies_are_cleared(bool chain) {
  std::mt19937 rng(chain ? 11 : 7);
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE(::testing::Message() << "trial " << trial);
    const int mc = chain ? 20 : 3;
    const Qp p = random_qp(rng, chain ? 24 : 8, mc, chain);
    Eigen::VectorXd x0, lambda0;
    int pivots = 0;
    ASSERT_EQ(solve(p, x0, lambda0, &pivots), LsqStatus::kOk);
    EXPECT_EQ(pivots > 0, chain);
    // Copies exactly on, and a rounding error outside, the equalities' value.
    for (const double offset : {0.0, 4e-16, -4e-16}) {
      SCOPED_TRACE(::testing::Message() << "offset " << offset);
      const Qp q = with_copies(p, {0, mc - 1}, offset);
      Eigen::VectorXd x, lambda;
      ASSERT_EQ(solve(q, x, lambda, nullptr), LsqStatus::kOk);
      EXPECT_LT((x - x0).lpNorm<Eigen::Infinity>(), 1e-12 * (1.0 + x0.lpNorm<Eigen::Infinity>()));
      const auto copies = lambda.tail(2);
      EXPECT_EQ(copies(0), 0.0);
      EXPECT_EQ(copies(1), 0.0);
      const double size = 1.0 + lambda0.lpNorm<Eigen::Infinity>();
      EXPECT_LT((lambda.head(mc + 2) - lambda0).lpNorm<Eigen::Infinity>(), 1e-10 * size);
    }
  }
}

TEST(LseiDependentRows, CopiesOfEqualityRowsAreClearedByTheOrthogonalElimination) {
  expect_copies_are_cleared(false);
}

TEST(LseiDependentRows, CopiesOfEqualityRowsAreClearedByThePivotElimination) {
  expect_copies_are_cleared(true);
}

TEST(LseiDependentRows, ACopyThatContradictsTheEqualitiesIsIncompatible) {
  for (const bool chain : {false, true}) {
    SCOPED_TRACE(::testing::Message() << "chain " << chain);
    std::mt19937 rng(3);
    const int mc = chain ? 20 : 3;
    const Qp q = with_copies(random_qp(rng, chain ? 24 : 8, mc, chain), {1}, 1e-3);
    Eigen::VectorXd x, lambda;
    EXPECT_EQ(solve(q, x, lambda, nullptr), LsqStatus::kIncompatible);
  }
}

}  // namespace
