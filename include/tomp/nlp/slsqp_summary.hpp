// SPDX-License-Identifier: Apache-2.0
// The result of an SLSQP solve: termination status, counts, final point and reports.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "tomp/nlp/slsqp_options.hpp"

namespace tomp::nlp {

/// Why SLSQP stopped (Kraft's exit modes, plus the finite-value and KKT-based outcomes).
enum class SlsqpStatus {
  kNotStarted,          ///< start() was not called yet
  kRunning,             ///< the solve has not finished (live summary)
  kConverged,           ///< mode 0: optimality and feasibility tests passed
  kIterationLimit,      ///< mode 9: max_iterations reached
  kLineSearchFailed,    ///< mode 8: no descent direction after repeated Hessian resets, at a
                        ///< point that fails the KKT check; or a stationary point of the
                        ///< violation that a probe showed is no local minimum, with the
                        ///< restarts (SlsqpOptions::max_restorations) used up
  kInfeasible,          ///< the elastic QP at its largest penalty finds no step reducing the
                        ///< violation and no probe around x has less violation: x is a local
                        ///< minimum of the violation (as far as probed) above the feasibility
                        ///< tolerance
  kQpIterationLimit,    ///< mode 3: NNLS iteration limit in the QP
  kSingularHessian,     ///< mode 5: singular E = D^1/2 L' in the QP even with B = I
  kSingularEqualities,  ///< mode 6: equality linearization singular and unrecoverable
  kRankDeficient,       ///< mode 7: rank-deficient equality-constrained QP
  kNumericalError,      ///< f or c not finite at every trial point of a line search
  kNonFiniteStart,      ///< f or c not finite at the starting point
  kNonFiniteGradient,   ///< gradient or Jacobian not finite at an accepted point
  kInterrupted,         ///< the callback asked to stop; x is the last accepted iterate
  kUnbounded,           ///< the iterates diverge (beyond divergence_limit) while f keeps decreasing
};

/// The enumerator's name without the k, e.g. "Converged".
std::string_view to_string(SlsqpStatus status) noexcept;

/// Result and statistics of one SLSQP solve. Never-filled numbers are NaN or -1.
struct SlsqpSummary {
  SlsqpStatus status = SlsqpStatus::kNotStarted;  ///< termination status
  std::string message;                            ///< human-readable reason of the stop
  int iterations = 0;                             ///< major iterations (QP solves)
  int function_evaluations = 0;                   ///< f/c evaluations requested by the solver
  int gradient_evaluations = 0;           ///< gradient/Jacobian evaluations requested by the solver
  int finite_difference_evaluations = 0;  ///< extra f/c evaluations of minimize()'s differences
  int hessian_resets = 0;                 ///< B = I resets, the initial one included
  int elastic_iterations = 0;             ///< iterations whose step came from the elastic QP
  int second_order_corrections = 0;       ///< corrected full steps tried (each one f/c evaluation)
  int violation_probes = 0;  ///< f/c evaluations at probes of stationary points of the violation
  int restorations = 0;      ///< restarts from such a probe (SlsqpOptions::max_restorations)
  double objective = std::numeric_limits<double>::quiet_NaN();  ///< f at x
  /// max_j of |c_j| (equalities) and max(0, -c_j) (inequalities) at x (the max norm used
  /// throughout: records, feasibility_tolerance)
  double max_constraint_violation = std::numeric_limits<double>::quiet_NaN();
  /// KKT measure at x with the multipliers below: the maximum of
  /// ||x - P(x - grad L)||_inf / max(1, ||grad f||_inf) (P = projection onto the bounds) and
  /// max_j |r_j c_j| / max(1, |f|) over the inequalities.
  double kkt_measure = std::numeric_limits<double>::quiet_NaN();
  double wall_seconds = std::numeric_limits<double>::quiet_NaN();  ///< from start() to the end
  bool start_point_clipped = false;  ///< x0 was outside the bounds and was moved into them
  Eigen::VectorXd x;                 ///< final point (the last accepted iterate)
  Eigen::VectorXd multipliers;       ///< constraint multipliers r_1..r_m (QP of the last iteration)
  std::vector<IterationRecord> records;  ///< one record per accepted step

  /// True for kConverged.
  bool converged() const noexcept { return status == SlsqpStatus::kConverged; }
  /// One line: status, f, violation, KKT measure, counts.
  std::string brief_report() const;
  /// Several lines: everything above plus the message, timing and final point.
  std::string full_report() const;
};

}  // namespace tomp::nlp
