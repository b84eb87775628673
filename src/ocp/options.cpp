// SPDX-License-Identifier: Apache-2.0
// Validation and names of the optimal-control solve options.
#include "tomp/ocp/options.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <vector>

#include "tomp/error.hpp"
#include "validation.hpp"

namespace tomp::ocp {

const char* to_string(GradientMethod method) {
  switch (method) {
    case GradientMethod::kExact:
      return "exact";
    case GradientMethod::kForward:
      return "forward";
    case GradientMethod::kCentral:
      return "central";
    case GradientMethod::kAutomatic:
      return "automatic";
  }
  return "unknown";
}

GradientMethod parse_gradient_method(std::string_view name) {
  for (const GradientMethod candidate : {GradientMethod::kExact,
                                         GradientMethod::kForward,
                                         GradientMethod::kCentral,
                                         GradientMethod::kAutomatic}) {
    if (name == to_string(candidate)) return candidate;
  }
  throw InvalidArgument(fmt::format(
      R"(unknown gradient method '{}': expected one of "exact", "forward", "central", "automatic")",
      name));
}

const char* to_string(TranscriptionMethod method) {
  switch (method) {
    case TranscriptionMethod::kSingle:
      return "single";
    case TranscriptionMethod::kMultiple:
      return "multiple";
  }
  return "unknown";
}

TranscriptionMethod parse_transcription_method(std::string_view name) {
  for (const TranscriptionMethod candidate :
       {TranscriptionMethod::kSingle, TranscriptionMethod::kMultiple}) {
    if (name == to_string(candidate)) return candidate;
  }
  throw InvalidArgument(
      fmt::format(R"(unknown transcription '{}': expected one of "single", "multiple")", name));
}

void SolveOptions::validate() const {
  std::vector<std::string> problems;
  auto positive = [&](const char* name, double value) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      problems.push_back(fmt::format("{} = {} must be positive and finite", name, value));
    }
  };
  positive("tolerance", tolerance);
  if (!(ode_tolerance > 0.0 && ode_tolerance < 1.0)) {
    // rtol = atol = ode_tolerance; a relative tolerance of 1 or more controls nothing.
    problems.push_back(fmt::format("ode_tolerance = {} must be in (0, 1)", ode_tolerance));
  }
  positive("rk4_step", rk4_step);
  positive("integral_tolerance", integral_tolerance);
  positive("kkt_tolerance", kkt_tolerance);
  positive("feasibility_tolerance", feasibility_tolerance);
  if (!(time_step_ratio >= 0.0) || !std::isfinite(time_step_ratio)) {
    problems.push_back(fmt::format(
        "time_step_ratio = {} must be finite and at least 0 (0: no bound)", time_step_ratio));
  }
  if (!nlp::is_available(nlp_solver)) {
    problems.push_back(fmt::format("nlp_solver = {} is not available in this build of tomp",
                                   nlp::to_string(nlp_solver)));
  }
  if (rk4_step > 1.0) {
    problems.push_back(fmt::format("rk4_step = {} must not exceed 1 (normalized time)", rk4_step));
  }
  if (max_iterations < 0) {
    problems.push_back(
        fmt::format("max_iterations = {} must be at least 0 (0: automatic)", max_iterations));
  }
  if (max_ode_steps < 1) {
    problems.push_back(fmt::format("max_ode_steps = {} must be at least 1", max_ode_steps));
  }
  if (ode::order_of(integrator) == 0) {
    problems.push_back(
        fmt::format("integrator = {} is not an ode::Method (rk4, rkf45, dopri5, "
                    "dop853)",
                    static_cast<int>(integrator)));
  } else if (integrator == ode::Method::kRk4 && rk4_step > 0.0 && max_ode_steps >= 1 &&
             1.0 / rk4_step > static_cast<double>(max_ode_steps)) {
    // RK4 steps through [0, 1] in at least 1 / rk4_step steps; more than the budget can
    // never succeed (and 1 / 1e-21 does not even fit the step counter).
    problems.push_back(
        fmt::format("rk4_step = {} needs about {:.3g} steps per simulation, more "
                    "than max_ode_steps = {}: raise rk4_step or max_ode_steps",
                    rk4_step,
                    1.0 / rk4_step,
                    max_ode_steps));
  }
  if (std::string(to_string(gradients)) == "unknown") {
    problems.push_back(
        fmt::format("gradients = {} is not a GradientMethod (exact, forward, central, automatic)",
                    static_cast<int>(gradients)));
  }
  if (std::string(to_string(transcription)) == "unknown") {
    problems.push_back(
        fmt::format("transcription = {} is not a TranscriptionMethod (single, multiple)",
                    static_cast<int>(transcription)));
  }
  if (shooting_segments < 0) {
    problems.push_back(
        fmt::format("shooting_segments = {} must be at least 0 (0: one per control interval)",
                    shooting_segments));
  }
  if (!(max_memory_mb > 0.0)) {
    problems.push_back(fmt::format("max_memory_mb = {} must be positive", max_memory_mb));
  }
  if (threads < 1 || threads > kMaxThreads) {
    problems.push_back(fmt::format("threads = {} must be in [1, {}]", threads, kMaxThreads));
  }
  if (starts < 1 || starts > kMaxStarts) {
    problems.push_back(fmt::format("starts = {} must be in [1, {}]", starts, kMaxStarts));
  }
  if (communication_points < 2) {
    problems.push_back(
        fmt::format("communication_points = {} must be at least 2", communication_points));
  }
  if (output_points < 2) {
    problems.push_back(fmt::format("output_points = {} must be at least 2", output_points));
  }
  if (check_refinement < 1) {
    problems.push_back(fmt::format("check_refinement = {} must be at least 1", check_refinement));
  }
  detail::throw_if_any("invalid solve options", problems);
}

}  // namespace tomp::ocp
