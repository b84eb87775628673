// SPDX-License-Identifier: Apache-2.0
// Size limits of problem files (issue 12): a file is untrusted input, so every count it
// gives is bounded before anything of that size is allocated. Above a limit the loader
// throws ParseError naming the key, the value and the limit. The dense QP's memory, which
// grows with the square of the NLP size, is bounded separately by the option
// max_memory_mb (tomp/ocp/size_estimate.hpp).
#pragma once

namespace tomp::loader {

/// Largest number of knots of a control (`knots`, or the length of a `grid` list), and of
/// points of a communication grid (`points`, the options `communication_points` and
/// `output_points`). Far above what a dense SLSQP can solve (a few thousand variables);
/// the bound keeps a typo such as knots = 1e9 from allocating gigabytes before the size
/// estimate runs.
inline constexpr long kMaxGridPoints = 100000;

/// Largest refinement factor of the a-posteriori check (option check_refinement).
inline constexpr long kMaxCheckRefinement = 1000;

}  // namespace tomp::loader
