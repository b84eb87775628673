// SPDX-License-Identifier: Apache-2.0
// LSEI (Lawson and Hanson 1974, ch. 23.6; Kraft 1988): eliminate C x = d with C' = Q R
// (blocked Householder QR, falling back to a column-pivoted QR when C' looks rank deficient),
// then solve the reduced LSI / HFTI problem in the null-space coordinates.
#include "tomp/linalg/lsei.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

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

// Equality rows with triangular pivots: rows r_1, r_2, ... (in row order) and columns p_1,
// p_2, ... where column p_k is zero in every row before r_k and |C(r_k, p_k)| is at least
// kPivotShare of row r_k's largest entry, so that C restricted to these rows and columns is
// lower triangular and well pivoted. Multiple shooting's continuity rows have them (the
// node state s_{k+1,i} enters first in its own defect row, with coefficient 1 before the
// scalings). Greedy in row order: each row takes the largest of the columns that start in it.
constexpr double kPivotShare = 0.1;
// Elimination by pivots pays off only with many equality rows (the orthogonal path is
// O(mc n^2), the reduction O(mc n (n - mc))); below this the orthogonal path always runs.
constexpr Eigen::Index kMinPivotRows = 16;
// Largest |entry| of C_RP^-1 C_RF accepted: beyond it the reduction (which is not
// orthogonal) would cost more accuracy than the orthogonal path.
constexpr double kMaxGrowth = 1e8;
// Relative residual of the stationarity condition accepted from the reduction (the
// orthogonal path reaches ~1e-14).
constexpr double kStationarityTolerance = 1e-10;

void find_pivots(const Eigen::Ref<const Eigen::MatrixXd>& c,
                 std::vector<Eigen::Index>& rows,
                 std::vector<Eigen::Index>& cols) {
  const Eigen::Index mc = c.rows(), n = c.cols();
  rows.clear();
  cols.clear();
  std::vector<Eigen::Index> first_row(static_cast<std::size_t>(n), mc);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < mc; ++i) {
      if (c(i, j) != 0.0) {
        first_row[static_cast<std::size_t>(j)] = i;
        break;
      }
    }
  }
  Eigen::VectorXd row_max = c.cwiseAbs().rowwise().maxCoeff();
  std::vector<Eigen::Index> best(static_cast<std::size_t>(mc), -1);
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::Index r = first_row[static_cast<std::size_t>(j)];
    if (r == mc) continue;
    auto& b = best[static_cast<std::size_t>(r)];
    if (b < 0 || std::abs(c(r, j)) > std::abs(c(r, b))) b = j;
  }
  for (Eigen::Index r = 0; r < mc; ++r) {
    const Eigen::Index j = best[static_cast<std::size_t>(r)];
    if (j >= 0 && std::abs(c(r, j)) >= kPivotShare * row_max(r)) {
      rows.push_back(r);
      cols.push_back(j);
    }
  }
}

