// SPDX-License-Identifier: Apache-2.0
// A nonlinear program given as callables, for tomp::nlp::minimize and the NLP solvers
// (tomp/nlp/solver.hpp), the optional sparse structure of its Jacobian and the optional exact
// Hessian of its Lagrangian (for IPOPT; SLSQP builds its own quasi-Newton matrix).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace tomp::nlp {

/// minimize f(x) s.t. c_j(x) = 0 (j < num_equalities), c_j(x) >= 0 (the rest), lower <= x <= upper.
struct NlpProblem {
  int num_variables = 0;     ///< n >= 1
  int num_equalities = 0;    ///< m_eq, 0 <= m_eq <= n
  int num_inequalities = 0;  ///< m_in >= 0
  /// Lower bounds (n entries, -inf = none). Empty means no lower bounds.
  Eigen::VectorXd lower;
  /// Upper bounds (n entries, +inf = none). Empty means no upper bounds.
  Eigen::VectorXd upper;
  /// Evaluates f and c (m = m_eq + m_in entries, equalities first; c arrives sized m).
  /// Returns false (or sets NaN) when the point cannot be evaluated.
  std::function<bool(const Eigen::VectorXd& x, double& f, Eigen::VectorXd& c)> functions;
  /// Optional: the gradient g (n) of f and the Jacobian (m x n) of c, both arrive sized.
  /// When empty, minimize() uses finite differences of `functions`.
  std::function<bool(const Eigen::VectorXd& x, Eigen::VectorXd& g, Eigen::MatrixXd& jacobian)>
      gradients;
};

/// Optional: the Hessian of the Lagrangian sigma f(x) + sum_j w_j c_j(x) for a backend that
/// uses second derivatives (IPOPT with IpoptOptions::hessian = kExact; SLSQP ignores it).
/// Entry k is (rows[k], cols[k]) of the lower triangle (rows[k] >= cols[k]); each position
/// appears at most once, and every nonzero of the lower triangle must be among them.
struct LagrangianHessian {
  std::vector<int> rows;  ///< row indices in [0, n), rows[k] >= cols[k]
  std::vector<int> cols;  ///< column indices in [0, n), as many as rows
  /// The values at the entries (values arrives sized nnz, in entry order) at x for the
  /// objective factor sigma and the constraint weights w (m entries, equalities first).
  /// Returns false when x cannot be evaluated.
  std::function<bool(const Eigen::VectorXd& x,
                     double sigma,
                     const Eigen::VectorXd& weights,
                     Eigen::VectorXd& values)>
      values;

  /// True when no Hessian is given (the backend approximates it).
  bool empty() const noexcept { return !values; }
};

/// Optional, beside an NlpProblem: where its Jacobian (m x n) can be nonzero, for a sparse
/// backend (IPOPT factorizes only these entries; SLSQP is dense anyway). Entry k is
/// (rows[k], cols[k]); each position appears at most once. Entries outside the pattern must
/// be zero: a sparse backend never reads them. Empty rows and cols mean dense. (A separate
/// type, not fields of NlpProblem, so that NlpProblem's positional initializers stay valid.)
struct JacobianStructure {
  std::vector<int> rows;  ///< row indices in [0, m)
  std::vector<int> cols;  ///< column indices in [0, n), as many as rows
  /// Optional: g (n) and the Jacobian's values at the entries (values arrives sized nnz, in
  /// entry order), so that a large sparse Jacobian is never formed densely. Preferred over
  /// NlpProblem::gradients by the sparse backend; SLSQP scatters it into its dense Jacobian
  /// when NlpProblem::gradients is empty. Returns false when x cannot be evaluated.
  std::function<bool(const Eigen::VectorXd& x, Eigen::VectorXd& g, Eigen::VectorXd& values)>
      gradients;
  /// Optional: the exact Hessian of the Lagrangian (empty: none). Here rather than in
  /// NlpProblem for the same reason as the Jacobian's entries; it may accompany a dense
  /// Jacobian (no rows and cols).
  LagrangianHessian hessian{};

  /// True when no Jacobian entries are given (dense).
  bool dense() const noexcept { return rows.empty() && cols.empty(); }
};

}  // namespace tomp::nlp
