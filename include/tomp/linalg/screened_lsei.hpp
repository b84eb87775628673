// SPDX-License-Identifier: Apache-2.0
// LSEI with screened inequality rows: min ||E x - f|| s.t. C x = d, G x >= h, solved on a
// working subset of G's rows that grows by the rows its solution violates. The least-squares
// problems of SLSQP carry every bound of x and every path-constraint sample as an inequality
// row, most of them far from active; the cost of the LSI reduction (G R^-1) and of the NNLS
// dual grows with the number of rows, while what decides the solution is the few that are
// active. When E has full column rank the problem is strictly convex and its solution is
// unique, so a solution of the subset that satisfies every omitted row solves the whole
// problem, with zero multipliers on the omitted rows: the result equals LseiSolver's on all
// rows up to rounding.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "tomp/linalg/lsei.hpp"
#include "tomp/linalg/lsq_status.hpp"

namespace tomp::linalg {

/// LseiSolver on a working set of inequality rows. The working set starts from the rows
/// that were active (positive multiplier) in the previous solve of the same row count, the
/// rows active or violated at x = 0 (h_i >= 0) and the row of largest h_i (never empty);
/// each round adds every omitted row the solution violates. A failure on a subset, or more than
/// kMaxRounds rounds, falls back to one solve on all rows, so statuses are exactly LseiSolver's.
class ScreenedLseiSolver {
 public:
  /// Rounds of growing the working set before the fallback to all rows.
  static constexpr int kMaxRounds = 8;

  /// Passed to the inner LseiSolver.
  void set_max_iterations(int max_iterations) noexcept { lsei_.set_max_iterations(max_iterations); }
  /// Passed to the inner LseiSolver.
  void set_rank_tolerance(double tolerance) noexcept { lsei_.set_rank_tolerance(tolerance); }

  /// Forgets the previous active rows: the next solve starts as a first one.
  void reset() noexcept { active_.clear(); }

  /// As LseiSolver::solve (same arguments, sizes, statuses and multipliers: equalities first,
  /// then one per row of G, zero for the rows left out).
  LsqStatus solve(const Eigen::Ref<const Eigen::MatrixXd>& e,
                  const Eigen::Ref<const Eigen::VectorXd>& f,
                  const Eigen::Ref<const Eigen::MatrixXd>& c,
                  const Eigen::Ref<const Eigen::VectorXd>& d,
                  const Eigen::Ref<const Eigen::MatrixXd>& g,
                  const Eigen::Ref<const Eigen::VectorXd>& h,
                  Eigen::VectorXd& x,
                  Eigen::VectorXd& multipliers);

  /// The numerical rank of C found by the last solve.
  int equality_rank() const noexcept { return lsei_.equality_rank(); }
  /// Rows of G in the last solve's final working set (all rows after a fallback).
  Eigen::Index working_rows() const noexcept { return working_rows_; }
  /// Solves of the inner LseiSolver in the last solve (1: the first working set held).
  int rounds() const noexcept { return rounds_; }

 private:
  LseiSolver lsei_;
  std::vector<char> active_;   // per row of G: active in the previous solve
  std::vector<char> working_;  // per row of G: in the current working set
  std::vector<Eigen::Index> rows_;
  Eigen::MatrixXd g_work_;
  Eigen::VectorXd h_work_, lambda_work_, residual_;
  Eigen::Index working_rows_ = 0;
  int rounds_ = 0;
};

}  // namespace tomp::linalg