// Inequality rows that depend on the equality rows: row i of G, reduced to the null space of
// C (G x >= h becomes g_reduced y >= h_reduced there), falls below `tolerance` of its own norm.
// Such a row reads 0 >= h_reduced(i): the equalities imply it (up to their accuracy, the test
// of dependent equality rows) or contradict it (false). An implied row is cleared: kept, its
// rounding residue of relative size ~1e-16 would be a row whose LDP multiplier is huge (1e14:
// a state bound or path constraint sampled where a final condition fixes the same state)
// and whose step is garbage. particular_norm: the size of the equalities' particular solution.
bool clear_dependent_rows(const Eigen::Ref<const Eigen::MatrixXd>& g,
                          const Eigen::Ref<const Eigen::VectorXd>& h,
                          double particular_norm,
                          double tolerance,
                          Eigen::Ref<Eigen::MatrixXd> g_reduced,
                          Eigen::Ref<Eigen::VectorXd> h_reduced) {
  for (Eigen::Index i = 0; i < g.rows(); ++i) {
    const double norm = g.row(i).norm();
    if (!(norm > 0.0) || g_reduced.row(i).norm() > tolerance * norm) continue;
    const double scale = std::abs(h(i)) + norm * particular_norm;
    if (h_reduced(i) > std::max(1e-8, 10.0 * tolerance) * scale + 1e-14) return false;
    g_reduced.row(i).setZero();
    h_reduced(i) = std::min(h_reduced(i), 0.0);
  }
  return true;
}

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Below this share of nonzeros a product M_P W runs over the nonzeros of M_P (rows of W
// added to rows of the result) instead of as a dense GEMM, which is several times faster per
// operation but multiplies every zero.
constexpr double kSparseShare = 0.125;

// W = C_RP^-1 C_RF and w0 = C_RP^-1 d_R by forward substitution over the nonzeros of the
// lower-triangular C_RP: row i of W is (C_RF row i - sum over j < i of C_RP(i, j) W row j) /
// C_RP(i, i). The continuity rows of multiple shooting couple a node only to the node
// before it, so C_RP is banded and this costs O(k * band * (n - k)) where a dense
// triangular solve costs O(k^2 (n - k)). (The same operations as the dense solve, without
// the exact zeros; only the order of the sums differs.)
void solve_lower_sparse(const Eigen::Ref<const Eigen::MatrixXd>& c,
                        const Eigen::Ref<const Eigen::VectorXd>& d,
                        const std::vector<Eigen::Index>& rows,
                        const std::vector<Eigen::Index>& cols,
                        const std::vector<Eigen::Index>& free,
                        RowMajorMatrix& w,
                        Eigen::VectorXd& w0) {
  const auto k = static_cast<Eigen::Index>(rows.size());
  const auto num_free = static_cast<Eigen::Index>(free.size());
  w.resize(k, num_free);
  w0.resize(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    const Eigen::Index r = rows[static_cast<std::size_t>(i)];
    for (Eigen::Index j = 0; j < num_free; ++j) w(i, j) = c(r, free[static_cast<std::size_t>(j)]);
    double rhs = d(r);
    for (Eigen::Index j = 0; j < i; ++j) {
      const double entry = c(r, cols[static_cast<std::size_t>(j)]);
      if (entry == 0.0) continue;
      w.row(i) -= entry * w.row(j);
      rhs -= entry * w0(j);
    }
    const double pivot = c(r, cols[static_cast<std::size_t>(i)]);
    w.row(i) /= pivot;
    w0(i) = rhs / pivot;
  }
}

// out -= M(selected rows, cols) W for the rows of M listed in `m_rows` (all rows when
// null): over the nonzeros of M_P when they are few (bound rows have one nonzero, and
// mostly not in a pivot column), else a dense product.
void subtract_product(const Eigen::Ref<const Eigen::MatrixXd>& m,
                      const std::vector<Eigen::Index>* m_rows,
                      const std::vector<Eigen::Index>& cols,
                      const RowMajorMatrix& w,
                      Eigen::MatrixXd& out) {
  const Eigen::Index num_rows =
      m_rows == nullptr ? m.rows() : static_cast<Eigen::Index>(m_rows->size());
  const auto k = static_cast<Eigen::Index>(cols.size());
  if (num_rows == 0 || k == 0 || w.cols() == 0) return;
  auto row_of = [&](Eigen::Index i) {
    return m_rows == nullptr ? i : (*m_rows)[static_cast<std::size_t>(i)];
  };
  Eigen::Index nonzeros = 0;
  for (Eigen::Index j = 0; j < k; ++j) {
    const Eigen::Index col = cols[static_cast<std::size_t>(j)];
    for (Eigen::Index i = 0; i < num_rows; ++i) nonzeros += m(row_of(i), col) != 0.0;
  }
  if (static_cast<double>(nonzeros) >= kSparseShare * static_cast<double>(num_rows * k)) {
    Eigen::MatrixXd m_p(num_rows, k);
    for (Eigen::Index j = 0; j < k; ++j) {
      const Eigen::Index col = cols[static_cast<std::size_t>(j)];
      for (Eigen::Index i = 0; i < num_rows; ++i) m_p(i, j) = m(row_of(i), col);
    }
    out.noalias() -= m_p * w;
    return;
  }
  RowMajorMatrix product = RowMajorMatrix::Zero(num_rows, w.cols());
  for (Eigen::Index j = 0; j < k; ++j) {
    const Eigen::Index col = cols[static_cast<std::size_t>(j)];
    for (Eigen::Index i = 0; i < num_rows; ++i) {
      const double entry = m(row_of(i), col);
      if (entry != 0.0) product.row(i) += entry * w.row(j);
    }
  }
  out -= product;
}

// out -= M W where W's columns have leading zero rows: in multiple shooting a control value
// reaches only the node states after it, so W = C_RP^-1 C_RF is a staircase (about half of
// it exact zeros). With W's columns sorted by their first nonzero row, the rows of W are
// taken in blocks of kStaircaseRows, each multiplied only into the columns that have started
// by the block's end (the others are zero there); M's columns are packed once, as by the
// dense product.
constexpr Eigen::Index kStaircaseRows = 64;

void subtract_staircase_product(const Eigen::MatrixXd& m,
                                const RowMajorMatrix& w,
                                Eigen::MatrixXd& out) {
  const Eigen::Index k = w.rows(), num_cols = w.cols();
  std::vector<Eigen::Index> first(static_cast<std::size_t>(num_cols), k);
  for (Eigen::Index i = k - 1; i >= 0; --i) {
    for (Eigen::Index j = 0; j < num_cols; ++j)
      if (w(i, j) != 0.0) first[static_cast<std::size_t>(j)] = i;
  }
  std::vector<Eigen::Index> order(static_cast<std::size_t>(num_cols));
  for (Eigen::Index j = 0; j < num_cols; ++j) order[static_cast<std::size_t>(j)] = j;
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    return first[static_cast<std::size_t>(a)] < first[static_cast<std::size_t>(b)];
  });
  const RowMajorMatrix sorted = w(Eigen::indexing::all, order);
  Eigen::MatrixXd product = Eigen::MatrixXd::Zero(m.rows(), num_cols);
  Eigen::Index started = 0;  // sorted columns whose first nonzero row is above the block's end
  for (Eigen::Index top = 0; top < k; top += kStaircaseRows) {
    const Eigen::Index rows = std::min(kStaircaseRows, k - top);
    while (started < num_cols &&
           first[static_cast<std::size_t>(order[static_cast<std::size_t>(started)])] < top + rows)
      ++started;
    if (started == 0) continue;
    product.leftCols(started).noalias() +=
        m.middleCols(top, rows) * sorted.block(top, 0, rows, started);
  }
  for (Eigen::Index c = 0; c < num_cols; ++c)
    out.col(order[static_cast<std::size_t>(c)]) -= product.col(c);
}

}  // namespace

