// SPDX-License-Identifier: Apache-2.0
// The NLP backend interface: one problem description (nlp::NlpProblem), one set of options,
// one backend-neutral result, and a choice of solver behind them. SLSQP (ours, dense, the
// default) and IPOPT (sparse interior point, through an adapter) are the implementations:
//
//     tomp::nlp::SolverOptions options{.solver = tomp::nlp::NlpSolver::kIpopt};
//     options.common.accuracy = 1e-8;
//     const auto solver = tomp::nlp::make_solver(options);
//     const tomp::nlp::SolverSummary summary = solver->solve(problem, x0);
//     if (summary.converged()) use(summary.x);
//
// Statuses mean the same whichever backend produced them: "converged" only when the backend's
// optimality test passed and tomp's own KKT check (SLSQP's measure, with the backend's
// multipliers) and feasibility check pass at the final point (SolverStatus; docs/nlp.md has
// each backend's map).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tomp/nlp/problem.hpp"
#include "tomp/nlp/slsqp_options.hpp"
#include "tomp/nlp/slsqp_summary.hpp"

namespace tomp::nlp {

/// The NLP backends.
enum class NlpSolver {
  kSlsqp,  ///< Kraft's SLSQP, ours (dense; tomp::nlp::Slsqp)
  kIpopt,  ///< IPOPT (interior point, sparse Jacobian, exact or limited-memory Hessian)
};

/// The name as written in problem files and options: "slsqp", "ipopt".
std::string_view to_string(NlpSolver solver) noexcept;

/// The solver with the given name ("slsqp" or "ipopt", exactly). Throws tomp::InvalidArgument
/// naming the unknown text and listing the valid names.
NlpSolver parse_nlp_solver(std::string_view name);

/// True when the backend was compiled into this build of tomp (IPOPT is optional at build
/// time: CMake option TOMP_WITH_IPOPT).
bool is_available(NlpSolver solver) noexcept;

/// Why a solve stopped, the same for every backend (ocp::SolveStatus has the same values).
enum class SolverStatus {
  kConverged,       ///< the backend's optimality test passed and the point is feasible
  kIterationLimit,  ///< max_iterations (or a backend's time limit) reached
  /// No further progress at a point that fails the optimality test (SLSQP: no descent
  /// direction after Hessian resets; IPOPT: only its "acceptable" tolerances were met, the
  /// step became too small, or its restoration phase failed).
  kLineSearchFailed,
  /// A local minimum of the constraint violation above the feasibility tolerance (SLSQP's
  /// elastic QP, IPOPT's Infeasible_Problem_Detected).
  kInfeasible,
  kNumericalError,    ///< NaN/Inf in f, c or the derivatives where they were needed
  kInterrupted,       ///< the callback asked to stop; x is the last accepted iterate
  kUnbounded,         ///< the iterates diverge while the objective keeps decreasing
  kSubproblemFailed,  ///< the step computation failed (SLSQP's QP, IPOPT's linear system)
};

/// "converged", "iteration_limit", "line_search_failed", "infeasible", "numerical_error",
/// "interrupted", "unbounded", "subproblem_failed" (the names of ocp::SolveStatus).
std::string_view to_string(SolverStatus status) noexcept;

/// The status with the given name (one of the names above, exactly). Throws
/// tomp::InvalidArgument naming the unknown text.
SolverStatus parse_solver_status(std::string_view name);

/// The backend-neutral meaning of an SLSQP status: the QP failures are kSubproblemFailed, the
/// non-finite outcomes (and the never-final kNotStarted, kRunning) kNumericalError.
SolverStatus status_of(SlsqpStatus status) noexcept;

/// IPOPT's own settings, beyond the common fields it shares with SLSQP
/// (SolverOptions::common: accuracy -> tol, max_iterations -> max_iter, and the tolerances;
/// ocp::SolveOptions maps its tolerance and max_iterations onto those). Ignored by SLSQP.
/// The Hessian of the Lagrangian IPOPT uses.
enum class IpoptHessian {
  /// The problem's JacobianStructure::hessian (IPOPT's hessian_approximation = exact) when it
  /// gives one; otherwise the limited-memory approximation.
  kExact,
  /// IPOPT's limited-memory quasi-Newton approximation (hessian_approximation =
  /// limited-memory), whatever the problem gives.
  kLimitedMemory,
};

/// The name as written in problem files: "exact", "limited_memory".
std::string_view to_string(IpoptHessian hessian) noexcept;

/// The choice with the given name ("exact" or "limited_memory", exactly). Throws
/// tomp::InvalidArgument naming the unknown text.
IpoptHessian parse_ipopt_hessian(std::string_view name);

struct IpoptOptions {
  /// IPOPT's print_level, 0..12. 0 (the default) silences IPOPT's own output: the iteration
  /// log is tomp's, through the callback, the same for every backend.
  int print_level = 0;
  /// The Hessian: the problem's exact one when it has one (ocp::solve gives one with exact
  /// gradients), or IPOPT's limited-memory approximation. Exact by default: on the files of
  /// tests/data it converges where the approximation stopped at the iteration limit (S8, S11,
  /// S13) and takes fewer iterations; the approximation is cheaper per iteration and may be
  /// faster where it converges (docs/nlp.md, "The exact Hessian").
  /// Problem files: ipopt_hessian = "exact" | "limited_memory".
  IpoptHessian hessian = IpoptHessian::kExact;
  /// Pairs of steps the limited-memory Hessian keeps (limited_memory_max_history), >= 1;
  /// IPOPT's default 6. More pairs cost O(pairs x n) per iteration and may save iterations on
  /// problems whose curvature the few last steps miss.
  int limited_memory_history = 6;
  /// MUMPS's workspace beyond its estimate, in percent (mumps_mem_percent), >= 0. IPOPT's
  /// default 1000 has MUMPS allocate 11x its estimate at each factorization, whose page
  /// faults cost 20-30% of a small solve (bench/ocp_transcriptions, the brachistochrone with
  /// multiple shooting: 69 -> 51 ms); when MUMPS runs out, IPOPT raises this and refactorizes.
  int mumps_mem_percent = 50;
  /// MUMPS's permutation and scaling of the KKT matrix (mumps_permuting_scaling): 0 none,
  /// 1..4 column permutations only, 5 and 6 a weighted matching with scaling (MC64), 7
  /// MUMPS's automatic choice (IPOPT's default; it took 5 on R2a's KKT matrices), or -1 (the
  /// default): 0 for ocp::solve's multiple shooting, 7 otherwise. Why: on multiple
  /// shooting's banded KKT matrices with IPOPT's regularization of dependent continuity
  /// rows, the matching's scaling made MUMPS report "singular" at R2a's rest guess
  /// (restoration failed at iteration 1; with 0: converged in 12) and, at 400 segments of the
  /// quadrotor, one negative eigenvalue too many, refactorized five times (with 0: 1.7x
  /// faster, linear growth); on a dense Jacobian whose row vanishes at an infeasible
  /// stationary point the scaling finds the infeasibility in 59 iterations, 240 without.
  /// docs/nlp.md, "MUMPS's scaling".
  int mumps_permuting_scaling = -1;
  /// IPOPT's linear_solver ("mumps" is the one Debian's coinor-libipopt builds with).
  std::string linear_solver = "mumps";
  /// IPOPT's mu_strategy: "monotone" (IPOPT's default) or "adaptive".
  std::string mu_strategy = "monotone";
  /// Continuations, >= 0, when IPOPT stops at a point it deems optimal (Solve_Succeeded or
  /// Solved_To_Acceptable_Level) that fails tomp's KKT or feasibility check: IPOPT runs again
  /// from that point with its multipliers (warm start), a smaller barrier parameter and
  /// tolerances tightened by at least 100x, within the iterations left. Why: near active
  /// bounds IPOPT's complementarity d z ~ mu is small while tomp's projected gradient sees
  /// min(d, z) ~ sqrt(mu) (Manutec r3: 3e-4 against 1e-4). The status is converged only when
  /// tomp's check passes; the iterations of every run count (docs/nlp.md).
  int continuations = 2;
  /// Further IPOPT options by name, applied after everything else (they override the mapped
  /// ones). A name or value IPOPT rejects makes the solve throw tomp::InvalidArgument.
  std::vector<std::pair<std::string, std::string>> string_options{};
  std::vector<std::pair<std::string, double>> numeric_options{};  ///< as string_options
  std::vector<std::pair<std::string, int>> integer_options{};     ///< as string_options
};

/// Options of a solve through the interface.
struct SolverOptions {
  NlpSolver solver = NlpSolver::kSlsqp;  ///< the backend
  /// The fields every backend reads, and SLSQP's own. IPOPT reads: accuracy (→ tol, its
  /// scaled overall optimality error), max_iterations (→ max_iter), feasibility_tolerance
  /// (→ constr_viol_tol, the same absolute max norm of the violation), kkt_tolerance (→
  /// dual_inf_tol and compl_inf_tol, absolute), the finite-difference fields when the problem
  /// has no gradients, divergence_limit (→ diverging_iterates_tol) and callback. SLSQP reads
  /// them all (SlsqpOptions).
  SlsqpOptions common{};
  IpoptOptions ipopt{};  ///< IPOPT's own settings
};

/// The result of a solve, the same for every backend. Never-filled numbers are NaN or -1.
struct SolverSummary {
  NlpSolver solver = NlpSolver::kSlsqp;                 ///< the backend that ran
  SolverStatus status = SolverStatus::kNumericalError;  ///< termination status
  /// The backend's own status name: SLSQP's (to_string(SlsqpStatus), e.g. "LineSearchFailed")
  /// or IPOPT's ApplicationReturnStatus (e.g. "Solved_To_Acceptable_Level").
  std::string backend_status;
  std::string message;                    ///< human-readable reason of the stop
  int iterations = 0;                     ///< major iterations (SLSQP: QP solves)
  int function_evaluations = 0;           ///< f/c evaluations requested by the solver
  int gradient_evaluations = 0;           ///< gradient/Jacobian evaluations requested
  int finite_difference_evaluations = 0;  ///< extra f/c evaluations of the differences
  int hessian_resets = 0;                 ///< SLSQP: B = I resets; IPOPT: 0
  /// Iterations spent on feasibility: SLSQP's elastic-QP steps, IPOPT's restoration phase.
  int elastic_iterations = 0;
  /// SLSQP: restarts from a probe with less violation than a stationary point of the
  /// violation (SlsqpOptions::max_restorations); IPOPT: 0.
  int restorations = 0;
  double objective = std::numeric_limits<double>::quiet_NaN();  ///< f at x
  /// max_j of |c_j| (equalities) and max(0, -c_j) (inequalities) at x, computed from c(x)
  /// whatever the backend.
  double max_constraint_violation = std::numeric_limits<double>::quiet_NaN();
  /// SLSQP's KKT measure at x (SlsqpSummary::kkt_measure), computed for IPOPT too from its
  /// final multipliers, so the numbers compare across backends.
  double kkt_measure = std::numeric_limits<double>::quiet_NaN();
  double wall_seconds = std::numeric_limits<double>::quiet_NaN();  ///< the whole solve
  bool start_point_clipped = false;  ///< x0 was outside the bounds and was moved into them
  Eigen::VectorXd x;                 ///< final point
  /// Constraint multipliers r (m entries) in SLSQP's sign convention: grad f = J' r + bound
  /// terms, r_j >= 0 for an active inequality c_j >= 0 (IPOPT's lambda negated).
  Eigen::VectorXd multipliers;
  std::vector<IterationRecord> records;  ///< one record per accepted step (x null)

