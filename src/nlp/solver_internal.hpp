// SPDX-License-Identifier: Apache-2.0
// What the NLP backends share (src/nlp): checked evaluation of the problem's callables, the
// derivatives (given dense, given sparse, or finite differences), the violation and KKT
// measures, and the backends' constructors.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string_view>

#include "tomp/nlp/problem.hpp"
#include "tomp/nlp/slsqp_options.hpp"
#include "tomp/nlp/slsqp_summary.hpp"
#include "tomp/nlp/solver.hpp"

namespace tomp::nlp::detail {

/// Throws InvalidArgument when the problem cannot be solved as given: `functions` missing,
/// x0 of the wrong size, structure entries out of range, repeated or of unequal row and
/// column counts, or structure.gradients without entries (with constraints).
void validate_problem(const NlpProblem& problem,
                      const JacobianStructure& structure,
                      const Eigen::VectorXd& x0);

/// f and c at x through problem.functions, with the checks of minimize(): c must keep its
/// size and every entry must be written (throws InvalidArgument otherwise). Returns false
/// when the point cannot be evaluated (f is NaN then) or a value is not finite.
bool evaluate_functions(const NlpProblem& problem,
                        const Eigen::VectorXd& x,
                        double& f,
                        Eigen::VectorXd& c);

/// The dense derivatives at x: problem.gradients, else structure.gradients scattered, else
/// finite differences from f0, c0 (the values at x), whose evaluations are added to
/// fd_evaluations. Returns false when they cannot be evaluated (g is NaN then).
bool dense_gradients(const NlpProblem& problem,
                     const JacobianStructure& structure,
                     const Eigen::VectorXd& x,
                     double f0,
                     const Eigen::VectorXd& c0,
                     const SlsqpOptions& options,
                     Eigen::VectorXd& g,
                     Eigen::MatrixXd& jacobian,
                     int& fd_evaluations);

/// max_j of |c_j| (j < num_equalities) and max(0, -c_j) (the rest): the one violation norm.
double max_violation(const Eigen::VectorXd& c, int num_equalities);

/// SLSQP's KKT measure (SlsqpSummary::kkt_measure) at x with multipliers r (SLSQP's sign):
/// the projected gradient of the Lagrangian g - J' r onto the bounds' box around x, relative
/// to max(1, ||g||_inf), and max |r_j c_j| over the inequalities, relative to max(1, |f|).
/// Empty lower/upper mean no bounds.
double kkt_measure(const Eigen::VectorXd& x,
                   double f,
                   const Eigen::VectorXd& c,
                   const Eigen::VectorXd& g,
                   const Eigen::MatrixXd& jacobian,
                   const Eigen::VectorXd& r,
                   const Eigen::VectorXd& lower,
                   const Eigen::VectorXd& upper,
                   int num_equalities);

/// kkt_measure with the gradient of the Lagrangian g - J' r given (a sparse backend forms
/// J' r from its entries: no m x n matrix).
double kkt_measure_of_gradient(const Eigen::VectorXd& x,
                               double f,
                               const Eigen::VectorXd& c,
                               const Eigen::VectorXd& g,
                               const Eigen::VectorXd& gradient,
                               const Eigen::VectorXd& r,
                               const Eigen::VectorXd& lower,
                               const Eigen::VectorXd& upper,
                               int num_equalities);

/// The SLSQP driver of minimize(): the reverse-communication loop over problem's callables.
SlsqpSummary run_slsqp(const NlpProblem& problem,
                       const JacobianStructure& structure,
                       const Eigen::VectorXd& x0,
                       const SlsqpOptions& options);

/// How an IPOPT ApplicationReturnStatus is reported.
enum class IpoptOutcomeKind {
  kStatus,         ///< a numerical outcome: the SolverStatus below
  kContractError,  ///< the problem or an option was invalid: the solve throws InvalidArgument
  kRethrow,        ///< a callable of the problem threw: that exception is rethrown
};

/// The meaning of one IPOPT return code.
struct IpoptOutcome {
  IpoptOutcomeKind kind = IpoptOutcomeKind::kStatus;
  SolverStatus status = SolverStatus::kNumericalError;  ///< for kStatus
  std::string_view name;  ///< IPOPT's enumerator name, e.g. "Solve_Succeeded"
};

/// The map of every ApplicationReturnStatus (by its integer value; unknown codes are a
/// numerical error named "Unknown"). Solve_Succeeded alone maps to kConverged, and only
/// before tomp's own final check (which may still demote it to kLineSearchFailed).
IpoptOutcome ipopt_outcome(int application_return_status) noexcept;

/// The IPOPT backend (src/nlp/ipopt.cpp); null when tomp was built without IPOPT.
std::unique_ptr<Solver> make_ipopt_solver(const SolverOptions& options);

}  // namespace tomp::nlp::detail