bool LseiSolver::solve_by_pivots(const Eigen::Ref<const Eigen::MatrixXd>& e,
                                 const Eigen::Ref<const Eigen::VectorXd>& f,
                                 const Eigen::Ref<const Eigen::MatrixXd>& c,
                                 const Eigen::Ref<const Eigen::VectorXd>& d,
                                 const Eigen::Ref<const Eigen::MatrixXd>& g,
                                 const Eigen::Ref<const Eigen::VectorXd>& h,
                                 Eigen::VectorXd& x,
                                 Eigen::VectorXd& multipliers,
                                 LsqStatus& status) {
  const Eigen::Index n = e.cols(), mc = c.rows(), mg = g.rows();
  if (!pivot_elimination_ || mc < kMinPivotRows) return false;
  const bool reuse = reuse_ && reduction_valid_ && e_red_.rows() == n &&
                     c_red_.rows() + static_cast<Eigen::Index>(pivot_row_list_.size()) == mc;
  if (!reuse) {
    reduction_valid_ = false;
    reduced_qr_valid_ = false;
    find_pivots(c, pivot_row_list_, pivot_cols_);
    const auto num_pivots = static_cast<Eigen::Index>(pivot_row_list_.size());
    if (2 * num_pivots < mc || num_pivots >= n) return false;
    // The other rows and the free columns.
    std::vector<char> is_pivot_row(static_cast<std::size_t>(mc), 0);
    std::vector<char> is_pivot_col(static_cast<std::size_t>(n), 0);
    for (const Eigen::Index r : pivot_row_list_) is_pivot_row[static_cast<std::size_t>(r)] = 1;
    for (const Eigen::Index j : pivot_cols_) is_pivot_col[static_cast<std::size_t>(j)] = 1;
    other_rows_.clear();
    free_cols_.clear();
    for (Eigen::Index r = 0; r < mc; ++r)
      if (!is_pivot_row[static_cast<std::size_t>(r)]) other_rows_.push_back(r);
    for (Eigen::Index j = 0; j < n; ++j)
      if (!is_pivot_col[static_cast<std::size_t>(j)]) free_cols_.push_back(j);
    // x_P = w0 - W x_F with W = C_RP^-1 C_RF, w0 = C_RP^-1 d_R (C_RP lower triangular).
    solve_lower_sparse(c, d, pivot_row_list_, pivot_cols_, free_cols_, pivot_w_, pivot_w0_);
    if (!pivot_w_.allFinite() || !pivot_w0_.allFinite() ||
        (pivot_w_.size() > 0 && pivot_w_.cwiseAbs().maxCoeff() > kMaxGrowth))
      return false;
    // The reduced problem in x_F: M_F - M_P W and rhs - M_P w0 for M = E, C_O (G below).
    e_p_ = e(Eigen::indexing::all, pivot_cols_);
    e_red_ = e(Eigen::indexing::all, free_cols_);
    subtract_staircase_product(e_p_, pivot_w_, e_red_);
    f_red_ = f;
    f_red_.noalias() -= e_p_ * pivot_w0_;
    c_op_ = c(other_rows_, pivot_cols_);
    c_red_ = c(other_rows_, free_cols_);
    subtract_product(c, &other_rows_, pivot_cols_, pivot_w_, c_red_);
    d_red_ = d(other_rows_);
    d_red_.noalias() -= c_op_ * pivot_w0_;
    reduction_valid_ = true;
  }
  const std::vector<Eigen::Index>& rows = pivot_row_list_;
  const std::vector<Eigen::Index>& cols = pivot_cols_;
  const std::vector<Eigen::Index>& other = other_rows_;
  const std::vector<Eigen::Index>& free = free_cols_;
  const RowMajorMatrix& w = pivot_w_;
  const Eigen::VectorXd& w0 = pivot_w0_;
  const Eigen::MatrixXd& e_p = e_p_;
  const Eigen::MatrixXd& c_op = c_op_;
  const auto k = static_cast<Eigen::Index>(rows.size());
  const Eigen::MatrixXd g_p = g(Eigen::indexing::all, cols);
  Eigen::MatrixXd g_red = g(Eigen::indexing::all, free);
  subtract_product(g, nullptr, cols, w, g_red);
  Eigen::VectorXd h_red = h;
  h_red.noalias() -= g_p * w0;
  // Rows implied by the pivot rows alone; a contradiction is the orthogonal path's to report.
  if (!clear_dependent_rows(g, h, w0.norm(), rank_tolerance_, g_red, h_red)) return false;
  Eigen::VectorXd x_free, reduced_multipliers;
  int reduced_rank = 0;
  if (other.empty() && mg > 0 && e_red_.allFinite() && f_red_.allFinite()) {
    // No equality rows left: the reduced problem is an LSI problem, min ||E_red x_F -
    // f_red|| s.t. G_red x_F >= h_red, whose QR factorization of E_red serves every G.
    // (What LSEI without equality rows does: LsiSolver::solve, factorization and
    // solve_triangular.)
    if (!reduced_qr_valid_) {
      reduced_qr_.compute(e_red_);
      f_hat_ = f_red_;
      f_hat_.applyOnTheLeft(reduced_qr_.householderQ().adjoint());
      const Eigen::Index num_free = e_red_.cols();
      reduced_tail_ = e_red_.rows() > num_free ? f_hat_.tail(e_red_.rows() - num_free).norm() : 0.0;
      reduced_qr_valid_ = true;
    }
    const Eigen::Index num_free = e_red_.cols();
    reduced_lsi_.set_max_iterations(max_iterations_);
    status = reduced_lsi_.solve_triangular(reduced_qr_.matrixQR().topLeftCorner(num_free, num_free),
                                           f_hat_.head(num_free),
                                           reduced_tail_,
                                           g_red,
                                           h_red,
                                           x_free,
                                           reduced_multipliers);
  } else {
    LseiSolver reduced;
    reduced.set_max_iterations(max_iterations_);
    reduced.set_rank_tolerance(rank_tolerance_);
    status =
        reduced.solve(e_red_, f_red_, c_red_, d_red_, g_red, h_red, x_free, reduced_multipliers);
    reduced_rank = reduced.equality_rank();
  }
  // A failure is reported as the orthogonal path finds it (the statuses stay LSEI's).
  if (status != LsqStatus::kOk) return false;
  equality_rank_ = static_cast<int>(k) + reduced_rank;
  pivot_rows_ = static_cast<int>(k);
  Eigen::VectorXd x_pivot = w0;
  x_pivot.noalias() -= w * x_free;
  x(free) = x_free;
  x(cols) = x_pivot;
  // Multipliers: the reduced problem's for the other rows and G; the pivot rows' from the
  // stationarity on the pivot columns, C_RP' l_R = E_P'(E x - f) - C_OP' l_O - G_P' l_G.
  const auto num_other = static_cast<Eigen::Index>(other.size());
  const Eigen::VectorXd lambda_other = reduced_multipliers.head(num_other);
  const Eigen::VectorXd lambda_g = reduced_multipliers.tail(mg);
  const Eigen::VectorXd residual = e * x - f;
  Eigen::VectorXd lambda_pivot = e_p.transpose() * residual;
  lambda_pivot.noalias() -= c_op.transpose() * lambda_other;
  lambda_pivot.noalias() -= g_p.transpose() * lambda_g;
  // C_RP' is upper triangular: back substitution over its nonzeros.
  for (Eigen::Index i = k - 1; i >= 0; --i) {
    const Eigen::Index col = cols[static_cast<std::size_t>(i)];
    double sum = lambda_pivot(i);
    for (Eigen::Index j = i + 1; j < k; ++j) {
      const double entry = c(rows[static_cast<std::size_t>(j)], col);
      if (entry != 0.0) sum -= entry * lambda_pivot(j);
    }
    lambda_pivot(i) = sum / c(rows[static_cast<std::size_t>(i)], col);
  }
  multipliers(rows) = lambda_pivot;
  for (Eigen::Index i = 0; i < num_other; ++i)
    multipliers(other[static_cast<std::size_t>(i)]) = lambda_other(i);
  multipliers.tail(mg) = lambda_g;
  // The reduction is not orthogonal: along an unstable chain C_RP is ill-conditioned and the
  // multipliers (through C_RP^-T) lose accuracy before x does. Stationarity of the whole
  // problem, E'(E x - f) = C' l_C + G' l_G, decides; where it fails the orthogonal path runs.
  const Eigen::VectorXd gradient = e.transpose() * residual;
  const Eigen::VectorXd from_equalities = c.transpose() * multipliers.head(mc);
  const Eigen::VectorXd from_inequalities = g.transpose() * lambda_g;
  const double size = std::max({gradient.lpNorm<Eigen::Infinity>(),
                                from_equalities.lpNorm<Eigen::Infinity>(),
                                mg > 0 ? from_inequalities.lpNorm<Eigen::Infinity>() : 0.0,
                                std::numeric_limits<double>::min()});
  const double stationarity =
      (gradient - from_equalities - from_inequalities).lpNorm<Eigen::Infinity>();
  if (!(stationarity <= kStationarityTolerance * size)) {
    x.setZero();
    multipliers.setZero();
    equality_rank_ = 0;
    pivot_rows_ = 0;
    return false;
  }
  status = LsqStatus::kOk;
  return true;
}

