// SPDX-License-Identifier: Apache-2.0
// The a-posteriori check of a solution: the optimal controls re-integrated at a tighter
// tolerance, every path constraint and every bounded state evaluated on a grid finer than
// its communication grid, each reported on its own (see SolutionCheck).
#pragma once

#include <Eigen/Core>

#include "tomp/ocp/options.hpp"
#include "tomp/ocp/problem.hpp"
#include "tomp/ocp/solution.hpp"
#include "transcription.hpp"

namespace tomp::ocp::detail {

/// Checks the solution with NLP vector `physical` (unscaled) and objective `objective` (as
/// stated) at ode tolerance max(options.ode_tolerance / 100, 1e-13) on
/// (points − 1) · options.check_refinement + 1 equally spaced samples, where points is the
/// largest communication grid of the problem. Returns done = false when the re-integration
/// fails.
SolutionCheck check_solution(const Problem& problem,
                             const Transcription& tr,
                             const SolveOptions& options,
                             const Eigen::VectorXd& physical,
                             double objective);

}  // namespace tomp::ocp::detail
