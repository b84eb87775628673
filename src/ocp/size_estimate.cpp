// SPDX-License-Identifier: Apache-2.0
// The NLP size of a transcribed problem and the estimate of SLSQP's dense workspace (the
// formula and its sources in tomp/ocp/size_estimate.hpp).
#include "tomp/ocp/size_estimate.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "tomp/error.hpp"
#include "tomp/ocp/options.hpp"
#include "tomp/ocp/problem.hpp"
#include "transcription.hpp"

namespace tomp::ocp {

std::string SizeEstimate::describe() const {
  return fmt::format(
      "n = {} variables, {} equality and {} inequality rows, {} finite bounds: about {:.0f} MB",
      variables,
      equalities,
      inequalities,
      bounds,
      megabytes());
}

SizeEstimate estimate_dense_workspace(int n, int meq, int min, int bounds) {
  // In double: the products overflow int long before the limit matters.
  const double n1 = static_cast<double>(n) + 1.0;
  const double m = static_cast<double>(meq) + static_cast<double>(min);
  const double mg = static_cast<double>(min) + static_cast<double>(bounds) + 2.0;
  const double doubles = 6.0 * mg * (n1 + 1.0)                  // G and its copies
                         + 6.0 * n1 * n1                        // E, L D L', QRs
                         + 4.0 * m * static_cast<double>(n)     // Jacobians
                         + 3.0 * static_cast<double>(meq) * n1  // C', its QR
                         + 40.0 * (n1 + m + mg);                // vectors
  SizeEstimate estimate;
  estimate.variables = n;
  estimate.equalities = meq;
  estimate.inequalities = min;
  estimate.bounds = bounds;
  estimate.bytes = doubles * static_cast<double>(sizeof(double));
  return estimate;
}

SizeEstimate estimate_size(const Problem& problem, const SolveOptions& options) {
  SolveOptions unlimited = options;
  unlimited.max_memory_mb = std::numeric_limits<double>::infinity();
  const detail::Transcription tr(problem, unlimited);
  return detail::estimate_size(tr);
}

void check_size(const SizeEstimate& estimate, double max_memory_mb) {
  if (!(estimate.megabytes() > max_memory_mb)) return;
  throw InvalidArgument(fmt::format(
      "problem too large for the dense SLSQP: {}, above max_memory_mb = {} (the workspace "
      "grows with (m + 2n) x n; use fewer knots or communication points, or raise "
      "max_memory_mb if the machine has the memory and the time: each iteration costs "
      "O(n^3))",
      estimate.describe(),
      max_memory_mb));
}

namespace detail {

SizeEstimate estimate_size(const Transcription& tr) {
  int bounds = 0;
  for (Eigen::Index j = 0; j < tr.lower().size(); ++j) {
    if (std::isfinite(tr.lower()(j))) ++bounds;
    if (std::isfinite(tr.upper()(j))) ++bounds;
  }
  return estimate_dense_workspace(
      tr.num_variables(), tr.num_equalities(), tr.num_inequalities(), bounds);
}

}  // namespace detail

}  // namespace tomp::ocp
