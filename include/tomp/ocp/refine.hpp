// SPDX-License-Identifier: Apache-2.0
// Solving until the constraints hold between the communication points, too: solve, check the
// solution on the a-posteriori check's fine grid, add a communication point at the peak of
// every stretch where a path constraint or state bound is violated by more than a
// tolerance, re-solve from the previous solution (warm start), and repeat.
//
//     auto options = tomp::ocp::SolveOptions{.check_refinement = 50};  // 41 -> 2001 samples
//     auto refined = tomp::ocp::solve_refined(problem, options, {.tolerance = 1e-3});
//     if (refined.satisfied) { ... refined.solution ... }
#pragma once

#include <vector>

#include "tomp/ocp/options.hpp"
#include "tomp/ocp/problem.hpp"
#include "tomp/ocp/solution.hpp"

namespace tomp::ocp {

/// Options of solve_refined.
struct RefineOptions {
  /// Accepted violation of every path constraint and state bound on the check's grid, in the
  /// constraint's own units (absolute, not divided by a scale).
  double tolerance = 1e-3;
  /// Re-solves after the first solve at most.
  int max_rounds = 8;
};

/// One solve of the refinement.
struct RefineRound {
  double objective = 0.0;                             ///< objective of this round's solution
  SolveStatus status = SolveStatus::kNumericalError;  ///< its status
  int iterations = 0;                                 ///< SLSQP iterations of this round
  double seconds = 0.0;                               ///< wall time of this round (solve and check)
  double max_violation = 0.0;  ///< worst violation on the check's grid (own units)
  int added_points = 0;        ///< communication points added after this round
};

/// The result of solve_refined.
struct RefinedSolution {
  Solution solution;  ///< the last round's solution (its check reflects the final grid)
  /// True when every constraint holds within the tolerance on the check's grid.
  bool satisfied = false;
  std::vector<RefineRound> rounds;  ///< the first solve, then every re-solve
  /// The communication points of the final solve (the options' plus the added ones).
  std::vector<ExtraCommunicationPoints> extra_communication_points;
  int total_iterations = 0;    ///< SLSQP iterations of all rounds
  double total_seconds = 0.0;  ///< wall time of all rounds
};

/// Solves the problem from its guesses and refines the communication grids until the
/// a-posteriori check (options.check_refinement sets its grid) finds no violation above
/// refine.tolerance, or refine.max_rounds re-solves are done. options.check_solution is
/// forced on. Stops early when a round does not converge. Throws InvalidArgument for an
/// invalid problem or options.
RefinedSolution solve_refined(const Problem& problem,
                              const SolveOptions& options = {},
                              const RefineOptions& refine = {});

/// The same, starting from a previous solution (warm start, see solve).
RefinedSolution solve_refined(const Problem& problem,
                              const Solution& start,
                              const SolveOptions& options = {},
                              const RefineOptions& refine = {});

}  // namespace tomp::ocp
