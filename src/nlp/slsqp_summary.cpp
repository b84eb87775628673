// SPDX-License-Identifier: Apache-2.0
// Status names and the text reports of SlsqpSummary.
#include "tomp/nlp/slsqp_summary.hpp"

#include <fmt/format.h>

namespace tomp::nlp {

std::string_view to_string(SlsqpStatus status) noexcept {
  switch (status) {
    case SlsqpStatus::kNotStarted:
      return "NotStarted";
    case SlsqpStatus::kRunning:
      return "Running";
    case SlsqpStatus::kConverged:
      return "Converged";
    case SlsqpStatus::kIterationLimit:
      return "IterationLimit";
    case SlsqpStatus::kLineSearchFailed:
      return "LineSearchFailed";
    case SlsqpStatus::kInfeasible:
      return "Infeasible";
    case SlsqpStatus::kQpIterationLimit:
      return "QpIterationLimit";
    case SlsqpStatus::kSingularHessian:
      return "SingularHessian";
    case SlsqpStatus::kSingularEqualities:
      return "SingularEqualities";
    case SlsqpStatus::kRankDeficient:
      return "RankDeficient";
    case SlsqpStatus::kNumericalError:
      return "NumericalError";
    case SlsqpStatus::kNonFiniteStart:
      return "NonFiniteStart";
    case SlsqpStatus::kNonFiniteGradient:
      return "NonFiniteGradient";
    case SlsqpStatus::kInterrupted:
      return "Interrupted";
    case SlsqpStatus::kUnbounded:
      return "Unbounded";
  }
  return "Unknown";
}

std::string SlsqpSummary::brief_report() const {
  return fmt::format(
      "SLSQP {}: f = {:.10g}, max violation = {:.3g}, KKT = {:.3g}, {} iterations, {} f/c and "
      "{} gradient evaluations",
      to_string(status),
      objective,
      max_constraint_violation,
      kkt_measure,
      iterations,
      function_evaluations,
      gradient_evaluations);
}

std::string SlsqpSummary::full_report() const {
  std::string out;
  out += "SLSQP summary\n";
  out += fmt::format("  status                    {}\n", to_string(status));
  out += fmt::format("  message                   {}\n", message);
  out += fmt::format("  objective                 {:.12g}\n", objective);
  out += fmt::format("  max constraint violation  {:.3e}\n", max_constraint_violation);
  out += fmt::format("  KKT measure               {:.3e}\n", kkt_measure);
  out += fmt::format("  iterations                {}\n", iterations);
  out += fmt::format("  f/c evaluations           {}\n", function_evaluations);
  out += fmt::format("  gradient evaluations      {}\n", gradient_evaluations);
  if (finite_difference_evaluations > 0)
    out += fmt::format("  finite-difference f/c     {}\n", finite_difference_evaluations);
  out += fmt::format("  Hessian resets            {}\n", hessian_resets);
  if (second_order_corrections > 0)
    out += fmt::format("  second-order corrections  {}\n", second_order_corrections);
  if (elastic_iterations > 0)
    out += fmt::format("  elastic QP iterations     {}\n", elastic_iterations);
  if (violation_probes > 0)
    out += fmt::format("  violation probes          {}\n", violation_probes);
  if (restorations > 0) out += fmt::format("  restorations              {}\n", restorations);
  out += fmt::format("  wall time                 {:.6f} s\n", wall_seconds);
  if (start_point_clipped) out += "  warning                   x0 was clipped into the bounds\n";
  out += "  x                        ";
  for (Eigen::Index i = 0; i < x.size(); ++i) out += fmt::format(" {:.10g}", x(i));
  out += "\n  multipliers              ";
  for (Eigen::Index i = 0; i < multipliers.size(); ++i)
    out += fmt::format(" {:.6g}", multipliers(i));
  out += "\n";
  return out;
}

}  // namespace tomp::nlp
