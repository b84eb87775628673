// SPDX-License-Identifier: Apache-2.0
// Validation of SlsqpOptions: every bad field is reported at once.
#include "tomp/nlp/slsqp_options.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>

#include "tomp/error.hpp"

namespace tomp::nlp {

std::vector<std::string> SlsqpOptions::validation_errors() const {
  std::vector<std::string> errors;
  auto positive = [&errors](const char* name, double value) {
    if (!(value > 0.0) || !std::isfinite(value))
      errors.push_back(fmt::format("{}: {}, expected a finite value > 0", name, value));
  };
  auto open_unit = [&errors](const char* name, double value) {
    if (!(value > 0.0 && value < 1.0))
      errors.push_back(fmt::format("{}: {}, expected a value in (0, 1)", name, value));
  };
  positive("accuracy", accuracy);
  positive("feasibility_tolerance", feasibility_tolerance);
  positive("kkt_tolerance", kkt_tolerance);
  positive("finite_difference_step", finite_difference_step);
  positive("dependency_tolerance", dependency_tolerance);
  positive("elastic_penalty", elastic_penalty);
  positive("divergence_limit", divergence_limit);
  open_unit("min_nonfinite_step", min_nonfinite_step);
  if (!(max_elastic_penalty >= elastic_penalty) || !std::isfinite(max_elastic_penalty))
    errors.push_back(
        fmt::format("max_elastic_penalty: {}, expected a finite value >= "
                    "elastic_penalty ({})",
                    max_elastic_penalty,
                    elastic_penalty));
  open_unit("armijo_factor", armijo_factor);
  open_unit("min_step_reduction", min_step_reduction);
  open_unit("nonfinite_step_reduction", nonfinite_step_reduction);
  for (Eigen::Index i = 0; i < step_bound_ratio.size(); ++i) {
    if (!(step_bound_ratio(i) > 0.0))
      errors.push_back(fmt::format(
          "step_bound_ratio[{}]: {}, expected > 0 (+inf: no bound)", i, step_bound_ratio(i)));
  }
  for (Eigen::Index i = 0; i < step_bound_floor.size(); ++i) {
    if (!(step_bound_floor(i) > 0.0) || !std::isfinite(step_bound_floor(i)))
      errors.push_back(fmt::format(
          "step_bound_floor[{}]: {}, expected a finite value > 0", i, step_bound_floor(i)));
  }
  if (step_bound_floor.size() != 0 && step_bound_floor.size() != step_bound_ratio.size())
    errors.push_back(
        fmt::format("step_bound_floor: {} entries, expected {} (as step_bound_ratio) or none",
                    step_bound_floor.size(),
                    step_bound_ratio.size()));
  if (max_iterations < 1)
    errors.push_back(fmt::format("max_iterations: {}, expected >= 1", max_iterations));
  if (max_line_search_trials < 1)
    errors.push_back(
        fmt::format("max_line_search_trials: {}, expected >= 1", max_line_search_trials));
  if (max_second_order_corrections < 1)
    errors.push_back(fmt::format("max_second_order_corrections: {}, expected >= 1",
                                 max_second_order_corrections));
  if (max_restorations < 0)
    errors.push_back(fmt::format("max_restorations: {}, expected >= 0", max_restorations));
  if (max_hessian_resets < 1)
    errors.push_back(fmt::format("max_hessian_resets: {}, expected >= 1", max_hessian_resets));
  if (nnls_max_iterations < 0)
    errors.push_back(
        fmt::format("nnls_max_iterations: {}, expected >= 0 (0 = automatic)", nnls_max_iterations));
  return errors;
}

void SlsqpOptions::validate() const {
  const auto errors = validation_errors();
  if (errors.empty()) return;
  std::string message = "invalid SlsqpOptions: ";
  for (std::size_t i = 0; i < errors.size(); ++i) {
    if (i > 0) message += "; ";
    message += errors[i];
  }
  throw InvalidArgument(message);
}

const char* step_marker(bool inconsistent_linearization, bool restoration) noexcept {
  if (restoration) return " restoration";
  return inconsistent_linearization ? " elastic" : "";
}

std::string feasibility_counts(int elastic_iterations, int restorations) {
  std::vector<std::string> parts;
  if (elastic_iterations > 0) parts.push_back(fmt::format("{} elastic", elastic_iterations));
  if (restorations > 0) {
    parts.push_back(fmt::format("{} restoration{}", restorations, restorations > 1 ? "s" : ""));
  }
  return parts.empty() ? std::string() : fmt::format(" ({})", fmt::join(parts, ", "));
}

}  // namespace tomp::nlp
