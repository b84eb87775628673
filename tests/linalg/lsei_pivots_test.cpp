// SPDX-License-Identifier: Apache-2.0
// LSEI's elimination of equality rows by triangular pivots (multiple shooting's continuity
// rows): the same solution and multipliers as the orthogonal elimination. The reference is
// the same problem with C and d multiplied by a random orthogonal matrix: the same feasible
// set, rows without pivots (every column starts in the first row), so the orthogonal path
// solves it; its multipliers are Q times the ones of the original rows.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "tomp/linalg/lsei.hpp"

namespace {

using tomp::linalg::LseiSolver;
using tomp::linalg::LsqStatus;

struct Problem {
  Eigen::MatrixXd e, c, g;
  Eigen::VectorXd f, d, h;
};

// A multiple-shooting-shaped QP: `segments` segments of `states` node states and `controls`
// control values each (x = [w_0, s_1, w_1, s_2, ...]), continuity rows
// s_{k+1} - A_k s_k - B_k w_k = r_k (s_0 fixed), `final_rows` final conditions on s_N, both
// bounds of every variable and a few general inequality rows. `gain` scales A_k (above 1:
// an unstable chain).
Problem shooting_problem(
    std::mt19937& rng, int segments, int states, int controls, int final_rows, double gain) {
  std::normal_distribution<double> normal;
  const int block = controls + states;
  const int n = segments * block;
  Problem p;
  p.e = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    p.e(i, i) = 1.0 + std::abs(normal(rng));
    for (int j = i + 1; j < n; ++j) p.e(i, j) = 0.2 * normal(rng);
  }
  p.f = Eigen::VectorXd::NullaryExpr(n, [&] { return 2.0 * normal(rng); });
  const int mc = segments * states + final_rows;
  p.c = Eigen::MatrixXd::Zero(mc, n);
  p.d.resize(mc);
  for (int k = 0; k < segments; ++k) {
    const int w = k * block;          // w_k
    const int s_next = w + controls;  // s_{k+1}
    const int s_prev = w - states;    // s_k (none for k = 0)
    for (int i = 0; i < states; ++i) {
      const int row = k * states + i;
      p.c(row, s_next + i) = 1.0 + 0.1 * normal(rng);  // scaled identity
      for (int j = 0; j < controls; ++j) p.c(row, w + j) = -normal(rng);
      if (k > 0)
        for (int j = 0; j < states; ++j) p.c(row, s_prev + j) = -gain * normal(rng);
      p.d(row) = 0.1 * normal(rng);
    }
  }
  const int s_last = n - states;
  for (int r = 0; r < final_rows; ++r) {
    const int row = segments * states + r;
    for (int j = 0; j < states; ++j) p.c(row, s_last + j) = normal(rng);
    p.d(row) = 0.2 * normal(rng);
  }
  const int general = 3;
  p.g = Eigen::MatrixXd::Zero(general + 2 * n, n);
  p.h.resize(general + 2 * n);
  for (int r = 0; r < general; ++r) {
    p.g.row(r) = Eigen::RowVectorXd::NullaryExpr(n, [&] { return normal(rng); });
    p.h(r) = -0.5;
  }
  for (int i = 0; i < n; ++i) {
    p.g(general + i, i) = 1.0;
    p.h(general + i) = -1.0;
    p.g(general + n + i, i) = -1.0;
    p.h(general + n + i) = -1.0;
  }
  return p;
}

// Solves p and its rotated twin; expects equal solutions and multipliers (relative to their
// size) and returns the status; `pivot_rows` receives how many rows the first solve
// eliminated by pivots.
LsqStatus expect_same_as_orthogonal(const Problem& p,
                                    std::mt19937& rng,
                                    double tolerance,
                                    int* pivot_rows = nullptr) {
  std::normal_distribution<double> normal;
  const Eigen::Index mc = p.c.rows();
  const Eigen::MatrixXd q =
      Eigen::HouseholderQR<Eigen::MatrixXd>(Eigen::MatrixXd::NullaryExpr(mc, mc, [&] {
        return normal(rng);
      })).householderQ();
  const Eigen::MatrixXd qc = q * p.c;
  const Eigen::VectorXd qd = q * p.d;
  LseiSolver pivots, orthogonal;
  Eigen::VectorXd x, multipliers, x_ref, multipliers_ref;
  const LsqStatus status = pivots.solve(p.e, p.f, p.c, p.d, p.g, p.h, x, multipliers);
  const LsqStatus status_ref = orthogonal.solve(p.e, p.f, qc, qd, p.g, p.h, x_ref, multipliers_ref);
  EXPECT_EQ(status, status_ref);
  EXPECT_EQ(orthogonal.pivot_rows(), 0);  // the rotated rows have no pivots
  if (pivot_rows != nullptr) *pivot_rows = pivots.pivot_rows();
  if (status != LsqStatus::kOk || status_ref != LsqStatus::kOk) return status;
  EXPECT_EQ(pivots.equality_rank(), orthogonal.equality_rank());
  EXPECT_LT((x - x_ref).cwiseAbs().maxCoeff(), tolerance * (1.0 + x_ref.cwiseAbs().maxCoeff()));
  Eigen::VectorXd equality_ref = q.transpose() * multipliers_ref.head(mc);
  const double scale = 1.0 + multipliers.cwiseAbs().maxCoeff();
  EXPECT_LT((multipliers.head(mc) - equality_ref).cwiseAbs().maxCoeff(), tolerance * scale);
  if (p.g.rows() > 0) {
    EXPECT_LT(
        (multipliers.tail(p.g.rows()) - multipliers_ref.tail(p.g.rows())).cwiseAbs().maxCoeff(),
        tolerance * scale);
  }
  // And the KKT conditions of the original rows.
  EXPECT_LT((p.c * x - p.d).cwiseAbs().maxCoeff(), tolerance);
  EXPECT_TRUE(((p.g * x - p.h).array() >= -tolerance).all());
  const Eigen::VectorXd stationarity = p.e.transpose() * (p.e * x - p.f) -
                                       p.c.transpose() * multipliers.head(mc) -
                                       p.g.transpose() * multipliers.tail(p.g.rows());
  EXPECT_LT(stationarity.cwiseAbs().maxCoeff(), tolerance * scale);
  return status;
}

