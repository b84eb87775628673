// SPDX-License-Identifier: Apache-2.0
// The comparison with a reference value.
#include "tomp/io/result_context.hpp"

#include <cmath>

namespace tomp::io {

std::string_view to_string(ReferenceVerdict verdict) noexcept {
  switch (verdict) {
    case ReferenceVerdict::kWithin:
      return "within";
    case ReferenceVerdict::kBetter:
      return "better";
    case ReferenceVerdict::kOutside:
      return "outside";
    case ReferenceVerdict::kNotConverged:
      return "not_converged";
  }
  return "unknown";
}

ReferenceComparison compare_with_reference(double objective,
                                           bool converged,
                                           double max_constraint_violation,
                                           double feasibility_tolerance,
                                           bool maximize,
                                           const ReferenceValue& reference) {
  ReferenceComparison result;
  result.error = objective - reference.objective;
  // Written so that NaN objectives or violations never compare as good.
  const bool feasible = max_constraint_violation <= feasibility_tolerance;
  const double improvement = maximize ? result.error : -result.error;
  if (feasible && improvement > reference.tolerance) {
    result.verdict = ReferenceVerdict::kBetter;
  } else if (!converged) {
    result.verdict = ReferenceVerdict::kNotConverged;
  } else if (std::abs(result.error) <= reference.tolerance) {
    result.verdict = ReferenceVerdict::kWithin;
  } else {
    result.verdict = ReferenceVerdict::kOutside;
  }
  return result;
}

}  // namespace tomp::io
