// SPDX-License-Identifier: Apache-2.0
// Equality- and inequality-constrained least squares, min ||E x - f|| subject to C x = d and
// G x >= h (Lawson and Hanson 1974, ch. 23.6, algorithm LSEI as used in Kraft's SLSQP). The
// equality rows are eliminated by an orthogonal transformation (blocked Householder QR of C');
// linearly dependent equality rows are detected by a rank-revealing QR and dropped when they
// are consistent (Kraft's original stopped with "singular C"); the rest is an LSI problem, or
// an HFTI least-squares problem when there are no inequality rows. A square upper-triangular E
// (SLSQP's E = D^1/2 L') is recognized: with few equality rows its reduced triangular factor is
// obtained by Givens rotations, with none E itself is LSI's factor (no QR in either case).
// Many equality rows with triangular pivots (multiple shooting's continuity rows) are
// eliminated by variable reduction instead, when that stays accurate (pivot_rows()).
#pragma once

#include <Eigen/Core>
#include <Eigen/QR>
#include <vector>

#include "tomp/linalg/hfti.hpp"
#include "tomp/linalg/lsi.hpp"
#include "tomp/linalg/lsq_status.hpp"

namespace tomp::linalg {

/// LSEI solver with a reusable workspace: repeated solves of the same sizes do not allocate
/// (apart from Eigen's internal QR temporaries).
class LseiSolver {
 public:
  /// Passed to the inner NNLS solver (<= 0: its default).
  void set_max_iterations(int max_iterations) noexcept {
    max_iterations_ = max_iterations;
    lsi_.set_max_iterations(max_iterations);
    reduced_lsi_.set_max_iterations(max_iterations);
  }

  /// Relative pivot threshold of the rank-revealing QR of C' (default 1e-10): a row whose
  /// pivot is below tolerance * (largest pivot) counts as dependent on the others.
  void set_rank_tolerance(double tolerance) noexcept { rank_tolerance_ = tolerance; }

  /// Whether solve() may eliminate equality rows by triangular pivots (default true; see
  /// pivot_rows()). False always runs the orthogonal elimination: the same solution by the
  /// O(mc n^2) path, for comparisons (bench/lsei_structure) and tests.
  void set_pivot_elimination(bool enabled) noexcept { pivot_elimination_ = enabled; }

  /// Solves min ||E x - f|| s.t. C x = d, G x >= h. E is me x n (me >= n when there are
  /// inequality rows), C is mc x n, G is mg x n. x is resized to n; multipliers to mc + mg
  /// (equalities first, then the inequality multipliers >= 0), satisfying the stationarity
  /// condition E'(E x - f) = C' lambda_C + G' lambda_G. When the equality rows have full rank
  /// mc = n, x solves C x = d and the inequality rows are not considered (as in Kraft's code).
  /// Returns kOk, kTooManyEqualities (mc > n), kSingularC (dependent equality rows that are
  /// inconsistent), kSingularE, kIncompatible, kIterationLimit, kRankDeficient (no inequality
  /// rows and the reduced E has pseudo-rank < n - rank(C) at tau = sqrt(eps)) or kNotFinite.
  LsqStatus solve(const Eigen::Ref<const Eigen::MatrixXd>& e,
                  const Eigen::Ref<const Eigen::VectorXd>& f,
                  const Eigen::Ref<const Eigen::MatrixXd>& c,
                  const Eigen::Ref<const Eigen::VectorXd>& d,
                  const Eigen::Ref<const Eigen::MatrixXd>& g,
                  const Eigen::Ref<const Eigen::VectorXd>& h,
                  Eigen::VectorXd& x,
                  Eigen::VectorXd& multipliers);

  /// The same as solve(), for the E, f, C and d of the previous call (solve() or this),
  /// unchanged — the caller guarantees it — and any G, h: the elimination of the equality
  /// rows by pivots (pivot_rows()) and the factorization of the reduced E are reused, only
  /// G is reduced again. The results are those of solve(), bit for bit. For
  /// ScreenedLseiSolver's rounds, which differ only in G's rows.
  LsqStatus solve_with_same_equalities(const Eigen::Ref<const Eigen::MatrixXd>& e,
                                       const Eigen::Ref<const Eigen::VectorXd>& f,
                                       const Eigen::Ref<const Eigen::MatrixXd>& c,
                                       const Eigen::Ref<const Eigen::VectorXd>& d,
                                       const Eigen::Ref<const Eigen::MatrixXd>& g,
                                       const Eigen::Ref<const Eigen::VectorXd>& h,
                                       Eigen::VectorXd& x,
                                       Eigen::VectorXd& multipliers);

  /// The numerical rank of C found by the last solve.
  int equality_rank() const noexcept { return equality_rank_; }

  /// Equality rows the last solve eliminated by triangular pivots (0: all by the orthogonal
  /// elimination). See lsei.cpp: from 16 equality rows, when at least half of them have a
  /// pivot (multiple shooting's continuity rows), and when the reduction stays accurate.
  int pivot_rows() const noexcept { return pivot_rows_; }

 private:
  // Eliminates the equality rows that have triangular pivots (see lsei.cpp) by variable
  // reduction and solves the reduced problem. False, with x and the multipliers zero, when
  // too few rows have pivots, the reduction grows too large, the reduced problem fails or
  // its result is not accurate: then the orthogonal elimination runs.
  bool solve_by_pivots(const Eigen::Ref<const Eigen::MatrixXd>& e,
                       const Eigen::Ref<const Eigen::VectorXd>& f,
                       const Eigen::Ref<const Eigen::MatrixXd>& c,
                       const Eigen::Ref<const Eigen::VectorXd>& d,
                       const Eigen::Ref<const Eigen::MatrixXd>& g,
                       const Eigen::Ref<const Eigen::VectorXd>& h,
                       Eigen::VectorXd& x,
                       Eigen::VectorXd& multipliers,
                       LsqStatus& status);

  // The pivot path's reduction of E, f, C, d (solve_with_same_equalities() reuses it):
  // pivot rows and columns, the other rows, the free columns, x_P = w0 - W x_F, the reduced
  // E, f, C_O, d_O and, without other rows, the QR factorization of the reduced E.
  using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  std::vector<Eigen::Index> pivot_row_list_, pivot_cols_, other_rows_, free_cols_;
  RowMajorMatrix pivot_w_;
  Eigen::MatrixXd e_p_, e_red_, c_op_, c_red_;
  Eigen::VectorXd pivot_w0_, f_red_, d_red_, f_hat_;
  Eigen::HouseholderQR<Eigen::MatrixXd> reduced_qr_;
  LsiSolver reduced_lsi_;
  double reduced_tail_ = 0.0;
  bool reduction_valid_ = false, reduced_qr_valid_ = false, reuse_ = false;

  LsiSolver lsi_;
  HftiSolver hfti_;
  Eigen::HouseholderQR<Eigen::MatrixXd> qr_;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> pivoted_qr_;
  Eigen::MatrixXd ct_, et_, gt_, e2_, g2_, w_;
  Eigen::VectorXd y_, f_tilde_, h_tilde_, y2_, lambda_g_, rhs_, permuted_d_, mu_, fw_, u_;
  Eigen::VectorXi perm_;
  int equality_rank_ = 0;
  int pivot_rows_ = 0;
  int max_iterations_ = 0;
  double rank_tolerance_ = 1e-10;
  bool pivot_elimination_ = true;
};

}  // namespace tomp::linalg