TEST(LseiPivots, ContinuityRowsGiveTheOrthogonalSolution) {
  std::mt19937 rng(1994);
  int solved = 0;
  for (int trial = 0; trial < 24; ++trial) {
    SCOPED_TRACE(trial);
    const int segments = 8 + trial % 9;
    const int states = 2 + trial % 4;
    const int controls = 1 + trial % 3;
    const Problem p = shooting_problem(rng, segments, states, controls, trial % 3, 0.8);
    ASSERT_GE(p.c.rows(), 16);  // enough rows for the pivot path
    int pivot_rows = 0;
    if (expect_same_as_orthogonal(p, rng, 1e-9, &pivot_rows) != LsqStatus::kOk) {
      // A failure (some random problems have incompatible rows) is the orthogonal path's.
      EXPECT_EQ(pivot_rows, 0);
      continue;
    }
    ++solved;
    // Every continuity row has its pivot (the node state it defines).
    EXPECT_EQ(pivot_rows, segments * states);
  }
  EXPECT_GE(solved, 20);
}

TEST(LseiPivots, WithoutInequalityRowsToo) {
  std::mt19937 rng(7);
  Problem p = shooting_problem(rng, 10, 3, 2, 2, 0.8);
  p.g.resize(0, p.e.cols());
  p.h.resize(0);
  int pivot_rows = 0;
  EXPECT_EQ(expect_same_as_orthogonal(p, rng, 1e-9, &pivot_rows), LsqStatus::kOk);
  EXPECT_EQ(pivot_rows, 30);
}

TEST(LseiPivots, PivotEliminationOffRunsTheOrthogonalPathOnTheSameRows) {
  std::mt19937 rng(733);
  const Problem p = shooting_problem(rng, 12, 3, 2, 1, 0.8);
  LseiSolver pivots, orthogonal;
  orthogonal.set_pivot_elimination(false);
  Eigen::VectorXd x, multipliers, x_ref, multipliers_ref;
  ASSERT_EQ(pivots.solve(p.e, p.f, p.c, p.d, p.g, p.h, x, multipliers), LsqStatus::kOk);
  ASSERT_EQ(orthogonal.solve(p.e, p.f, p.c, p.d, p.g, p.h, x_ref, multipliers_ref), LsqStatus::kOk);
  EXPECT_EQ(pivots.pivot_rows(), 36);
  EXPECT_EQ(orthogonal.pivot_rows(), 0);
  EXPECT_LT((x - x_ref).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + x_ref.cwiseAbs().maxCoeff()));
  EXPECT_LT((multipliers - multipliers_ref).cwiseAbs().maxCoeff(),
            1e-9 * (1.0 + multipliers_ref.cwiseAbs().maxCoeff()));
  // Switched back on, the same solver takes the pivots again.
  orthogonal.set_pivot_elimination(true);
  ASSERT_EQ(orthogonal.solve(p.e, p.f, p.c, p.d, p.g, p.h, x_ref, multipliers_ref), LsqStatus::kOk);
  EXPECT_EQ(orthogonal.pivot_rows(), 36);
}

TEST(LseiPivots, AnUnstableChainStaysAccurate) {
  // A_k with gain 4: C_RP^-1 grows like 4^k along the chain; beyond the growth limit the
  // orthogonal path takes over, below it the reduction must still be accurate.
  std::mt19937 rng(11);
  int fallbacks = 0;
  for (const int segments : {8, 14, 20}) {
    SCOPED_TRACE(segments);
    const Problem p = shooting_problem(rng, segments, 2, 1, 1, 4.0);
    int pivot_rows = 0;
    expect_same_as_orthogonal(p, rng, 1e-7, &pivot_rows);
    if (pivot_rows == 0) ++fallbacks;
  }
  EXPECT_GE(fallbacks, 1);  // the longest chains are left to the orthogonal path
}

