// SPDX-License-Identifier: Apache-2.0
// The transcription of a Problem into an NLP: the layout of the NLP vector
// x = [control values | parameters | free initial states] with its scaling, bounds and
// guess; the integration breakpoints (the union of the control knots) and the sample
// grids; and the list of constraint rows (equalities first) built from the raw constraint
// functions the simulator evaluates.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tomp/ocp/options.hpp"
#include "tomp/ocp/problem.hpp"
#include "tomp/ocp/size_estimate.hpp"

namespace tomp::ocp::detail {

/// What a raw constraint value is.
enum class RawKind {
  kBoundary,    ///< a boundary / interior condition function
  kFinalState,  ///< z_i(b) for a fixed final value
  kPathPoint,   ///< a pointwise path constraint at one communication point
  kStateBound,  ///< a bounded state at one communication point
  kIntegral,    ///< the integrated squared violation of an integral path constraint
};

/// One raw constraint value the simulator computes.
struct RawConstraint {
  RawKind kind;
  int source = 0;    ///< boundary, state or path constraint index
  int sample = -1;   ///< index into the fixed samples (path points, state bounds)
  std::string name;  ///< for messages, e.g. "path[0] at t=0.35"
};

/// One NLP constraint row: (raw - bound) * sign / scale, = 0 or >= 0.
struct ConstraintRow {
  int raw = 0;
  double bound = 0.0;
  double sign = 1.0;
  double scale = 1.0;
};

/// The NLP layout of a problem, fixed for one solve.
class Transcription {
 public:
  Transcription(const Problem& problem, const SolveOptions& options);

  const Problem& problem() const { return *problem_; }

  int num_variables() const { return static_cast<int>(scale_.size()); }
  int num_equalities() const { return static_cast<int>(equality_rows_.size()); }
  int num_inequalities() const { return static_cast<int>(inequality_rows_.size()); }

  /// First NLP index of control c's values, and their count.
  int control_offset(int c) const { return control_offsets_[static_cast<std::size_t>(c)]; }
  int control_count(int c) const { return control_counts_[static_cast<std::size_t>(c)]; }
  /// First NLP index of the parameters.
  int parameter_offset() const { return parameter_offset_; }
  /// NLP index of state i's free initial value, or -1 when it is fixed.
  int initial_state_variable(int i) const { return initial_variable_[static_cast<std::size_t>(i)]; }

  /// Physical value = scale * NLP value (per variable).
  const Eigen::VectorXd& scale() const { return scale_; }
  /// Bounds and guess in NLP (scaled) units.
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  const Eigen::VectorXd& guess() const { return guess_; }
  /// Readable name of NLP variable j, e.g. "theta[3]", "tb", "w(a)".
  const std::string& variable_name(int j) const { return names_[static_cast<std::size_t>(j)]; }

  /// The first breakpoint from which NLP variable j influences the trajectory: a knot
  /// value of a piecewise-constant or linear control acts only from the knot before it on;
  /// cubic-spline knot values, parameters and initial states act from the start (0).
  int first_influence(int j) const { return first_influence_[static_cast<std::size_t>(j)]; }

  /// Integration breakpoints in normalized time: 0, the interior knots of every control, 1.
  const std::vector<double>& breakpoints() const { return breakpoints_; }
  /// For segment k (between breakpoints k and k+1) the interval index of each control.
  const std::vector<int>& segment_intervals(int k) const {
    return segment_intervals_[static_cast<std::size_t>(k)];
  }
  /// The fixed sample times (normalized) of the constraints, ascending and unique.
  const std::vector<double>& samples() const { return samples_; }

  /// The raw constraint values in the simulator's order, and the rows built from them.
  const std::vector<RawConstraint>& raw_constraints() const { return raw_; }
  const std::vector<ConstraintRow>& equality_rows() const { return equality_rows_; }
  const std::vector<ConstraintRow>& inequality_rows() const { return inequality_rows_; }
  /// Readable name of NLP constraint row r (equalities first).
  std::string row_name(int r) const;

  /// Number of states of the integrated system: z, then the Lagrange cost accumulator (if
  /// any), then one accumulator per integral path constraint.
  int num_augmented_states() const { return num_augmented_; }
  /// Index of the Lagrange accumulator, or -1.
  int lagrange_state() const { return lagrange_state_; }
  /// Index of the accumulator of path constraint p (kIntegral), or -1.
  int integral_state(int p) const { return integral_state_[static_cast<std::size_t>(p)]; }

  /// One message per guess that lay outside its bounds and was moved onto them.
  const std::vector<std::string>& warnings() const { return warnings_; }

  /// Unscaled (physical) NLP vector from a scaled one, and back.
  Eigen::VectorXd to_physical(const Eigen::VectorXd& x) const { return x.cwiseProduct(scale_); }
  Eigen::VectorXd to_scaled(const Eigen::VectorXd& x) const { return x.cwiseQuotient(scale_); }

 private:
  void add_variable(std::string name,
                    const std::string& guess_label,
                    double lower,
                    double upper,
                    double guess,
                    double scale);
  void add_rows(int raw, const ConstraintBounds& bounds);

  const Problem* problem_;
  std::vector<int> control_offsets_, control_counts_;
  int parameter_offset_ = 0;
  std::vector<int> initial_variable_;
  std::vector<double> lower_list_, upper_list_, guess_list_, scale_list_;
  Eigen::VectorXd scale_, lower_, upper_, guess_;
  std::vector<std::string> names_;
  std::vector<double> breakpoints_;
  std::vector<int> first_influence_;
  std::vector<std::vector<int>> segment_intervals_;
  std::vector<double> samples_;
  std::vector<RawConstraint> raw_;
  std::vector<ConstraintRow> equality_rows_, inequality_rows_;
  std::vector<int> row_raw_;  // raw index of each row, equalities first
  int num_augmented_ = 0;
  int lagrange_state_ = -1;
  std::vector<int> integral_state_;
  std::vector<std::string> warnings_;
};

/// Equally spaced points on [0, 1].
std::vector<double> uniform_points(int count);

/// The NLP sizes of `tr` and SLSQP's workspace estimate for them (size_estimate.cpp).
SizeEstimate estimate_size(const Transcription& tr);

}  // namespace tomp::ocp::detail