LsqStatus LseiSolver::solve_with_same_equalities(const Eigen::Ref<const Eigen::MatrixXd>& e,
                                                 const Eigen::Ref<const Eigen::VectorXd>& f,
                                                 const Eigen::Ref<const Eigen::MatrixXd>& c,
                                                 const Eigen::Ref<const Eigen::VectorXd>& d,
                                                 const Eigen::Ref<const Eigen::MatrixXd>& g,
                                                 const Eigen::Ref<const Eigen::VectorXd>& h,
                                                 Eigen::VectorXd& x,
                                                 Eigen::VectorXd& multipliers) {
  reuse_ = true;
  const LsqStatus status = solve(e, f, c, d, g, h, x, multipliers);
  reuse_ = false;
  return status;
}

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
  pivot_rows_ = 0;
  if (!reuse_) reduction_valid_ = false;  // E, f, C or d may have changed
  if (mc > n) return LsqStatus::kTooManyEqualities;
  if (!e.allFinite() || !f.allFinite() || !c.allFinite() || !d.allFinite() || !g.allFinite() ||
      !h.allFinite())
    return LsqStatus::kNotFinite;
  if (LsqStatus status = LsqStatus::kOk; solve_by_pivots(e, f, c, d, g, h, x, multipliers, status))
    return status;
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
      if (!clear_dependent_rows(g, h, y1_norm, rank_tolerance_, g2_, h_tilde_))
        return LsqStatus::kIncompatible;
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
