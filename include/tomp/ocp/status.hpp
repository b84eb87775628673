// SPDX-License-Identifier: Apache-2.0
// The one mapping from the NLP solvers' termination statuses (SLSQP's detailed ones and the
// backend-neutral nlp::SolverStatus) to SolveStatus, shared by ocp::solve, the result writers
// in io and the tomp command line.
#pragma once

#include "tomp/nlp/slsqp_summary.hpp"
#include "tomp/nlp/solver.hpp"
#include "tomp/ocp/solution.hpp"

namespace tomp::ocp {

/// The SolveStatus of an SLSQP outcome: the QP failures (NNLS iteration limit, singular E,
/// singular or rank-deficient equalities) are kSubproblemFailed, the non-finite outcomes
/// (and the never-final kNotStarted/kRunning) kNumericalError, kInterrupted and kUnbounded
/// keep their names. The switch has no default, so that a new SLSQP status is a -Wswitch
/// warning (an error with TOMP_WERROR) in the one place that must decide its meaning.
/// (The map is nlp::status_of(SlsqpStatus), followed by the one below.)
SolveStatus solve_status_of(nlp::SlsqpStatus status) noexcept;

/// The SolveStatus of a backend-neutral NLP status: the same value (the two enums list the
/// same outcomes; ocp keeps its own type so that its names stay in ocp's to_string).
SolveStatus solve_status_of(nlp::SolverStatus status) noexcept;

}  // namespace tomp::ocp
