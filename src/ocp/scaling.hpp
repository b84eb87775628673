// SPDX-License-Identifier: Apache-2.0
// Scaling of the shooting NLP from its first derivatives at the start point (issue 9;
// SolveOptions::derivative_scaling). The transcription's variables are already scaled by
// their bounds (Transcription::scale) and its rows by the problem's `scale` options; what
// those cannot see is how strongly f and each constraint react to the variables: the
// objective of a minimum-time problem, a torque integral and a path constraint at one
// communication point have gradients orders of magnitude apart. NlpScaling measures that
// once, from g and the Jacobian at the start, and wraps the NLP the driver hands to the
// solver:
//
//   f~ = objective * f,   c~_i = rows_i * c_i,   so   g~ = objective * g,  J~ = diag(rows) J.
//
// The variables are not rescaled (measured on bench/ocp_suite: derivative-based column
// scales led the brachistochrone to a worse stationary point); iterates, bounds and the
// Solution stay in the transcription's units.
//
// Units of the tolerances (their documented meaning is kept):
// - SolveOptions::feasibility_tolerance bounds the violation of the transcription's rows
//   (without this scaling): the solver gets feasibility_tolerance * min_i rows_i, and every
//   rows_i <= 1, so a scaled violation below that is below feasibility_tolerance unscaled.
// - SolveOptions::kkt_tolerance and tolerance are compared by the solver with the scaled
//   objective: SLSQP's KKT measure is relative to max(1, ||grad f~||_inf) and its accuracy
//   tests to max(1, |f~|). The objective factor brings ||grad f~||_inf to 1 at the start,
//   so the KKT measure is then a relative one for every objective (without scaling it is
//   absolute when ||grad f||_inf < 1).
#pragma once

#include <Eigen/Core>
#include <optional>

#include "tomp/nlp/problem.hpp"

namespace tomp::ocp::detail {

/// Factors of the derivative-based scaling (see the file comment). Identity: all ones.
class NlpScaling {
 public:
  /// The objective's factor lies in [1 / kMaxFactor, kMaxFactor], a row's in
  /// [1 / kMaxFactor, 1]: a derivative that is 0 or tiny at the start (a knot without
  /// influence yet, a constant objective) must not get a factor that is meaningless once it
  /// becomes nonzero.
  static constexpr double kMaxFactor = 1e3;

  /// No scaling for m constraint rows.
  static NlpScaling identity(int num_rows);

  /// From the gradient g and the Jacobian (m rows) at the start: the objective divided by
  /// ||g||_inf, each constraint row whose gradient is larger than 1 (inf norm) divided by
  /// that norm; rows are never scaled up (measured on bench/ocp_suite: scaling small rows up
  /// tightens the solver's feasibility tolerance on the others, and the container crane
  /// R5 then took 471 iterations instead of 16). Clamped as kMaxFactor says; a magnitude
  /// that is 0 or not finite gives 1.
  static NlpScaling from_derivatives(const Eigen::VectorXd& g, const Eigen::MatrixXd& jacobian);

  double objective() const { return objective_; }
  const Eigen::VectorXd& rows() const { return rows_; }

  /// The feasibility tolerance to give the solver so that the transcription's rows meet
  /// `tolerance` (max norm): tolerance * min_i rows_i.
  double solver_feasibility_tolerance(double tolerance) const;

  /// The scaled NLP of `inner`. The returned callables hold copies of `inner`'s and a
  /// pointer to this object, which must outlive them. When `start_g` / `start_jacobian`
  /// are given (the derivatives the scaling was made from, at `start`), a gradient request
  /// at `start` (the solver's first) is answered from them instead of being evaluated again.
  nlp::NlpProblem wrap(const nlp::NlpProblem& inner,
                       const Eigen::VectorXd& start,
                       Eigen::VectorXd start_g,
                       Eigen::MatrixXd start_jacobian) const;

  /// f and c unscaled at x if x was the last point wrap()'s functions evaluated
  /// successfully (an accepted iterate is, when its record is made), for the progress
  /// reports; nullopt otherwise.
  struct Unscaled {
    double objective = 0.0;
    Eigen::VectorXd constraints;
  };
  std::optional<Unscaled> last_evaluation(const Eigen::VectorXd& x) const;

 private:
  double objective_ = 1.0;
  Eigen::VectorXd rows_;
  // The last successful evaluation of wrap()'s functions, unscaled (mutable: the wrapped
  // callables are const for the solver).
  struct Evaluation {
    Eigen::VectorXd x;
    double f = 0.0;
    Eigen::VectorXd c;
  };
  mutable Evaluation last_;
};

}  // namespace tomp::ocp::detail
