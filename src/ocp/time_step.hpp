// SPDX-License-Identifier: Apache-2.0
// The trust box of SolveOptions::time_step_ratio: which NLP variables are time horizons
// (the parameters the initial, final and event times depend on) and how far one SLSQP
// step may move them (nlp::SlsqpOptions::step_bound_ratio and step_bound_floor).
#pragma once

#include <Eigen/Core>

#include "tomp/ocp/options.hpp"
#include "transcription.hpp"

namespace tomp::ocp::detail {

/// Per NLP variable: the ratio (+inf for every variable that is not a time parameter) and
/// the floor of the trust box, in NLP (scaled) units.
struct TimeStepBound {
  Eigen::VectorXd ratio;  ///< empty when the option is off or no time is free
  Eigen::VectorXd floor;  ///< same size as ratio
};

/// The box for the NLP of tr started at x0 (scaled units). A parameter counts as a time
/// parameter when perturbing it (by ±1e-4 of max(1, |value|)) changes a time; a time
/// function that throws at a perturbed point counts it as one too. The floor is 1e-2 *
/// max(|x0_i|, 1): one percent of the larger of the starting value and the variable's
/// scale, so that a time at or near 0 may still move.
TimeStepBound time_step_bound(const Transcription& tr,
                              const SolveOptions& options,
                              const Eigen::VectorXd& x0);

}  // namespace tomp::ocp::detail
