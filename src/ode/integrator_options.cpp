// SPDX-License-Identifier: Apache-2.0
// Validation of IntegratorOptions and the names of the ode enums.
#include "tomp/ode/integrator_options.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "tomp/error.hpp"
#include "tomp/ode/methods.hpp"

namespace tomp::ode {

namespace {

void check_tolerances(const Eigen::VectorXd& values, const char* name, int size, std::string& out) {
  if (values.size() == 0) return;
  if (size >= 0 && values.size() != size) {
    out += fmt::format("{}: size {}, expected {} (the state size); ", name, values.size(), size);
  }
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!(values[i] >= 0.0) || !std::isfinite(values[i])) {
      out += fmt::format("{}[{}] = {}: must be finite and >= 0; ", name, i, values[i]);
    }
  }
}

}  // namespace

void IntegratorOptions::validate(int size) const {
  std::string problems;
  if (!(rtol >= 0.0 && rtol < 1.0)) problems += fmt::format("rtol = {}: must be in [0, 1); ", rtol);
  if (!(atol >= 0.0) || !std::isfinite(atol)) {
    problems += fmt::format("atol = {}: must be finite and >= 0; ", atol);
  }
  check_tolerances(rtol_per_component, "rtol_per_component", size, problems);
  check_tolerances(atol_per_component, "atol_per_component", size, problems);
  if (rtol_per_component.size() == 0 && atol_per_component.size() == 0 && rtol == 0.0 &&
      atol == 0.0) {
    problems += "rtol and atol: at least one must be positive; ";
  }
  if (!(initial_step >= 0.0) || !std::isfinite(initial_step)) {
    problems += fmt::format("initial_step = {}: must be finite and >= 0; ", initial_step);
  }
  if (!(max_step > 0.0)) problems += fmt::format("max_step = {}: must be > 0; ", max_step);
  if (!(min_step >= 0.0) || !std::isfinite(min_step)) {
    problems += fmt::format("min_step = {}: must be finite and >= 0; ", min_step);
  }
  if (max_steps < 1) problems += fmt::format("max_steps = {}: must be >= 1; ", max_steps);
  if (!(fixed_step >= 0.0) || !std::isfinite(fixed_step)) {
    problems += fmt::format("fixed_step = {}: must be finite and >= 0; ", fixed_step);
  }
  if (!(safety > 0.0 && safety < 1.0)) {
    problems += fmt::format("safety = {}: must be in (0, 1); ", safety);
  }
  if (!std::isnan(min_factor) && !(min_factor > 0.0 && min_factor <= 1.0)) {
    problems += fmt::format("min_factor = {}: must be in (0, 1] or NaN; ", min_factor);
  }
  if (!std::isnan(max_factor) && !(max_factor >= 1.0 && std::isfinite(max_factor))) {
    problems += fmt::format("max_factor = {}: must be finite and >= 1, or NaN; ", max_factor);
  }
  if (!std::isnan(beta) && !(beta >= 0.0 && beta <= 0.2)) {
    problems += fmt::format("beta = {}: must be in [0, 0.2] or NaN; ", beta);
  }
  if (!problems.empty()) {
    problems.resize(problems.size() - 2);
    throw InvalidArgument("IntegratorOptions: " + problems);
  }
}

std::string_view to_string(IntegrationStatus status) noexcept {
  switch (status) {
    case IntegrationStatus::kSuccess:
      return "success";
    case IntegrationStatus::kStepSizeTooSmall:
      return "step size too small";
    case IntegrationStatus::kTooManySteps:
      return "too many steps";
    case IntegrationStatus::kNonFiniteDerivative:
      return "non-finite derivative";
  }
  return "unknown";
}

std::string_view to_string(Method method) noexcept {
  switch (method) {
    case Method::kRk4:
      return "rk4";
    case Method::kRkf45:
      return "rkf45";
    case Method::kDopri5:
      return "dopri5";
    case Method::kDop853:
      return "dop853";
  }
  return "unknown";
}

Method parse_method(std::string_view name) {
  for (const Method candidate : {Method::kRk4, Method::kRkf45, Method::kDopri5, Method::kDop853}) {
    if (name == to_string(candidate)) return candidate;
  }
  throw InvalidArgument(fmt::format(
      R"(unknown integrator '{}': expected one of "rk4", "rkf45", "dopri5", "dop853")", name));
}

std::string describe(IntegrationStatus status, double t_reached, const IntegrationStats& stats) {
  return fmt::format("{} at t = {} ({} accepted, {} rejected steps, {} evaluations)",
                     to_string(status),
                     t_reached,
                     stats.num_accepted_steps,
                     stats.num_rejected_steps,
                     stats.num_rhs_evaluations);
}

int order_of(Method method) noexcept {
  switch (method) {
    case Method::kRk4:
      return tableaus::kRk4.order;
    case Method::kRkf45:
      return tableaus::kRkf45.order;
    case Method::kDopri5:
      return tableaus::kDopri5.order;
    case Method::kDop853:
      return tableaus::kDop853.order;
  }
  return 0;
}

}  // namespace tomp::ode
