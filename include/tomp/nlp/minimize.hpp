// SPDX-License-Identifier: Apache-2.0
// Convenience driver: solves a problem given as callables with SLSQP (the reverse-communication
// Slsqp) or, through the backend interface (solver.hpp), with the solver the options select;
// with finite-difference gradients when the problem has no gradient callable.
#pragma once

#include <Eigen/Core>

#include "tomp/nlp/problem.hpp"
#include "tomp/nlp/slsqp_options.hpp"
#include "tomp/nlp/slsqp_summary.hpp"
#include "tomp/nlp/solver.hpp"

namespace tomp::nlp {

/// Solves problem from x0 (n entries; clipped into the bounds) with SLSQP. Without
/// problem.gradients, derivatives are forward differences with relative steps
/// options.finite_difference_step * max(1, |x_i|) (central with options.central_differences),
/// taken on the side of x_i that stays inside the bounds. Throws tomp::InvalidArgument for
/// inconsistent dimensions, lower > upper, m_eq > n, a missing `functions` or bad options.
SlsqpSummary minimize(const NlpProblem& problem,
                      const Eigen::VectorXd& x0,
                      const SlsqpOptions& options = {});

/// Solves problem from x0 with the backend options.solver selects (SolverOptions: the common
/// fields in options.common, IPOPT's own in options.ipopt), with the Jacobian's structure
/// when known (IPOPT uses it; structure.gradients can replace problem.gradients). With
/// NlpSolver::kSlsqp the result is the one of the SLSQP overload above, converted
/// (summary_of). Derivatives as above. Throws as above, and for a backend this build lacks.
SolverSummary minimize(const NlpProblem& problem,
                       const Eigen::VectorXd& x0,
                       const SolverOptions& options,
                       const JacobianStructure& structure = {});

/// The finite-difference derivatives minimize() uses (both backends): g (n) and jacobian (m x n) at
/// x, where f0, c0 are the values at x. Returns the number of evaluations used, or -1 when a
/// perturbed point could not be evaluated on either side.
int finite_difference_gradients(const NlpProblem& problem,
                                const Eigen::VectorXd& x,
                                double f0,
                                const Eigen::VectorXd& c0,
                                const SlsqpOptions& options,
                                Eigen::VectorXd& g,
                                Eigen::MatrixXd& jacobian);

}  // namespace tomp::nlp
