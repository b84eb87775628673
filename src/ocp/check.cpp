// SPDX-License-Identifier: Apache-2.0
// The a-posteriori check (see check.hpp): one ConstraintCheck per path constraint and per
// bounded state, with the stretches of the fine grid on which each is violated.
#include "check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "simulator.hpp"

namespace tomp::ocp::detail {

namespace {

/// Collects the samples of one constraint in time order: the worst point and the runs of
/// violating samples.
class ConstraintTracker {
 public:
  explicit ConstraintTracker(ConstraintCheck& check) : check_(check) {}

  void add(double time, double value) {
    const double below = check_.lower - value;
    const double above = value - check_.upper;
    const double excess = std::max(below, above);  // > 0: violated; else minus the margin
    if (!(excess <= best_excess_)) {               // also takes the first sample and a NaN value
      best_excess_ = excess;
      check_.worst_time = time;
      check_.worst_value = value;
      check_.worst_bound = below > above ? check_.lower : check_.upper;
    }
    const double violation =
        std::isnan(excess) ? std::numeric_limits<double>::infinity() : std::max(0.0, excess);
    check_.worst_violation = std::max(check_.worst_violation, violation);
    if (violation > 0.0) {
      if (!open_) {
        check_.regions.push_back({.begin_time = time, .worst_time = time});
        open_ = true;
      }
      auto& region = check_.regions.back();
      region.end_time = time;
      if (violation > region.worst_violation) {
        region.worst_violation = violation;
        region.worst_time = time;
      }
    } else {
      open_ = false;
    }
  }

 private:
  ConstraintCheck& check_;
  double best_excess_ = -std::numeric_limits<double>::infinity();
  bool open_ = false;
};

double max_violation(const Eigen::VectorXd& c, int num_equalities) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    worst = std::max(worst, i < num_equalities ? std::abs(c[i]) : std::max(0.0, -c[i]));
  }
  return worst;
}

}  // namespace

SolutionCheck check_solution(const Problem& problem,
                             const Transcription& tr,
                             const SolveOptions& options,
                             const Eigen::VectorXd& physical,
                             double objective) {
  SolutionCheck check;
  check.ode_tolerance = std::max(options.ode_tolerance * 1e-2, 1e-13);
  check.refinement = options.check_refinement;
  Simulator<double> simulator(tr, options, check.ode_tolerance);
  int points = options.communication_points;
  for (const auto& path : problem.path_constraints()) {
    points = std::max(points, path.options.points);
  }
  const auto samples = uniform_points((points - 1) * options.check_refinement + 1);
  const auto status = simulator.run(physical, nullptr, samples);
  if (!status.ok) {
    return check;
  }
  check.done = true;
  check.grid_points = static_cast<int>(samples.size());

  // One entry per path constraint, then per bounded state; filled sample by sample.
  const auto& paths = problem.path_constraints();
  const auto& states = problem.states();
  std::vector<int> bounded;
  for (const auto& path : paths) {
    check.constraints.push_back({.name = path.name,
                                 .lower = path.options.lower,
                                 .upper = path.options.upper,
                                 .regions = {}});
  }
  for (std::size_t i = 0; i < states.size(); ++i) {
    const auto& opt = states[i].options;
    if (std::isfinite(opt.lower) || std::isfinite(opt.upper)) {
      bounded.push_back(static_cast<int>(i));
      check.constraints.push_back({.name = states[i].name + " bounds",
                                   .state_bound = true,
                                   .lower = opt.lower,
                                   .upper = opt.upper,
                                   .regions = {}});
    }
  }
  std::vector<ConstraintTracker> trackers;
  for (auto& entry : check.constraints) trackers.emplace_back(entry);
  for (std::size_t j = 0; j < samples.size(); ++j) {
    const Eigen::VectorXd y = simulator.extra_state(static_cast<int>(j));
    const double s = samples[j];
    const double t = simulator.time_at(s);
    for (std::size_t p = 0; p < paths.size(); ++p) {
      trackers[p].add(t, simulator.path_value(static_cast<int>(p), s, y));
    }
    for (std::size_t k = 0; k < bounded.size(); ++k) {
      trackers[paths.size() + k].add(t, y[bounded[k]]);
    }
  }

  // The single worst entry (path constraints compared after their scale, as the NLP does).
  check.max_path_violation = 0.0;
  for (std::size_t k = 0; k < check.constraints.size(); ++k) {
    const auto& entry = check.constraints[k];
    const double scaled =
        k < paths.size() ? entry.worst_violation / paths[k].options.scale : entry.worst_violation;
    if (scaled > check.max_path_violation) {
      check.max_path_violation = scaled;
      check.worst_constraint = entry.name;
      check.worst_time = entry.worst_time;
    }
  }

  Eigen::VectorXd c;
  simulator.constraints(c);
  check.max_constraint_violation = max_violation(c, tr.num_equalities());
  const double checked = problem.maximize() ? -simulator.objective() : simulator.objective();
  check.objective_drift = std::abs(checked - objective);
  return check;
}

}  // namespace tomp::ocp::detail