  /// True for SolverStatus::kConverged.
  bool converged() const noexcept { return status == SolverStatus::kConverged; }
  /// One line: backend, status, f, violation, KKT measure, counts.
  std::string brief_report() const;
};

/// The backend-neutral summary of an SLSQP summary (backend_status = SLSQP's status name).
SolverSummary summary_of(const SlsqpSummary& summary);

/// An NLP solver: solves NlpProblems from a start, reporting accepted steps to
/// options.common.callback (a returned CallbackAction::kStop ends the solve "interrupted").
class Solver {
 public:
  virtual ~Solver() = default;
  /// The backend.
  virtual NlpSolver kind() const noexcept = 0;
  /// Solves problem from x0 (n entries, clipped into the bounds), with the Jacobian's
  /// structure when known (empty: dense). Without problem.gradients and structure.gradients,
  /// derivatives are finite differences as in minimize(). Throws tomp::InvalidArgument for
  /// inconsistent dimensions, bad bounds, structure or options, and rethrows an exception
  /// thrown by the problem's callables.
  SolverSummary solve(const NlpProblem& problem,
                      const Eigen::VectorXd& x0,
                      const JacobianStructure& structure = {}) {
    return do_solve(problem, x0, structure);
  }

 private:
  virtual SolverSummary do_solve(const NlpProblem& problem,
                                 const Eigen::VectorXd& x0,
                                 const JacobianStructure& structure) = 0;
};

/// The solver selected by options.solver, with the options validated. Throws
/// tomp::InvalidArgument for bad options or a backend this build lacks (is_available()).
std::unique_ptr<Solver> make_solver(const SolverOptions& options);

}  // namespace tomp::nlp
