// SPDX-License-Identifier: Apache-2.0
// LSEI (Lawson and Hanson 1974, ch. 23.6; Kraft 1988): eliminate C x = d with C' = Q R
// (blocked Householder QR, falling back to a column-pivoted QR when C' looks rank deficient),
// then solve the reduced LSI / HFTI problem in the null-space coordinates.
#include "tomp/linalg/lsei.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "triangular_elimination.hpp"

namespace tomp::linalg {

namespace {

constexpr double kPivotTolerance = 2.22e-16;  // Kraft's absolute pivot threshold

// True when E is square and upper triangular (SLSQP's E = D^1/2 L' always is).
bool is_upper_triangular(const Eigen::Ref<const Eigen::MatrixXd>& e) {
  if (e.rows() != e.cols()) return false;
  for (Eigen::Index j = 0; j < e.cols(); ++j) {
    for (Eigen::Index i = j + 1; i < e.rows(); ++i) {
      if (e(i, j) != 0.0) return false;
    }
  }
  return true;
}

}  // namespace

LsqStatus LseiSolver::solve(const Eigen::Ref<const Eigen::MatrixXd>& e,
                            const Eigen::Ref<const Eigen::VectorXd>& f,
                            const Eigen::Ref<const Eigen::MatrixXd>& c,
                            const Eigen::Ref<const Eigen::VectorXd>& d,
                            const Eigen::Ref<const Eigen::MatrixXd>& g,
                            const Eigen::Ref<const Eigen::VectorXd>& h,
                            Eigen::VectorXd& x,
                            Eigen::VectorXd& multipliers) {
  const Eigen::Index n = e.cols();
  const Eigen::Index mc = c.rows();
  const Eigen::Index mg = g.rows();
  x.setZero(n);
  multipliers.setZero(mc + mg);
  equality_rank_ = 0;
  if (mc > n) return LsqStatus::kTooManyEqualities;
  if (!e.allFinite() || !f.allFinite() || !c.allFinite() || !d.allFinite() || !g.allFinite() ||
      !h.allFinite())
    return LsqStatus::kNotFinite;
  const bool triangular_e = is_upper_triangular(e);

  if (mc == 0) {
    if (mg == 0) {
      const int rank = hfti_.solve(e, f, std::sqrt(std::numeric_limits<double>::epsilon()), x);
      return rank < n ? LsqStatus::kRankDeficient : LsqStatus::kOk;
    }
    lambda_g_.resize(mg);
    const LsqStatus status = triangular_e ? lsi_.solve_triangular(e, f, 0.0, g, h, x, lambda_g_)
                                          : lsi_.solve(e, f, g, h, x, lambda_g_);
    if (status == LsqStatus::kOk) multipliers.tail(mg) = lambda_g_;
    return status;
  }

  // C' = Q R; fast path without pivoting.
  ct_ = c.transpose();
  qr_.compute(ct_);
  bool pivoted = false;
  Eigen::Index rank = mc;
  {
    const auto& r = qr_.matrixQR();
    double rmax = 0.0;
    for (Eigen::Index i = 0; i < mc; ++i) rmax = std::max(rmax, std::abs(r(i, i)));
    for (Eigen::Index i = 0; i < mc; ++i) {
      if (!(std::abs(r(i, i)) > std::max(kPivotTolerance, rank_tolerance_ * rmax))) {
        pivoted = true;
      }
    }
  }
  perm_.resize(mc);
  if (pivoted) {
    pivoted_qr_.compute(ct_);
    const auto& r = pivoted_qr_.matrixQR();
    const double r00 = std::abs(r(0, 0));
    rank = 0;
    for (Eigen::Index i = 0; i < mc; ++i) {
      if (std::abs(r(i, i)) > std::max(kPivotTolerance, rank_tolerance_ * r00)) ++rank;
    }
    perm_ = pivoted_qr_.colsPermutation().indices();
  } else {
    for (Eigen::Index i = 0; i < mc; ++i) perm_(i) = static_cast<int>(i);
  }
  equality_rank_ = static_cast<int>(rank);
  const Eigen::MatrixXd& r = pivoted ? pivoted_qr_.matrixQR() : qr_.matrixQR();

  // y1 from R11' y1 = (P' d)(0..rank).
  permuted_d_.resize(mc);
  for (Eigen::Index i = 0; i < mc; ++i) permuted_d_(i) = d(perm_(i));
  y_.setZero(n);
  if (rank > 0) {
    y_.head(rank) = r.topLeftCorner(rank, rank)
                        .triangularView<Eigen::Upper>()
                        .transpose()
                        .solve(permuted_d_.head(rank));
  }
  // Dependent rows must be consistent with the independent ones.
  const double y1_norm = y_.head(rank).norm();
  for (Eigen::Index i = rank; i < mc; ++i) {
    const double predicted = rank > 0 ? r.col(i).head(rank).dot(y_.head(rank)) : 0.0;
    const double scale =
        std::abs(permuted_d_(i)) + (rank > 0 ? r.col(i).head(rank).norm() * y1_norm : 0.0);
    // As inaccurate as the rows themselves: rank_tolerance_ reflects their accuracy.
    if (!(std::abs(predicted - permuted_d_(i)) <=
          std::max(1e-8, 10.0 * rank_tolerance_) * scale + 1e-14))
      return LsqStatus::kSingularC;
  }

  auto apply_qt = [&](auto& matrix) {
    if (pivoted) {
      matrix.applyOnTheLeft(pivoted_qr_.householderQ().adjoint());
    } else {
      matrix.applyOnTheLeft(qr_.householderQ().adjoint());
    }
  };
  auto apply_q = [&](auto& matrix) {
    if (pivoted) {
      matrix.applyOnTheLeft(pivoted_qr_.householderQ());
    } else {
      matrix.applyOnTheLeft(qr_.householderQ());
    }
  };

  // (G Q)' = Q' G' and E Q (blocked Householder application from the left, or Givens
  // updates of a triangular E when there are few equality rows: docs/slsqp.md, "Cost per
  // iteration").
  const Eigen::Index free = n - rank;
  lambda_g_.setZero(mg);
  if (free > 0) {
    if (mg > 0) {
      gt_ = g.transpose();
      apply_qt(gt_);
      h_tilde_ = h;
      h_tilde_.noalias() -= gt_.topRows(rank).transpose() * y_.head(rank);
      g2_ = gt_.bottomRows(free).transpose();
    }
    if (mg > 0 && triangular_e && 4 * mc <= free) {
      // W = P' E Q S upper triangular, S moving the rank range-space columns last:
      // ||E x - f|| = ||[R2 y2 - (fw1 - W12 y1); W22 y1 - fw2]||.
      const Eigen::VectorXd& tau = pivoted ? pivoted_qr_.hCoeffs() : qr_.hCoeffs();
      w_ = e;
      fw_ = f;
      u_.resize(n);
      for (Eigen::Index k = 0; k < mc; ++k)
        detail::reflect_columns(w_, fw_, k, r.col(k).tail(n - k - 1), tau(k), u_);
      for (Eigen::Index k = 0; k < rank; ++k) detail::rotate_first_column_last(w_, fw_);
      f_tilde_ = fw_.head(free);
      f_tilde_.noalias() -= w_.topRightCorner(free, rank) * y_.head(rank);
      u_ = fw_.tail(rank);
      u_.noalias() -= w_.bottomRightCorner(rank, rank) * y_.head(rank);
      const LsqStatus status = lsi_.solve_triangular(
          w_.topLeftCorner(free, free), f_tilde_, u_.norm(), g2_, h_tilde_, y2_, lambda_g_);
      if (status != LsqStatus::kOk) return status;
    } else {
      et_ = e.transpose();
      apply_qt(et_);
      f_tilde_ = f;
      f_tilde_.noalias() -= et_.topRows(rank).transpose() * y_.head(rank);
      e2_ = et_.bottomRows(free).transpose();
      if (mg == 0) {
        const int hrank =
            hfti_.solve(e2_, f_tilde_, std::sqrt(std::numeric_limits<double>::epsilon()), y2_);
        if (hrank < free) return LsqStatus::kRankDeficient;
      } else {
        const LsqStatus status = lsi_.solve(e2_, f_tilde_, g2_, h_tilde_, y2_, lambda_g_);
        if (status != LsqStatus::kOk) return status;
      }
    }
    y_.tail(free) = y2_;
  }
  x = y_;
  apply_q(x);

  // Equality multipliers from E'(E x - f) - G' lambda_G = C' lambda_C (R11 mu = (Q' rhs)(0..rank)).
  if (triangular_e) {
    u_.noalias() = e.triangularView<Eigen::Upper>() * x;
    u_ -= f;
    rhs_.noalias() = e.triangularView<Eigen::Upper>().transpose() * u_;
  } else {
    rhs_.noalias() = e.transpose() * (e * x - f);
  }
  if (mg > 0) rhs_.noalias() -= g.transpose() * lambda_g_;
  apply_qt(rhs_);
  mu_.setZero(mc);
  if (rank > 0) {
    mu_.head(rank) =
        r.topLeftCorner(rank, rank).triangularView<Eigen::Upper>().solve(rhs_.head(rank));
  }
  for (Eigen::Index i = 0; i < mc; ++i) multipliers(perm_(i)) = mu_(i);
  multipliers.tail(mg) = lambda_g_;
  return LsqStatus::kOk;
}

}  // namespace tomp::linalg
