// SPDX-License-Identifier: Apache-2.0
// Runs a loaded problem file through the library's own drivers (ocp::solve for optimal
// control, nlp::minimize for static NLPs) with the iteration log, and reduces the outcome to
// what every command prints: status, objective as stated, counts, time.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>
#include <variant>

#include "tomp/io/result_context.hpp"
#include "tomp/loader/problem_file.hpp"
#include "tomp/nlp/solver.hpp"
#include "tomp/ocp/solution.hpp"

namespace tomp::cli {

/// The outcome of one solve.
struct RunResult {
  std::variant<ocp::Solution, nlp::SolverSummary> result;
  ocp::SolveStatus status = ocp::SolveStatus::kNumericalError;  ///< in the contract's terms
  double objective = 0.0;                                       ///< as stated by the file
  double max_constraint_violation = 0.0;
  int iterations = 0;
  double seconds = 0.0;

  bool converged() const { return status == ocp::SolveStatus::kConverged; }
};

/// Solves the file. When log is not null, one line per SLSQP iteration goes there (iteration,
/// objective as stated, sum of the constraint violations, step length, KKT measure, time).
/// Throws what the drivers throw for an invalid problem (InvalidArgument).
RunResult run(const loader::ProblemFile& file, std::ostream* log);

/// A callback for each accepted iterate: iteration, objective as stated, the NLP vector x
/// (physical units; for an NLP the variables in file order). Used for --checkpoint.
using IterateSink = std::function<void(int, double, const Eigen::VectorXd&)>;

/// As run(file, log), and after every iteration passes the iterate to `sink` (when set).
RunResult run(const loader::ProblemFile& file, std::ostream* log, const IterateSink& sink);

/// The file's title, sense, reference and feasibility tolerance, for results and reports.
io::ResultContext context_of(const loader::ProblemFile& file);

/// A phrase for a verdict in reports: "within tolerance", "better than the reference",
/// "outside the tolerance", "not converged".
std::string_view verdict_text(io::ReferenceVerdict verdict);

/// The summary printed after a solve: the Solution's full report (with the a-posteriori check)
/// or the NLP's, then the comparison with the reference when the file has one.
std::string summary_of(const loader::ProblemFile& file, const RunResult& run);

}  // namespace tomp::cli
