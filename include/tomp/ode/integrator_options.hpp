// SPDX-License-Identifier: Apache-2.0
// Options, termination status, statistics and result of the Runge-Kutta integrators.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <string_view>

namespace tomp::ode {

/// How the local error estimate is measured against the tolerances.
enum class ErrorNorm {
  /// Root mean square over the components (Hairer's DOPRI5/DOP853 norm):
  ///   err = sqrt(1/n sum_i (est_i / sc_i)^2),  sc_i = atol_i + rtol_i max(|y_i|, |y1_i|).
  kRms,
  /// Maximum over the components of |est_i| / sc_i (stricter, for a few states).
  kMax,
};

/// Options of an integrator. Fill with designated initializers; every field has a default.
/// Fields set to NaN take the method's recommended value (given per field).
struct IntegratorOptions {
  /// Relative tolerance of the local error per step (Hairer's RTOL), used for every component
  /// unless rtol_per_component is given. Range (0, 1); 1e-3 .. 1e-13 in practice.
  double rtol = 1e-8;
  /// Absolute tolerance (Hairer's ATOL), in the units of the state. >= 0, and rtol or atol
  /// must be positive for every component.
  double atol = 1e-8;
  /// Per-component relative tolerances; empty: use rtol for all. Size: the state size.
  Eigen::VectorXd rtol_per_component{};
  /// Per-component absolute tolerances; empty: use atol for all. Size: the state size.
  Eigen::VectorXd atol_per_component{};
  /// The norm of the local error estimate.
  ErrorNorm error_norm = ErrorNorm::kRms;
  /// First step size; 0: automatic (Hairer's initial step selection, one extra evaluation).
  double initial_step = 0.0;
  /// Largest step size (>= 0; infinity: unlimited). Applies to fixed steps too.
  double max_step = std::numeric_limits<double>::infinity();
  /// Smallest step size the controller may propose before the solve fails with
  /// kStepSizeTooSmall. The effective floor is max(min_step, 10 eps |t|); a step that is
  /// short only because it lands on a breakpoint is always allowed.
  double min_step = 0.0;
  /// Largest number of step attempts (accepted plus rejected) in one solve (between reset()
  /// calls; Hairer's NMAX). >= 1.
  long max_steps = 100000;
  /// > 0: take fixed steps instead of adaptive ones: the interval up to each breakpoint is
  /// divided into the fewest equal steps not longer than fixed_step (no error control, no
  /// rejections). Required (> 0) for Method::kRk4, which has no error estimate. 0: adaptive.
  /// When an interval needs more fixed steps than max_steps leaves, the call fails at once
  /// with kTooManySteps (nothing integrated).
  double fixed_step = 0.0;
  /// Safety factor of the step-size controller (Hairer's SAFE), in (0, 1).
  double safety = 0.9;
  /// Smallest factor h_new / h (Hairer's 1/FAC2 ... FAC1). NaN: 0.2 (DOP853: 0.333). In (0, 1].
  double min_factor = std::numeric_limits<double>::quiet_NaN();
  /// Largest factor h_new / h. NaN: 10 (DOP853: 6). >= 1.
  double max_factor = std::numeric_limits<double>::quiet_NaN();
  /// Exponent beta of the PI controller (Gustafsson; Hairer's BETA): h_new = h safety
  /// err^-(1/q - 0.75 beta) err_old^beta. NaN: 0.04 (DOP853: 0, a pure I controller).
  /// In [0, 0.2]; larger values give smoother step sequences.
  double beta = std::numeric_limits<double>::quiet_NaN();

  /// Throws tomp::InvalidArgument listing every invalid field. size: the state size (for the
  /// per-component tolerances), or -1 to skip that check.
  void validate(int size = -1) const;
};

/// How a solve ended. Every failure comes with the time reached (IntegrationResult).
enum class IntegrationStatus {
  kSuccess,              ///< reached the requested end time
  kStepSizeTooSmall,     ///< the controller asked for a step below the step-size floor
  kTooManySteps,         ///< max_steps step attempts did not reach the end time
  kNonFiniteDerivative,  ///< f returned NaN/Inf at an accepted point, or at every trial stage
                         ///< down to the step-size floor, or the initial state is non-finite
};

/// "success", "step size too small", "too many steps", "non-finite derivative".
std::string_view to_string(IntegrationStatus status) noexcept;

/// Counters of one solve (since the last reset()).
struct IntegrationStats {
  long num_rhs_evaluations = 0;  ///< calls of the right-hand side f
  long num_accepted_steps = 0;   ///< accepted steps
  long num_rejected_steps = 0;   ///< rejected trial steps (error too large or non-finite)
};

/// The outcome of integrate(): status, where it ended, counters and a message.
struct IntegrationResult {
  IntegrationStatus status = IntegrationStatus::kSuccess;       ///< how the solve ended
  double t_reached = std::numeric_limits<double>::quiet_NaN();  ///< time of the returned y
  IntegrationStats stats;                                       ///< counters
  std::string message;  ///< human-readable description, e.g. "too many steps at t = 3.2"
};

/// A one-line description of a solve's outcome, e.g. "too many steps at t = 3.25 (100000
/// accepted, 12 rejected steps)".
std::string describe(IntegrationStatus status, double t_reached, const IntegrationStats& stats);

}  // namespace tomp::ode
