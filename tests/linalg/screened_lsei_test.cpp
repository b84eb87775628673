// SPDX-License-Identifier: Apache-2.0
// Tests of ScreenedLseiSolver: the same solution, multipliers and statuses as LseiSolver on
// all rows, from working sets that leave most rows out.
#include "tomp/linalg/screened_lsei.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "tomp/linalg/lsei.hpp"

namespace {

using tomp::linalg::LseiSolver;
using tomp::linalg::LsqStatus;
using tomp::linalg::ScreenedLseiSolver;

// An SLSQP-shaped problem: E square upper triangular and well conditioned, mc equality rows,
// general rows with random offsets, and both bounds of every variable as rows (+-e_i).
struct Problem {
  Eigen::MatrixXd e, c, g;
  Eigen::VectorXd f, d, h;
};

Problem random_problem(std::mt19937& rng, int n, int mc, int general, double bound) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(-1.0, 0.2);
  Problem p;
  p.e = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    p.e(i, i) = 1.0 + std::abs(normal(rng));
    for (int j = i + 1; j < n; ++j) p.e(i, j) = 0.3 * normal(rng);
  }
  p.f = Eigen::VectorXd::NullaryExpr(n, [&] { return 3.0 * normal(rng); });
  p.c = Eigen::MatrixXd::NullaryExpr(mc, n, [&] { return normal(rng); });
  p.d = Eigen::VectorXd::NullaryExpr(mc, [&] { return 0.1 * normal(rng); });
  p.g = Eigen::MatrixXd::Zero(general + 2 * n, n);
  p.h.resize(general + 2 * n);
  for (int r = 0; r < general; ++r) {
    p.g.row(r) = Eigen::RowVectorXd::NullaryExpr(n, [&] { return normal(rng); });
    p.h(r) = uniform(rng);  // x = 0 satisfies most rows; a few are violated there
  }
  for (int i = 0; i < n; ++i) {
    p.g(general + i, i) = 1.0;  // x_i >= -bound
    p.h(general + i) = -bound;
    p.g(general + n + i, i) = -1.0;  // x_i <= bound
    p.h(general + n + i) = -bound;
  }
  return p;
}

TEST(ScreenedLsei, EqualsTheSolveOnAllRows) {
  std::mt19937 rng(733);
  int screened = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 4 + trial % 17;
    const int mc = trial % 3;
    const Problem p = random_problem(rng, n, mc, 3 * n, 0.5 + 0.05 * (trial % 11));
    LseiSolver full;
    ScreenedLseiSolver lazy;
    Eigen::VectorXd x_full, m_full, x_lazy, m_lazy;
    const LsqStatus s_full = full.solve(p.e, p.f, p.c, p.d, p.g, p.h, x_full, m_full);
    const LsqStatus s_lazy = lazy.solve(p.e, p.f, p.c, p.d, p.g, p.h, x_lazy, m_lazy);
    ASSERT_EQ(s_lazy, s_full) << "trial " << trial;
    if (s_full != LsqStatus::kOk) continue;
    EXPECT_LT((x_lazy - x_full).cwiseAbs().maxCoeff(), 1e-10) << "trial " << trial;
    ASSERT_EQ(m_lazy.size(), m_full.size());
    EXPECT_LT((m_lazy - m_full).cwiseAbs().maxCoeff(), 1e-8 * (1.0 + m_full.cwiseAbs().maxCoeff()))
        << "trial " << trial;
    if (lazy.working_rows() < p.g.rows()) ++screened;
  }
  // The point of it: most solves ran on a proper subset of the rows.
  EXPECT_GT(screened, 40);
}

TEST(ScreenedLsei, ARepeatedSolveStartsFromTheActiveRows) {
  std::mt19937 rng(94);
  const Problem p = random_problem(rng, 12, 1, 30, 0.4);
  ScreenedLseiSolver lazy;
  Eigen::VectorXd x1, m1, x2, m2;
  ASSERT_EQ(lazy.solve(p.e, p.f, p.c, p.d, p.g, p.h, x1, m1), LsqStatus::kOk);
  ASSERT_LT(lazy.working_rows(), p.g.rows());
  ASSERT_EQ(lazy.solve(p.e, p.f, p.c, p.d, p.g, p.h, x2, m2), LsqStatus::kOk);
  EXPECT_EQ(lazy.rounds(), 1);  // the active rows of the first solve are all it needs
  EXPECT_LT((x2 - x1).cwiseAbs().maxCoeff(), 1e-12);
  // reset() forgets them: the first solve's path again.
  lazy.reset();
  Eigen::VectorXd x3, m3;
  ASSERT_EQ(lazy.solve(p.e, p.f, p.c, p.d, p.g, p.h, x3, m3), LsqStatus::kOk);
  EXPECT_EQ(x3, x1);
}

