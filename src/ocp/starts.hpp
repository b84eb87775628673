// SPDX-License-Identifier: Apache-2.0
// Where solves start: the user's start vector or the guesses, checked; and multistart
// (SolveOptions::starts), which spreads further start points over the bounds, solves from
// each and returns the best end point.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "tomp/ocp/options.hpp"
#include "tomp/ocp/problem.hpp"
#include "tomp/ocp/solution.hpp"
#include "transcription.hpp"

namespace tomp::ocp::detail {

/// The start of a single solve in the NLP's scaled units: SolveOptions::start when given
/// (throws InvalidArgument for a wrong size or a NaN/Inf entry), else the guesses.
Eigen::VectorXd start_point(const Transcription& tr, const SolveOptions& options);

/// The start points of a multistart in scaled units: `first`, then count - 1 Latin hypercube
/// points over the bounds (see SolveOptions::starts); the same points on every call.
std::vector<Eigen::VectorXd> spread_start_points(const Transcription& tr,
                                                 const Eigen::VectorXd& first,
                                                 int count);

/// One solve from one start (tomp::ocp::solve for SolveOptions::starts == 1).
using SingleSolve = std::function<Solution(const Problem&, const SolveOptions&)>;

/// Runs `solve_one` from each of options.starts points on options.threads threads and returns
/// the best end point with Solution::starts filled (SolveOptions::starts says which is best).
/// A stop requested by options.callback ends the running solves at their next iteration and
/// starts no further one; the result is then kInterrupted, with the best end point so far.
Solution solve_multistart(const Problem& problem,
                          const SolveOptions& options,
                          const SingleSolve& solve_one);

}  // namespace tomp::ocp::detail
