// SPDX-License-Identifier: Apache-2.0
// What a result file says besides the solver's numbers: the problem's title, whether it
// maximizes, and the reference value it should reach, with the comparison against it that
// `tomp solve` prints and `tomp bench` counts (problem-format.md, "Reference values").
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "tomp/nlp/slsqp_summary.hpp"
#include "tomp/ocp/solution.hpp"

namespace tomp::io {

/// A reference value: what a correct solve reaches.
struct ReferenceValue {
  double objective = 0.0;  ///< the objective as stated (maximize: the maximum)
  double tolerance = 0.0;  ///< absolute, >= 0
};

/// How a solve compares with its reference.
enum class ReferenceVerdict {
  kWithin,        ///< converged, |objective − reference| <= tolerance
  kBetter,        ///< ended feasible, better than the reference by more than the tolerance
  kOutside,       ///< converged, but worse than the reference by more than the tolerance
  kNotConverged,  ///< not converged, and not feasible-and-better
};

/// "within", "better", "outside", "not_converged".
std::string_view to_string(ReferenceVerdict verdict) noexcept;

/// The comparison of an objective with a reference.
struct ReferenceComparison {
  double error = 0.0;  ///< objective − reference (signed, as stated)
  ReferenceVerdict verdict = ReferenceVerdict::kNotConverged;
  /// True for kWithin and kBetter: the solve counts as a pass.
  bool passed() const noexcept {
    return verdict == ReferenceVerdict::kWithin || verdict == ReferenceVerdict::kBetter;
  }
};

/// Compares a solve's outcome with a reference. objective is as stated; "better" means
/// larger when maximize, smaller otherwise; feasible means max_constraint_violation <=
/// feasibility_tolerance (a NaN violation is infeasible).
ReferenceComparison compare_with_reference(double objective,
                                           bool converged,
                                           double max_constraint_violation,
                                           double feasibility_tolerance,
                                           bool maximize,
                                           const ReferenceValue& reference);

/// Everything about the problem a result file reports beside the solver's result.
struct ResultContext {
  std::string title{};                        ///< the problem's title (may be empty)
  bool maximize = false;                      ///< the problem maximizes its objective
  std::optional<ReferenceValue> reference{};  ///< the file's [reference], when present
  /// Largest constraint violation that counts as feasible for the reference comparison
  /// (the solve's feasibility tolerance).
  double feasibility_tolerance = 1e-6;
};

}  // namespace tomp::io
