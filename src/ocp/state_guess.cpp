// SPDX-License-Identifier: Apache-2.0
// Guesses of the node states of multiple shooting (see state_guess.hpp).
#include "state_guess.hpp"

#include <algorithm>
#include <cmath>

#include "simulator.hpp"

namespace tomp::ocp::detail {

namespace {

/// The piecewise-linear function through values at equally spaced points of [0, 1], at s.
double interpolate(const std::vector<double>& values, double s) {
  const double position = s * static_cast<double>(values.size() - 1);
  const auto left = std::min(static_cast<std::size_t>(position), values.size() - 2);
  const double w = position - static_cast<double>(left);
  return (1.0 - w) * values[left] + w * values[left + 1];
}

// Node states from a simulation of x (physical); `simulation_first`: the simulation wins over
// the user's state guesses where it reached, else the user's guesses win over it.
Eigen::MatrixXd node_states(const Transcription& tr,
                            const SolveOptions& options,
                            const Eigen::VectorXd& x,
                            bool simulation_first) {
  const auto& states = tr.problem().states();
  const auto num_states = static_cast<Eigen::Index>(states.size());
  Eigen::MatrixXd guesses = Eigen::MatrixXd::Zero(num_states, tr.num_nodes());
  Simulator<double> simulator(tr, options, options.ode_tolerance);
  // Through the nodes, as single shooting would: valid up to where it stopped.
  const auto status = simulator.propagate(x);
  const int reached = simulator.breakpoints_reached();
  const auto& breakpoints = tr.breakpoints();
  for (int q = 1; q < tr.num_nodes(); ++q) {
    const int k = tr.node_breakpoint(q);
    const double s = breakpoints[static_cast<std::size_t>(k)];
    for (Eigen::Index i = 0; i < num_states; ++i) {
      const auto& state = states[static_cast<std::size_t>(i)];
      const int initial_variable = tr.initial_state_variable(static_cast<int>(i));
      const double initial = initial_variable >= 0 ? x[initial_variable] : *state.options.initial;
      double value = initial + s * (state.options.final.value_or(initial) - initial);
      const bool simulated = k < reached && std::isfinite(simulator.breakpoint_states()(i, k));
      if (simulation_first && simulated) {
        value = simulator.breakpoint_states()(i, k);
      } else if (state.guess) {
        value = state.guess(simulator.time_at(s));
      } else if (!state.guess_values.empty()) {
        value = interpolate(state.guess_values, s);
      } else if (simulated) {
        value = simulator.breakpoint_states()(i, k);
      }
      guesses(i, q) = value;
    }
  }
  (void)status;  // a failed simulation still gave the breakpoints it reached
  return guesses;
}

}  // namespace

Eigen::MatrixXd node_state_guesses(const Transcription& tr, const SolveOptions& options) {
  return node_states(tr, options, tr.to_physical(tr.guess()), false);
}

Eigen::MatrixXd simulated_node_states(const Transcription& tr,
                                      const SolveOptions& options,
                                      const Eigen::VectorXd& physical) {
  return node_states(tr, options, physical, true);
}

}  // namespace tomp::ocp::detail
