// SPDX-License-Identifier: Apache-2.0
// Detection of the time parameters and the trust box on them (time_step.hpp).
#include "time_step.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <vector>

namespace tomp::ocp::detail {

namespace {

/// The free times of the problem (initial, final, events) at parameters p.
std::vector<double> free_times(const Problem& problem, const ModelVector<double>& p) {
  std::vector<double> times;
  auto add = [&](const TimeDefinition& time) {
    if (time.is_free()) times.push_back(time.function.real(p));
  };
  add(problem.initial_time());
  add(problem.final_time());
  for (const auto& event : problem.events()) add(event);
  return times;
}

/// True when changing parameter k of p changes a free time (or a time cannot be evaluated).
bool moves_a_time(const Problem& problem, ModelVector<double> p, Eigen::Index k) {
  try {
    const auto nominal = free_times(problem, p);
    const double base = p[k];
    const double h = 1e-4 * std::max(1.0, std::abs(base));
    for (const double delta : {h, -h}) {
      p[k] = base + delta;
      if (free_times(problem, p) != nominal) return true;
    }
    return false;
  } catch (const std::exception&) {
    return true;  // conservative: the time depends on p in a way we cannot probe
  }
}

}  // namespace

TimeStepBound time_step_bound(const Transcription& tr,
                              const SolveOptions& options,
                              const Eigen::VectorXd& x0) {
  TimeStepBound bound;
  const Problem& problem = tr.problem();
  const auto num_parameters = static_cast<Eigen::Index>(problem.parameters().size());
  if (!(options.time_step_ratio > 0.0) || num_parameters == 0) return bound;
  const Eigen::Index offset = tr.parameter_offset();
  ModelVector<double> p("parameters", num_parameters);
  for (Eigen::Index k = 0; k < num_parameters; ++k) p[k] = x0[offset + k] * tr.scale()[offset + k];
  bound.ratio.setConstant(tr.num_variables(), std::numeric_limits<double>::infinity());
  bound.floor = x0.cwiseAbs().cwiseMax(1.0) * 1e-2;
  bool any = false;
  for (Eigen::Index k = 0; k < num_parameters; ++k) {
    if (moves_a_time(problem, p, k)) {
      bound.ratio[offset + k] = options.time_step_ratio;
      any = true;
    }
  }
  if (!any) bound = {};
  return bound;
}

}  // namespace tomp::ocp::detail