TEST(LseiPivots, SameEqualitiesWithOtherRowsGiveTheSolveBitForBit) {
  // solve_with_same_equalities() reuses the reduction of E, f, C, d: the results for a new
  // G must be those of a fresh solve, exactly. Without final rows the reduced problem is an
  // LSI problem (its QR factorization is reused too), with them a reduced LSEI problem.
  std::mt19937 rng(2024);
  for (const int final_rows : {0, 2}) {
    SCOPED_TRACE(final_rows);
    const Problem p = shooting_problem(rng, 12, 3, 2, final_rows, 0.8);
    const Eigen::Index n = p.e.cols();
    // Two working sets of G's rows: the general rows and the lower bounds, then all rows.
    const Eigen::MatrixXd g1 = p.g.topRows(3 + n);
    const Eigen::VectorXd h1 = p.h.head(3 + n);
    LseiSolver reusing, fresh;
    Eigen::VectorXd x, multipliers, x_ref, multipliers_ref;
    ASSERT_EQ(reusing.solve(p.e, p.f, p.c, p.d, g1, h1, x, multipliers), LsqStatus::kOk);
    EXPECT_EQ(reusing.pivot_rows(), 36);
    const LsqStatus status =
        reusing.solve_with_same_equalities(p.e, p.f, p.c, p.d, p.g, p.h, x, multipliers);
    const LsqStatus status_ref = fresh.solve(p.e, p.f, p.c, p.d, p.g, p.h, x_ref, multipliers_ref);
    ASSERT_EQ(status, LsqStatus::kOk);
    EXPECT_EQ(status, status_ref);
    EXPECT_EQ(reusing.pivot_rows(), fresh.pivot_rows());
    EXPECT_EQ(reusing.equality_rank(), fresh.equality_rank());
    EXPECT_TRUE((x.array() == x_ref.array()).all());
    EXPECT_TRUE((multipliers.array() == multipliers_ref.array()).all());
    // And after a plain solve of another problem nothing stale is reused.
    const Problem q = shooting_problem(rng, 12, 3, 2, final_rows, 0.8);
    ASSERT_EQ(reusing.solve(q.e, q.f, q.c, q.d, q.g, q.h, x, multipliers), LsqStatus::kOk);
    ASSERT_EQ(fresh.solve(q.e, q.f, q.c, q.d, q.g, q.h, x_ref, multipliers_ref), LsqStatus::kOk);
    EXPECT_TRUE((x.array() == x_ref.array()).all());
  }
}

TEST(LseiPivots, NodeStatesLastGiveTheOrthogonalSolution) {
  // The layout of tomp's multiple shooting, x = [controls | node states]: the pivot columns
  // are the last ones. The same problem as shooting_problem's with its columns permuted.
  std::mt19937 rng(17);
  const int segments = 10, states = 4, controls = 2;
  Problem p = shooting_problem(rng, segments, states, controls, 2, 0.8);
  const int block = states + controls;
  const int n = segments * block;
  Eigen::VectorXi perm(n);  // new position of old column j
  int next_control = 0, next_state = segments * controls;
  for (int k = 0; k < segments; ++k) {
    for (int j = 0; j < controls; ++j) perm(k * block + j) = next_control++;
    for (int i = 0; i < states; ++i) perm(k * block + controls + i) = next_state++;
  }
  const Eigen::PermutationMatrix<Eigen::Dynamic> columns(perm);
  // E stays upper triangular only in the old order: use a QR of E P' as the new E.
  const Eigen::MatrixXd permuted_e = p.e * columns.transpose();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(permuted_e);
  const Eigen::MatrixXd r = qr.matrixQR().triangularView<Eigen::Upper>();
  Eigen::VectorXd qf = qr.householderQ().adjoint() * p.f;
  p.e = r;
  p.f = qf;
  p.c = p.c * columns.transpose();
  p.g = p.g * columns.transpose();
  int pivot_rows = 0;
  EXPECT_EQ(expect_same_as_orthogonal(p, rng, 1e-9, &pivot_rows), LsqStatus::kOk);
  EXPECT_EQ(pivot_rows, segments * states);
}

TEST(LseiPivots, InconsistentFinalRowsAreReportedAsByTheOrthogonalPath) {
  std::mt19937 rng(3);
  Problem p = shooting_problem(rng, 8, 2, 1, 0, 0.8);
  // Two equal final-state rows with different right-hand sides.
  const Eigen::Index n = p.e.cols();
  p.c.conservativeResize(p.c.rows() + 2, n);
  p.d.conservativeResize(p.d.size() + 2);
  p.c.bottomRows(2).setZero();
  p.c(p.c.rows() - 2, n - 1) = 1.0;
  p.c(p.c.rows() - 1, n - 1) = 1.0;
  p.d(p.d.size() - 2) = 0.1;
  p.d(p.d.size() - 1) = 0.3;
  LseiSolver lsei;
  Eigen::VectorXd x, multipliers;
  EXPECT_EQ(lsei.solve(p.e, p.f, p.c, p.d, p.g, p.h, x, multipliers), LsqStatus::kSingularC);
}

}  // namespace