TEST(ScreenedLsei, IncompatibleRowsAreReportedAsByTheFullSolve) {
  // x1 >= 1 and x1 <= -1 (as -x1 >= 1) among rows that x = 0 satisfies.
  Eigen::MatrixXd e = Eigen::MatrixXd::Identity(3, 3);
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(6, 3);
  Eigen::VectorXd h(6);
  g(0, 1) = 1.0;
  h(0) = -5.0;
  g(1, 0) = 1.0;
  h(1) = 1.0;
  g(2, 2) = 1.0;
  h(2) = -5.0;
  g(3, 0) = -1.0;
  h(3) = 1.0;
  g(4, 1) = -1.0;
  h(4) = -5.0;
  g(5, 2) = -1.0;
  h(5) = -5.0;
  const Eigen::MatrixXd c(0, 3);
  const Eigen::VectorXd d(0);
  ScreenedLseiSolver lazy;
  Eigen::VectorXd x, m;
  EXPECT_EQ(lazy.solve(e, Eigen::Vector3d(1, 2, 3), c, d, g, h, x, m), LsqStatus::kIncompatible);
}

TEST(ScreenedLsei, RowsViolatedOnlyAtTheSolutionAreAdded) {
  // min ||x - (3, 3)|| s.t. x1 <= 1, x2 <= 2, x1 + x2 >= -10: every row holds at x = 0, so
  // the first working set is the row of largest h (x1 <= 1) alone; its solution (1, 3)
  // violates x2 <= 2, which the second round adds. The multipliers are the full problem's.
  Eigen::MatrixXd e = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd g(3, 2);
  g << -1, 0, 0, -1, 1, 1;
  Eigen::VectorXd h(3);
  h << -1, -2, -10;
  const Eigen::MatrixXd c(0, 2);
  const Eigen::VectorXd d(0);
  ScreenedLseiSolver lazy;
  Eigen::VectorXd x, m;
  ASSERT_EQ(lazy.solve(e, Eigen::Vector2d(3, 3), c, d, g, h, x, m), LsqStatus::kOk);
  EXPECT_LT((x - Eigen::Vector2d(1, 2)).norm(), 1e-14);
  EXPECT_EQ(lazy.rounds(), 2);
  EXPECT_NEAR(m(0), 2.0, 1e-13);
  EXPECT_NEAR(m(1), 1.0, 1e-13);
  EXPECT_EQ(m(2), 0.0);
}

TEST(ScreenedLsei, EqualityRowsOfFullRankDetermineXAsInLsei) {
  // mc = n: LSEI solves C x = d and does not consider G; the screened solve must not loop
  // adding rows that LSEI ignores.
  Eigen::MatrixXd e = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd c = Eigen::MatrixXd::Identity(2, 2);
  Eigen::VectorXd d(2);
  d << 5, 5;
  Eigen::MatrixXd g(2, 2);
  g << -1, 0, 0, -1;  // x <= 1, violated by C's x
  Eigen::VectorXd h(2);
  h << -1, -1;
  LseiSolver full;
  ScreenedLseiSolver lazy;
  Eigen::VectorXd x_full, m_full, x, m;
  const LsqStatus s_full = full.solve(e, Eigen::Vector2d(0, 0), c, d, g, h, x_full, m_full);
  EXPECT_EQ(lazy.solve(e, Eigen::Vector2d(0, 0), c, d, g, h, x, m), s_full);
  EXPECT_EQ(x, x_full);
  EXPECT_LE(lazy.rounds(), 2);
}

TEST(ScreenedLsei, WithoutInequalityRowsItIsTheLseiSolve) {
  Eigen::MatrixXd e(2, 2);
  e << 2, 1, 0, 1;
  const Eigen::MatrixXd c(0, 2), g(0, 2);
  const Eigen::VectorXd d(0), h(0);
  ScreenedLseiSolver lazy;
  Eigen::VectorXd x, m;
  ASSERT_EQ(lazy.solve(e, Eigen::Vector2d(3, 1), c, d, g, h, x, m), LsqStatus::kOk);
  EXPECT_LT((e * x - Eigen::Vector2d(3, 1)).norm(), 1e-14);
  EXPECT_EQ(lazy.working_rows(), 0);
}

}  // namespace
