// SPDX-License-Identifier: Apache-2.0
// Refinement of the communication grids from the a-posteriori check (see refine.hpp).
#include "tomp/ocp/refine.hpp"

#include <algorithm>
#include <chrono>

#include "tomp/error.hpp"
#include "tomp/ocp/solve.hpp"

namespace tomp::ocp {

namespace {

using Clock = std::chrono::steady_clock;

/// The extra points of `name` in `extras`, created when missing.
std::vector<double>& points_of(std::vector<ExtraCommunicationPoints>& extras,
                               const std::string& name) {
  for (auto& extra : extras) {
    if (extra.constraint == name) {
      return extra.points;
    }
  }
  extras.push_back({.constraint = name, .points = {}});
  return extras.back().points;
}

/// Adds the peak of every stretch violated by more than tolerance; returns how many points
/// are new. A peak is a sample of the check's grid, so it is a new point unless the grid
/// already holds it (then the violation there is the NLP's own tolerance, not a gap).
int add_violated_points(const Solution& solution,
                        double tolerance,
                        std::vector<ExtraCommunicationPoints>& extras) {
  const double a = solution.initial_time;
  const double b = solution.final_time;
  int added = 0;
  for (const auto& entry : solution.check.constraints) {
    for (const auto& region : entry.regions) {
      if (region.worst_violation <= tolerance) {
        continue;
      }
      const double s = std::clamp((region.worst_time - a) / (b - a), 0.0, 1.0);
      auto& points = points_of(extras, entry.name);
      if (std::find(points.begin(), points.end(), s) == points.end()) {
        points.push_back(s);
        ++added;
      }
    }
  }
  return added;
}

double worst_violation(const SolutionCheck& check) {
  double worst = 0.0;
  for (const auto& entry : check.constraints) worst = std::max(worst, entry.worst_violation);
  return worst;
}

RefinedSolution refine_from(const Problem& problem,
                            const Solution* start,
                            const SolveOptions& options,
                            const RefineOptions& refine) {
  if (!(refine.tolerance > 0.0) || refine.max_rounds < 0) {
    throw InvalidArgument("refine options: tolerance must be > 0 and max_rounds >= 0");
  }
  RefinedSolution result;
  SolveOptions round_options = options;
  round_options.check_solution = true;
  result.extra_communication_points = options.extra_communication_points;
  for (int round = 0;; ++round) {
    const auto round_start = Clock::now();
    round_options.extra_communication_points = result.extra_communication_points;
    if (round == 0) {
      result.solution =
          start == nullptr ? solve(problem, round_options) : solve(problem, *start, round_options);
    } else {
      result.solution = solve(problem, result.solution, round_options);
    }
    const auto& solution = result.solution;
    RefineRound record{.objective = solution.objective,
                       .status = solution.status,
                       .iterations = solution.iterations,
                       .seconds = 0.0,
                       .max_violation = solution.check.done ? worst_violation(solution.check)
                                                            : solution.max_constraint_violation,
                       .added_points = 0};
    result.satisfied = solution.check.done && record.max_violation <= refine.tolerance;
    const bool stop = result.satisfied || !solution.converged() || !solution.check.done ||
                      round == refine.max_rounds;
    if (!stop) {
      auto extras = result.extra_communication_points;
      record.added_points = add_violated_points(solution, refine.tolerance, extras);
      if (record.added_points > 0) {
        result.extra_communication_points = std::move(extras);
      }
    }
    record.seconds = std::chrono::duration<double>(Clock::now() - round_start).count();
    result.total_iterations += std::max(record.iterations, 0);
    result.total_seconds += record.seconds;
    result.rounds.push_back(record);
    if (stop || record.added_points == 0) {
      break;
    }
  }
  return result;
}

}  // namespace

RefinedSolution solve_refined(const Problem& problem,
                              const SolveOptions& options,
                              const RefineOptions& refine) {
  return refine_from(problem, nullptr, options, refine);
}

RefinedSolution solve_refined(const Problem& problem,
                              const Solution& start,
                              const SolveOptions& options,
                              const RefineOptions& refine) {
  return refine_from(problem, &start, options, refine);
}

}  // namespace tomp::ocp
