// SPDX-License-Identifier: Apache-2.0
// Builds the discretization shared by the transcriptions (see discretization.hpp).
#include "discretization.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "validation.hpp"

namespace tomp::ocp::detail {

std::vector<double> uniform_points(int count) {
  std::vector<double> points(static_cast<std::size_t>(count));
  for (int j = 0; j < count; ++j) {
    // j / (count - 1) is correctly rounded, so equal fractions of different grids coincide.
    points[static_cast<std::size_t>(j)] =
        count == 1 ? 0.0 : static_cast<double>(j) / static_cast<double>(count - 1);
  }
  return points;
}

namespace {

/// Throws InvalidArgument for extra communication points of an unknown constraint or
/// outside [0, 1].
void check_extra_points(const Problem& problem, const SolveOptions& options) {
  std::vector<std::string> errors;
  for (const auto& extra : options.extra_communication_points) {
    bool known = false;
    for (const auto& path : problem.path_constraints()) {
      known =
          known || (path.name == extra.constraint && path.options.method == PathMethod::kPointwise);
    }
    for (const auto& state : problem.states()) {
      known = known || (state.name + " bounds" == extra.constraint &&
                        (std::isfinite(state.options.lower) || std::isfinite(state.options.upper)));
    }
    if (!known) {
      errors.push_back(fmt::format(
          "extra_communication_points: '{}' is neither a pointwise path constraint nor the bounds "
          "of a bounded state",
          extra.constraint));
    }
    for (const double s : extra.points) {
      if (!(s >= 0.0 && s <= 1.0)) {
        errors.push_back(fmt::format(
            "extra_communication_points: point {} of '{}' is outside [0, 1]", s, extra.constraint));
      }
    }
  }
  throw_if_any("invalid solve options", errors);
}

}  // namespace

Discretization::Discretization(const Problem& problem,
                               const SolveOptions& options,
                               const std::vector<double>& extra_breakpoints) {
  // Breakpoints: the union of all control knots; each breakpoint interval lies in one
  // interval of every control.
  const auto& controls = problem.controls();
  breakpoints_ = {0.0, 1.0};
  for (const auto& control : controls) {
    const auto knots = control.grid.knots();
    breakpoints_.insert(breakpoints_.end(), knots.begin(), knots.end());
  }
  breakpoints_.insert(breakpoints_.end(), extra_breakpoints.begin(), extra_breakpoints.end());
  std::sort(breakpoints_.begin(), breakpoints_.end());
  breakpoints_.erase(std::unique(breakpoints_.begin(), breakpoints_.end()), breakpoints_.end());
  for (std::size_t k = 0; k + 1 < breakpoints_.size(); ++k) {
    const double middle = 0.5 * (breakpoints_[k] + breakpoints_[k + 1]);
    std::vector<int> intervals;
    for (const auto& control : controls) {
      intervals.push_back(control.grid.interval(middle));
    }
    segment_intervals_.push_back(std::move(intervals));
  }

  // Augmented states: Lagrange accumulator, integral path constraint accumulators.
  const auto& paths = problem.path_constraints();
  num_augmented_ = static_cast<int>(problem.states().size());
  if (problem.lagrange_cost()) {
    lagrange_state_ = num_augmented_++;
  }
  for (const auto& path : paths) {
    integral_state_.push_back(path.options.method == PathMethod::kIntegral ? num_augmented_++ : -1);
  }

  // Fixed sample times: the communication grids of the pointwise path constraints and of
  // the bounded states, each with its extra points.
  auto extra_points = [&](const std::string& name) {
    std::vector<double> points;
    for (const auto& extra : options.extra_communication_points) {
      if (extra.constraint == name) {
        points.insert(points.end(), extra.points.begin(), extra.points.end());
      }
    }
    return points;
  };
  auto grid_of = [&](int points, const std::string& name) {
    auto grid = uniform_points(points > 0 ? points : options.communication_points);
    const auto extra = extra_points(name);
    grid.insert(grid.end(), extra.begin(), extra.end());
    std::sort(grid.begin(), grid.end());
    // An extra point within rounding of a grid point (e.g. computed back from a time) would
    // add a second, almost identical row: a degenerate constraint for the NLP.
    grid.erase(
        std::unique(grid.begin(), grid.end(), [](double l, double r) { return r - l <= 1e-12; }),
        grid.end());
    return grid;
  };
  check_extra_points(problem, options);
  for (const auto& path : paths) {
    path_grids_.push_back(path.options.method == PathMethod::kPointwise
                              ? grid_of(path.options.points, path.name)
                              : std::vector<double>{});
    samples_.insert(samples_.end(), path_grids_.back().begin(), path_grids_.back().end());
  }
  for (const auto& state : problem.states()) {
    const bool bounded = std::isfinite(state.options.lower) || std::isfinite(state.options.upper);
    auto grid = bounded ? grid_of(0, state.name + " bounds") : std::vector<double>{};
    // At an end where the state's value is fixed (and within its bounds: Problem::validate)
    // the bound holds by itself. Its row there would be constant (at a) or a copy of the
    // final condition's (at b): degenerate active constraints, on which SLSQP's QP
    // multipliers are not unique and the KKT test could not pass (a lander with h >= 0 and
    // h(b) = 0 crawled for 400 iterations at its optimum).
    if (state.options.initial && !grid.empty() && grid.front() == 0.0) grid.erase(grid.begin());
    if (state.options.final && !grid.empty() && grid.back() == 1.0) grid.pop_back();
    state_grids_.push_back(std::move(grid));
    samples_.insert(samples_.end(), state_grids_.back().begin(), state_grids_.back().end());
  }
  std::sort(samples_.begin(), samples_.end());
  samples_.erase(std::unique(samples_.begin(), samples_.end()), samples_.end());
}

}  // namespace tomp::ocp::detail
