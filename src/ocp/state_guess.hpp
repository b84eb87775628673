// SPDX-License-Identifier: Apache-2.0
// The guesses of multiple shooting's node states: a user's guess where given
// (StateDefinition::guess), else a simulation of the control guess from the initial state
// through all nodes where it stays finite, else the straight line between the known initial
// and final values.
#pragma once

#include <Eigen/Core>

#include "transcription.hpp"

namespace tomp::ocp::detail {

/// Physical guesses of the node states: entry (i, q) is state i at node q (column 0, the
/// initial state, is not used). The transcription's other guesses must be set.
Eigen::MatrixXd node_state_guesses(const Transcription& tr, const SolveOptions& options);

/// The node states of a simulation of `physical` (the controls, parameters and free initial
/// states in it; its node states are not read) where it stays finite, else the guesses
/// above: the nodes of a start given in single shooting's layout, continuous where the
/// simulation reached.
Eigen::MatrixXd simulated_node_states(const Transcription& tr,
                                      const SolveOptions& options,
                                      const Eigen::VectorXd& physical);

}  // namespace tomp::ocp::detail
