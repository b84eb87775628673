// SPDX-License-Identifier: Apache-2.0
// The size of the NLP a problem transcribes to, and an estimate of the memory SLSQP's dense
// workspace takes for it. SLSQP stores dense matrices of (m + 2n) x n and n x n entries
// (constraint Jacobians, the bound and inequality rows of the QP and their copies in the
// least-squares solvers, the quasi-Newton factor), so memory grows with the square of the
// number of variables: 5000 knots of one control take about 3 GB and minutes per iteration.
// ocp::solve rejects a problem whose estimate exceeds SolveOptions::max_memory_mb before
// anything of that size is allocated; the loader does the same when it reads a file.
//
//     const tomp::ocp::SizeEstimate size = tomp::ocp::estimate_size(problem, options);
//     std::cout << size.variables << " variables, " << size.megabytes() << " MB\n";
#pragma once

#include <string>

namespace tomp::ocp {

class Problem;
struct SolveOptions;

/// Sizes of an NLP and the estimated dense workspace of one SLSQP solve of it.
struct SizeEstimate {
  int variables = 0;     ///< n: control values, parameters, free initial states
  int equalities = 0;    ///< m_eq: equality constraint rows
  int inequalities = 0;  ///< m_in: inequality constraint rows (variable bounds not included)
  int bounds = 0;        ///< finite variable bounds (a lower and an upper count twice)
  double bytes = 0.0;    ///< the estimated workspace (dense matrices and vectors)

  /// The estimate in MiB (1024 * 1024 bytes), the unit of SolveOptions::max_memory_mb.
  double megabytes() const { return bytes / (1024.0 * 1024.0); }
  /// "n = 5002 variables, 2 equality and 10001 inequality rows, 5002 finite bounds: about
  /// 3050 MB".
  std::string describe() const;
};

/// The estimate for an NLP of n variables, meq equality rows, min inequality rows and
/// `bounds` finite bounds. The count follows src/nlp/slsqp.cpp and src/linalg: the QP's
/// inequality matrix G has min + bounds + 2 rows of n + 1 columns and is held about six
/// times (SLSQP, LSEI's transpose and product, LSI, LDP's dual and NNLS's copy); square
/// (n + 1) x (n + 1) matrices about six times (the LSQ matrix E, the quasi-Newton factor and
/// their factorizations); the m x n Jacobian four times (current, trial, the gradient
/// evaluation's and the solver's copy); the equality rows' QR three times.
SizeEstimate estimate_dense_workspace(int n, int meq, int min, int bounds);

/// The estimate for `problem` transcribed as ocp::solve would with `options` (knots,
/// communication points, extra points). Throws InvalidArgument when the problem is invalid.
SizeEstimate estimate_size(const Problem& problem, const SolveOptions& options);

/// Throws InvalidArgument when the estimate exceeds max_memory_mb (MiB), with a message
/// that names the sizes, the estimate and the option to raise.
void check_size(const SizeEstimate& estimate, double max_memory_mb);

}  // namespace tomp::ocp
