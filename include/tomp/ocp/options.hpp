// SPDX-License-Identifier: Apache-2.0
// Options of an optimal-control solve: the NLP solver, the integrator, the gradients,
// the grids and the checks done after the solve. Every field has a default; fill the
// struct with designated initializers: SolveOptions{.ode_tolerance = 1e-10}.
#pragma once

#include <algorithm>
#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "tomp/nlp/solver.hpp"
#include "tomp/ocp/iteration.hpp"
#include "tomp/ode.hpp"

namespace tomp::ocp {

/// How the gradients of the cost and the constraints are computed.
enum class GradientMethod {
  /// Exact derivatives of the discrete trajectory by forward-mode dual numbers through the
  /// integrator (the default where every model function accepts dual numbers).
  kExact,
  /// Forward differences, Kraft (1994) eqs. (2.19)–(2.21): h_j = max(δ, |x_j| δ),
  /// δ = max(√ε, tolerance / 10), on the nominal trajectory's step sequence.
  kForward,
  /// Central differences with h_j = max(δ, |x_j| δ), δ = ε^(1/3), on the nominal step sequence.
  kCentral,
  /// kExact when the problem is differentiable, else kForward.
  kAutomatic,
};

/// The name of a gradient method ("exact", "forward", "central", "automatic").
const char* to_string(GradientMethod method);

/// The gradient method named `name` (a name to_string gives); throws InvalidArgument for
/// another name.
GradientMethod parse_gradient_method(std::string_view name);

/// How the optimal-control problem becomes an NLP.
enum class TranscriptionMethod {
  /// Single shooting (Kraft 1994): the NLP variables are the control knot values, the
  /// parameters and the free initial states; one integration over [a, b].
  kSingle,
  /// Multiple shooting: the horizon is cut into segments at nodes; the states at the nodes
  /// are NLP variables too (bounded by the state bounds), each segment is integrated from
  /// its node state, and continuity conditions (equalities) join the segments. Better
  /// conditioned for unstable or long trajectories, and the states can be guessed
  /// (Problem::set_state_guess).
  kMultiple,
};

/// The name of a transcription ("single", "multiple").
const char* to_string(TranscriptionMethod method);

/// The transcription named `name` (a name to_string gives); throws InvalidArgument for
/// another name.
TranscriptionMethod parse_transcription_method(std::string_view name);

/// Communication points added to one constraint's grid (SolveOptions::extra_communication_points).
struct ExtraCommunicationPoints {
  /// A path constraint's name, or "<state> bounds" for the bounds of a state — the names of
  /// the a-posteriori check (ConstraintCheck::name).
  std::string constraint;
  /// Normalized times s = (t − a)/(b − a) in [0, 1], in any order.
  std::vector<double> points;
};

/// Options of tomp::ocp::solve.
struct SolveOptions {
  /// SLSQP accuracy (the paper's ACC): stopping tolerance of the NLP.
  double tolerance = 1e-6;
  /// SLSQP iteration limit (the paper's ITER), >= 0. 0 (the default) selects
  /// max(kAutomaticIterations, 3 n) for n NLP variables (iteration_limit()): shooting
  /// problems with many knots need more iterations than the paper's small grids.
  int max_iterations = 0;
  /// The floor of the automatic iteration limit. 500, the limit the suite's problem files
  /// set where 200 was too few (tests/data S8, S9, S13, R5); the 41-knot hanging chain S11
  /// needs 305 iterations (its quasi-Newton convergence is slow, docs/ocp.md "Scaling").
  static constexpr int kAutomaticIterations = 500;
  /// The iteration limit of a solve with n NLP variables: max_iterations, or the automatic
  /// max(kAutomaticIterations, 3 n) when it is 0.
  int iteration_limit(int num_variables) const {
    return max_iterations > 0 ? max_iterations : std::max(kAutomaticIterations, 3 * num_variables);
  }
  /// Trust box on the free times, per SLSQP iteration: every parameter on which the
  /// initial, the final or an event time depends (a free time itself, or a factor that
  /// scales one) moves by at most this fraction of max(|value|, 1% of max(1, |its starting
  /// value|)) in the NLP's scaled units (nlp::SlsqpOptions::step_bound_ratio). Without it
  /// the first full QP steps can push a horizon to ~0 (or to its lower bound), where the
  /// trajectory no longer depends on the controls and the linearized end conditions become
  /// inconsistent: the solve then ends "infeasible" at a stationary point of the violation
  /// that is not a minimum of it. The default 0.5 lets a time at most halve (or grow by half)
  /// per iteration; the box is relative, so it is inactive near a solution and does not
  /// change where the solve converges. >= 0 and finite; 0 switches it off.
  double time_step_ratio = 0.5;
  /// Scale the NLP from its first derivatives at the start (src/ocp/scaling.hpp): the
  /// objective divided by the largest magnitude of its gradient (factor in [1e-3, 1e3]),
  /// each constraint row by that of its own gradient when above 1 (factor in [1e-3, 1]),
  /// around the NLP the solver gets; the Solution and the progress records are unscaled.
  /// feasibility_tolerance keeps bounding the rows without this scaling; kkt_tolerance and
  /// tolerance are compared in the scaled objective's units. Off by default: on
  /// bench/ocp_suite it brings 24 instead of 23 of 25 problems within tolerance but takes
  /// more iterations on 5 of them (docs/ocp.md, "Scaling"). Meant for SLSQP: IPOPT scales by
  /// the gradients itself, and with this option multiple shooting hands IPOPT the dense
  /// Jacobian instead of the block-sparse one.
  bool derivative_scaling = false;
  /// SLSQP's KKT test: a stop because f or x no longer changes is "converged" only when the
  /// KKT measure is below this (nlp::SlsqpOptions::kkt_tolerance).
  double kkt_tolerance = 1e-4;
  /// Largest constraint violation of the NLP accepted at a converged point, in the units of
  /// the (scaled) constraints (nlp::SlsqpOptions::feasibility_tolerance).
  double feasibility_tolerance = 1e-6;
  /// The NLP backend (tomp/nlp/solver.hpp, docs/nlp.md): SLSQP (the default, dense) or IPOPT
  /// (interior point, limited-memory Hessian). The four fields above map onto IPOPT's tol,
  /// max_iter, dual_inf_tol/compl_inf_tol and constr_viol_tol; callback and log see the same
  /// records with either.
  nlp::NlpSolver nlp_solver = nlp::NlpSolver::kSlsqp;
  /// IPOPT's own settings (print level, limited-memory history, further IPOPT options by
  /// name; nlp::IpoptOptions), read when nlp_solver is IPOPT. Multiple shooting hands IPOPT
  /// its block-sparse Jacobian (the nonzero entries only); single shooting's is dense.
  nlp::IpoptOptions ipopt{};
  /// Integrator (DOPRI5 by default; RK4 runs with fixed steps of rk4_step in normalized time).
  ode::Method integrator = ode::Method::kDopri5;
  /// Integrator relative and absolute tolerance (rtol = atol), in (0, 1).
  double ode_tolerance = 1e-8;
  /// Step of RK4 in normalized time s ∈ [0, 1] (each control interval is stepped through
  /// in at least one step). In (0, 1], and 1 / rk4_step must not exceed max_ode_steps.
  double rk4_step = 1e-3;
  /// Maximum integrator steps per simulation.
  long max_ode_steps = 200000;
  /// Single (the default) or multiple shooting; see TranscriptionMethod.
  TranscriptionMethod transcription = TranscriptionMethod::kSingle;
  /// Multiple shooting's segments: 0 (the default) cuts the horizon at every control knot
  /// (the union of the control grids); N >= 1 gives N equal segments in normalized time
  /// (their nodes become integration breakpoints). Ignored by single shooting.
  int shooting_segments = 0;
  /// Gradient method; see GradientMethod.
  GradientMethod gradients = GradientMethod::kAutomatic;
  /// Threads for the gradients (independent finite-difference perturbations, or chunks of
  /// exact dual directions, in parallel; results are identical to the serial run). 1: serial; at
  /// most kMaxThreads. No more threads are started than there are NLP variables, and when the
  /// system refuses a thread its share runs on the calling thread. User functions must then be safe
  /// to call concurrently. An exception thrown by a user function on a worker thread is caught
  /// there and rethrown from solve() on the calling thread, as in a serial run.
  int threads = 1;
  /// Upper bound of threads.
  static constexpr int kMaxThreads = 256;
  /// Multistart. 1 (the default): one solve from the guesses (or `start`). N > 1: N solves,
  /// the first from the guesses (or `start`), the others from N - 1 points spread over the
  /// NLP variables' bounds by Latin hypercube sampling (the range cut into N - 1 strata, one
  /// point per stratum, shuffled). All knot values of one control share one draw, so each
  /// start holds a constant control (as the paper's Table I starts do), and so do all
  /// multiple-shooting nodes of one state; parameters and free initial states are drawn
  /// each on its own. The points are the
  /// same on every run (a fixed seed). A variable without two finite bounds is spread over its
  /// guess ± max(1, |guess|) in the NLP's scaled units, cut at its finite bound; a fixed
  /// variable keeps its value. The starts run on `threads` threads (when more than one runs
  /// at a time, each computes its gradients serially; the results do not depend on the number
  /// of threads). The returned solution is the best end point: converged with the best
  /// objective, else feasible (feasibility_tolerance) with the best objective, else the least
  /// violated; Solution::starts lists every start's end point. At most kMaxStarts.
  int starts = 1;
  /// Upper bound of starts.
  static constexpr int kMaxStarts = 10000;
  /// Largest estimated dense SLSQP workspace (MiB) a solve may start with: above it the
  /// solve throws InvalidArgument naming the NLP's sizes and the estimate
  /// (tomp/ocp/size_estimate.hpp). Raise it on a machine with more memory; +inf disables.
  double max_memory_mb = 2048.0;
  /// Default communication grid size for path constraints and state bounds.
  int communication_points = 41;
  /// Points where a pointwise path constraint or a state's bounds are imposed in addition
  /// to its equally spaced grid: the way to impose a limit more densely where it is active
  /// without enlarging every grid (ocp::solve_refined fills this from the a-posteriori
  /// check). The solve throws InvalidArgument for an unknown name or a point outside [0, 1].
  std::vector<ExtraCommunicationPoints> extra_communication_points{};
  /// Samples of the returned trajectory (equally spaced, plus every control knot).
  int output_points = 201;
  /// Bound of the integrated squared violation of PathMethod::kIntegral constraints.
  double integral_tolerance = 1e-10;
  /// After the solve, re-integrate at a tighter tolerance and check the path constraints on
  /// a grid check_refinement times finer than each communication grid.
  bool check_solution = true;
  /// Refinement factor of the a-posteriori check's grids.
  int check_refinement = 10;
  /// Compare the chosen gradients with central differences at the starting point before
  /// the solve, reporting the worst entries in Solution::derivative_check.
  bool check_derivatives = false;
  /// Called after every SLSQP iteration (optional). Returning nlp::CallbackAction::kStop
  /// ends the solve with status kInterrupted and the last accepted iterate.
  IterationCallback callback{};
  /// Start from this NLP vector (physical units, the layout of Solution::x, e.g. the x of a
  /// checkpoint written from IterationProgress::x) instead of the problem's guesses. Empty
  /// (the default): the guesses. Its size is the number of NLP variables, or that of the
  /// other transcription of the same problem and grids: single shooting's vector (the
  /// controls, parameters and free initial states) starts multiple shooting with the node
  /// states of its simulation; multiple shooting's starts single shooting without its node
  /// states.
  Eigen::VectorXd start{};
  /// When set, one line per iteration is written here (the default logger).
  std::ostream* log = nullptr;

  /// Throws InvalidArgument listing every invalid field.
  void validate() const;
};

}  // namespace tomp::ocp
