// SPDX-License-Identifier: Apache-2.0
// The discretization shared by the transcriptions of a Problem: the integration
// breakpoints (the union of the control knots, plus the nodes of multiple shooting), the
// control interval of each breakpoint interval, the fixed sample times of the constraints
// (the communication grids), and the augmented states (z, the Lagrange accumulator, the
// integral path constraint accumulators). What becomes an NLP variable or row is the
// transcription's layout (transcription.hpp), not this.
#pragma once

#include <vector>

#include "tomp/ocp/options.hpp"
#include "tomp/ocp/problem.hpp"

namespace tomp::ocp::detail {

/// Breakpoints, samples and augmented states of one solve.
class Discretization {
 public:
  /// extra_breakpoints (normalized, in (0, 1)) are added to the control knots: the times
  /// where multiple shooting restarts the integration.
  Discretization(const Problem& problem,
                 const SolveOptions& options,
                 const std::vector<double>& extra_breakpoints);

  /// Integration breakpoints in normalized time: 0, the interior knots of every control
  /// (and the extra breakpoints), 1.
  const std::vector<double>& breakpoints() const { return breakpoints_; }
  /// For breakpoint interval k (between breakpoints k and k+1) the interval of each control.
  const std::vector<int>& segment_intervals(int k) const {
    return segment_intervals_[static_cast<std::size_t>(k)];
  }
  /// The fixed sample times (normalized) of the constraints, ascending and unique.
  const std::vector<double>& samples() const { return samples_; }
  /// The communication grid of pointwise path constraint p (empty for an integral one).
  const std::vector<double>& path_grid(int p) const {
    return path_grids_[static_cast<std::size_t>(p)];
  }
  /// The communication grid of state i's bounds (empty for an unbounded state), without
  /// the end points where the state's value is fixed (the bound holds there by itself).
  const std::vector<double>& state_grid(int i) const {
    return state_grids_[static_cast<std::size_t>(i)];
  }

  /// Number of states of the integrated system: z, then the Lagrange cost accumulator (if
  /// any), then one accumulator per integral path constraint.
  int num_augmented_states() const { return num_augmented_; }
  /// Index of the Lagrange accumulator, or -1.
  int lagrange_state() const { return lagrange_state_; }
  /// Index of the accumulator of path constraint p (kIntegral), or -1.
  int integral_state(int p) const { return integral_state_[static_cast<std::size_t>(p)]; }

 private:
  std::vector<double> breakpoints_;
  std::vector<std::vector<int>> segment_intervals_;
  std::vector<double> samples_;
  std::vector<std::vector<double>> path_grids_, state_grids_;
  int num_augmented_ = 0;
  int lagrange_state_ = -1;
  std::vector<int> integral_state_;
};

/// Equally spaced points on [0, 1].
std::vector<double> uniform_points(int count);

}  // namespace tomp::ocp::detail
