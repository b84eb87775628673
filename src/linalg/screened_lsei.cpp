// SPDX-License-Identifier: Apache-2.0
// LSEI on a growing working set of inequality rows (see the header for why it is exact).
#include "tomp/linalg/screened_lsei.hpp"

namespace tomp::linalg {

LsqStatus ScreenedLseiSolver::solve(const Eigen::Ref<const Eigen::MatrixXd>& e,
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
  const auto rows = static_cast<std::size_t>(mg);
  // The rounds differ only in G's rows: after the first, LSEI reuses its elimination of the
  // equality rows (LseiSolver::solve_with_same_equalities, bit for bit the same results).
  bool first = true;
  auto lsei = [&](const auto& g_rows, const auto& h_rows, Eigen::VectorXd& lambda) {
    const LsqStatus status =
        first ? lsei_.solve(e, f, c, d, g_rows, h_rows, x, lambda)
              : lsei_.solve_with_same_equalities(e, f, c, d, g_rows, h_rows, x, lambda);
    first = false;
    return status;
  };
  auto solve_all = [&] {
    rounds_ += 1;
    working_rows_ = mg;
    const LsqStatus status = lsei(g, h, multipliers);
    active_.assign(rows, 0);
    if (status == LsqStatus::kOk) {
      for (std::size_t i = 0; i < rows; ++i)
        active_[i] = multipliers(mc + static_cast<Eigen::Index>(i)) > 0.0;
    }
    return status;
  };
  rounds_ = 0;
  // Without rows there is nothing to screen; without finite data LSEI reports it.
  if (mg == 0 || !h.allFinite() || !g.allFinite()) return solve_all();
  if (active_.size() != rows) active_.assign(rows, 0);
  working_.assign(rows, 0);
  std::size_t nearest = 0;  // the row closest to active at x = 0
  for (std::size_t i = 0; i < rows; ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    working_[i] = active_[i] || h(r) >= 0.0;
    if (h(r) > h(static_cast<Eigen::Index>(nearest))) nearest = i;
  }
  // Never an empty set: without inequality rows LSEI takes its rank-revealing least-squares
  // path (HFTI), several times the cost of LSI with one row on SLSQP's triangular E.
  working_[nearest] = 1;
  for (int round = 0; round < kMaxRounds; ++round) {
    rows_.clear();
    for (std::size_t i = 0; i < rows; ++i)
      if (working_[i]) rows_.push_back(static_cast<Eigen::Index>(i));
    const auto k = static_cast<Eigen::Index>(rows_.size());
    // A working set of every row is the plain solve.
    if (k == mg) return solve_all();
    g_work_ = g(rows_, Eigen::indexing::all);  // gathered column by column (column-major)
    h_work_ = h(rows_);
    ++rounds_;
    const LsqStatus status = lsei(g_work_, h_work_, lambda_work_);
    // A failure may be the subset's own (say the least-squares path without inequality
    // rows): the full problem decides the status.
    if (status != LsqStatus::kOk) return solve_all();
    // With C of rank n, LSEI takes x from C x = d and ignores G: so does the full solve.
    const bool determined = lsei_.equality_rank() >= n;
    residual_.noalias() = g * x;
    residual_ -= h;
    bool violated = false;
    for (std::size_t i = 0; i < rows && !determined; ++i) {
      if (!working_[i] && residual_(static_cast<Eigen::Index>(i)) < 0.0) {
        working_[i] = 1;
        violated = true;
      }
    }
    if (violated) continue;
    working_rows_ = k;
    multipliers.setZero(mc + mg);
    multipliers.head(mc) = lambda_work_.head(mc);
    active_.assign(rows, 0);
    for (Eigen::Index r = 0; r < k; ++r) {
      const auto row = rows_[static_cast<std::size_t>(r)];
      multipliers(mc + row) = lambda_work_(mc + r);
      active_[static_cast<std::size_t>(row)] = lambda_work_(mc + r) > 0.0;
    }
    return LsqStatus::kOk;
  }
  return solve_all();
}

}  // namespace tomp::linalg
