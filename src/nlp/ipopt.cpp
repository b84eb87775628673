// SPDX-License-Identifier: Apache-2.0
// The IPOPT backend: a TNLP adapter over NlpProblem (sparse Jacobian from the problem's
// pattern; the problem's exact Hessian of the Lagrangian or IPOPT's limited-memory one), IPOPT's
// return codes mapped to SolverStatus, its intermediate callback turned into tomp's IterationRecord
// and stop action, IPOPT's own output silenced. Compiled without IPOPT (TOMP_HAVE_IPOPT = 0), only
// the status map remains and make_ipopt_solver returns null.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>

#include "solver_internal.hpp"
#include "tomp/error.hpp"

#if TOMP_HAVE_IPOPT
#include <IpIpoptApplication.hpp>
#include <IpIpoptCalculatedQuantities.hpp>
#include <IpIpoptData.hpp>
#include <IpIteratesVector.hpp>
#include <IpOrigIpoptNLP.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <IpTNLPAdapter.hpp>
#endif

namespace tomp::nlp {

std::string_view to_string(IpoptHessian hessian) noexcept {
  return hessian == IpoptHessian::kExact ? "exact" : "limited_memory";
}

IpoptHessian parse_ipopt_hessian(std::string_view name) {
  for (const auto hessian : {IpoptHessian::kExact, IpoptHessian::kLimitedMemory}) {
    if (name == to_string(hessian)) return hessian;
  }
  throw InvalidArgument(
      fmt::format(R"(unknown IPOPT Hessian "{}" (expected "exact" or "limited_memory"))", name));
}

}  // namespace tomp::nlp

namespace tomp::nlp::detail {

IpoptOutcome ipopt_outcome(int application_return_status) noexcept {
  using K = IpoptOutcomeKind;
  using S = SolverStatus;
  // The values of IPOPT's ApplicationReturnStatus (IpReturnCodes_inc.h; checked against the
  // header below when IPOPT is compiled in).
  switch (application_return_status) {
    case 0:  // IPOPT's own convergence test passed (tol, dual/constr/compl tolerances)
      return {K::kStatus, S::kConverged, "Solve_Succeeded"};
    case 1:  // only the looser acceptable_* tolerances held for acceptable_iter iterations:
             // progress stalled at a point that fails the requested test: not converged
      return {K::kStatus, S::kLineSearchFailed, "Solved_To_Acceptable_Level"};
    case 2:  // the restoration phase converged to a stationary point of the violation
      return {K::kStatus, S::kInfeasible, "Infeasible_Problem_Detected"};
    case 3:  // the step is below machine precision before the tolerances were met
      return {K::kStatus, S::kLineSearchFailed, "Search_Direction_Becomes_Too_Small"};
    case 4:
      return {K::kStatus, S::kUnbounded, "Diverging_Iterates"};
    case 5:
      return {K::kStatus, S::kInterrupted, "User_Requested_Stop"};
    case 6:  // a feasible point, but no optimality (square problems / restoration end)
      return {K::kStatus, S::kLineSearchFailed, "Feasible_Point_Found"};
    case -1:
      return {K::kStatus, S::kIterationLimit, "Maximum_Iterations_Exceeded"};
    case -2:  // the restoration phase could not reduce the violation: not proven infeasible
      return {K::kStatus, S::kLineSearchFailed, "Restoration_Failed"};
    case -3:  // the linear system of the step could not be solved
      return {K::kStatus, S::kSubproblemFailed, "Error_In_Step_Computation"};
    case -4:
      return {K::kStatus, S::kIterationLimit, "Maximum_CpuTime_Exceeded"};
    case -10:  // more equalities than free variables (after IPOPT removed fixed ones)
      return {K::kStatus, S::kSubproblemFailed, "Not_Enough_Degrees_Of_Freedom"};
    case -11:
      return {K::kContractError, S::kNumericalError, "Invalid_Problem_Definition"};
    case -12:
      return {K::kContractError, S::kNumericalError, "Invalid_Option"};
    case -13:  // NaN/Inf where IPOPT needed a value (start, derivatives)
      return {K::kStatus, S::kNumericalError, "Invalid_Number_Detected"};
    case -100:
      return {K::kStatus, S::kNumericalError, "Unrecoverable_Exception"};
    case -101:  // a callable of the problem threw: the solve rethrows it
      return {K::kRethrow, S::kNumericalError, "NonIpopt_Exception_Thrown"};
    case -102:
      return {K::kStatus, S::kNumericalError, "Insufficient_Memory"};
    case -199:
      return {K::kStatus, S::kNumericalError, "Internal_Error"};
    default:
      return {K::kStatus, S::kNumericalError, "Unknown"};
  }
}

#if !TOMP_HAVE_IPOPT

std::unique_ptr<Solver> make_ipopt_solver(const SolverOptions&) { return nullptr; }

#else

namespace {

static_assert(Ipopt::Solve_Succeeded == 0 && Ipopt::Solved_To_Acceptable_Level == 1 &&
                  Ipopt::Infeasible_Problem_Detected == 2 &&
                  Ipopt::Search_Direction_Becomes_Too_Small == 3 &&
                  Ipopt::Diverging_Iterates == 4 && Ipopt::User_Requested_Stop == 5 &&
                  Ipopt::Feasible_Point_Found == 6 && Ipopt::Maximum_Iterations_Exceeded == -1 &&
                  Ipopt::Restoration_Failed == -2 && Ipopt::Error_In_Step_Computation == -3 &&
                  Ipopt::Maximum_CpuTime_Exceeded == -4 &&
                  Ipopt::Not_Enough_Degrees_Of_Freedom == -10 &&
                  Ipopt::Invalid_Problem_Definition == -11 && Ipopt::Invalid_Option == -12 &&
                  Ipopt::Invalid_Number_Detected == -13 && Ipopt::Unrecoverable_Exception == -100 &&
                  Ipopt::NonIpopt_Exception_Thrown == -101 && Ipopt::Insufficient_Memory == -102 &&
                  Ipopt::Internal_Error == -199,
              "IPOPT's ApplicationReturnStatus values changed: update ipopt_outcome");

using Clock = std::chrono::steady_clock;
using Ipopt::Index;
using Ipopt::Number;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
// Beyond IPOPT's nlp_lower/upper_bound_inf (-/+1e19): "no bound" for IPOPT.
constexpr double kNoBound = 1e20;

bool same_point(const Eigen::VectorXd& cached, const Number* x, Index n) {
  return cached.size() == n &&
         std::memcmp(cached.data(), x, static_cast<std::size_t>(n) * sizeof(Number)) == 0;
}

/// NlpProblem as IPOPT's TNLP. f and c come from one call of problem.functions, cached by the
/// point (bitwise), so eval_f and eval_g at the same x cost one evaluation; likewise the
/// gradient and the Jacobian.
class Adapter final : public Ipopt::TNLP {
 public:
  Adapter(const NlpProblem& problem,
          const JacobianStructure& structure,
          const Eigen::VectorXd& x0,
          const SolverOptions& options)
      : problem_(problem),
        structure_(structure),
        options_(options.common),
        n_(problem.num_variables),
        meq_(problem.num_equalities),
        m_(problem.num_equalities + problem.num_inequalities),
        exact_hessian_(options.ipopt.hessian == IpoptHessian::kExact &&
                       !structure.hessian.empty()) {
    lower_ = problem.lower.size() == 0 ? Eigen::VectorXd::Constant(n_, -kInf) : problem.lower;
    upper_ = problem.upper.size() == 0 ? Eigen::VectorXd::Constant(n_, kInf) : problem.upper;
    x0_ = x0.cwiseMax(lower_).cwiseMin(upper_);
    start_point_clipped_ = x0_ != x0;
    if (structure.dense()) {
      // Dense: every entry, column-major (the storage order of Eigen's MatrixXd).
      for (Index j = 0; j < n_; ++j) {
        for (Index i = 0; i < m_; ++i) {
          rows_.push_back(i);
          cols_.push_back(j);
        }
      }
      dense_pattern_ = true;
    } else {
      rows_ = structure.rows;
      cols_ = structure.cols;
    }
    x_final_ = x0_;
  }

  bool get_nlp_info(Index& n,
                    Index& m,
                    Index& nnz_jac_g,
                    Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = n_;
    m = m_;
    nnz_jac_g = static_cast<Index>(rows_.size());
    nnz_h_lag = exact_hessian_ ? static_cast<Index>(structure_.hessian.rows.size()) : 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(
      Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = std::isinf(lower_(i)) ? -kNoBound : lower_(i);
      x_u[i] = std::isinf(upper_(i)) ? kNoBound : upper_(i);
    }
    for (Index j = 0; j < m; ++j) {
      g_l[j] = 0.0;
      g_u[j] = j < meq_ ? 0.0 : kNoBound;  // c = 0, then c >= 0
    }
    return true;
  }

  bool get_starting_point(Index n,
                          bool init_x,
                          Number* x,
                          bool init_z,
                          Number* z_l,
                          Number* z_u,
                          Index m,
                          bool init_lambda,
                          Number* lambda) override {
    // A continuation (continue_from_final) starts at the last final point with its
    // multipliers; the first solve at the start point, multipliers IPOPT's own.
    if (init_x) std::copy_n(x0_.data(), n, x);
    if (init_z) {
      if (!warm_) return false;
      std::copy_n(z_lower_.data(), n, z_l);
      std::copy_n(z_upper_.data(), n, z_u);
    }
    if (init_lambda) {
      if (!warm_) return false;
      std::copy_n(lambda_.data(), m, lambda);
    }
    return true;
  }

  /// The next OptimizeTNLP starts at the last final point, with IPOPT's multipliers there.
  /// `iterations`: those of the solves so far (the records' numbering goes on).
  void continue_from_final(int iterations) {
    x0_ = x_final_;
    warm_ = true;
    iteration_offset_ = iterations;
  }

  /// IPOPT's barrier parameter at the last final point (NaN before one).
  double final_mu() const noexcept { return final_mu_; }

  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    return guarded([&] {
      if (!functions_at(x, n)) return false;
      obj_value = f_;
      return true;
    });
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    return guarded([&] {
      if (!functions_at(x, n)) return false;
      std::copy_n(c_.data(), m, g);
      return true;
    });
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    return guarded([&] {
      if (!gradients_at(x, n)) return false;
      std::copy_n(g_.data(), n, grad_f);
      return true;
    });
  }

  bool eval_jac_g(Index n,
                  const Number* x,
                  bool,
                  Index,
                  Index nele_jac,
                  Index* iRow,
                  Index* jCol,
                  Number* values) override {
    if (values == nullptr) {
      std::copy_n(rows_.data(), nele_jac, iRow);
      std::copy_n(cols_.data(), nele_jac, jCol);
      return true;
    }
    return guarded([&] {
      if (!gradients_at(x, n)) return false;
      std::copy_n(values_.data(), nele_jac, values);
      return true;
    });
  }

  bool eval_h(Index n,
              const Number* x,
              bool,
              Number obj_factor,
              Index m,
              const Number* lambda,
              bool,
              Index nele_hess,
              Index* iRow,
              Index* jCol,
              Number* values) override {
    if (!exact_hessian_) return false;  // not called with the limited-memory Hessian
    const auto& hessian = structure_.hessian;
    if (values == nullptr) {
      std::copy_n(hessian.rows.data(), nele_hess, iRow);
      std::copy_n(hessian.cols.data(), nele_hess, jCol);
      return true;
    }
    return guarded([&] {
      // IPOPT's Lagrangian obj_factor f + lambda' g with g = c: the hook's sigma and weights.
      hessian_point_ = Eigen::Map<const Eigen::VectorXd>(x, n);
      weights_ = Eigen::Map<const Eigen::VectorXd>(lambda, m);
      hessian_values_.setConstant(nele_hess, kNaN);
      ++hessian_evaluations_;
      if (!hessian.values(hessian_point_, obj_factor, weights_, hessian_values_)) return false;
      if (!hessian_values_.allFinite()) return false;
      std::copy_n(hessian_values_.data(), nele_hess, values);
      return true;
    });
  }

  void finalize_solution(Ipopt::SolverReturn,
                         Index n,
                         const Number* x,
                         const Number* z_l,
                         const Number* z_u,
                         Index m,
                         const Number*,
                         const Number* lambda,
                         Number,
                         const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities*) override {
    x_final_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    z_lower_ = Eigen::Map<const Eigen::VectorXd>(z_l, n);
    z_upper_ = Eigen::Map<const Eigen::VectorXd>(z_u, n);
    lambda_ = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    final_mu_ = ip_data != nullptr ? ip_data->curr_mu() : kNaN;
    // IPOPT's Lagrangian is f + lambda' c; SLSQP's (and ours) f - r' c.
    multipliers_ = -Eigen::Map<const Eigen::VectorXd>(lambda, m);
  }

  bool intermediate_callback(Ipopt::AlgorithmMode mode,
                             Index iter,
                             Number obj_value,
                             Number inf_pr,
                             Number inf_du,
                             Number,
                             Number,
                             Number,
                             Number,
                             Number alpha_pr,
                             Index ls_trials,
                             const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override {
    if (iter == 0) return true;  // the start: no step accepted yet
    const bool restoration = mode == Ipopt::RestorationPhaseMode;
    if (restoration) ++restoration_iterations_;
    return guarded([&] {
      IterationRecord record;
      record.iteration = iter + iteration_offset_;
      record.step_length = alpha_pr;
      record.kkt_measure = inf_du;
      record.line_search_trials = ls_trials;
      record.inconsistent_linearization = restoration;
      record.objective = obj_value;
      record.constraint_violation = inf_pr;
      if (current_point(ip_data, ip_cq)) {
        // The violation in tomp's norm, from c at the iterate (cached: normally the point
        // IPOPT's line search evaluated last).
        if (functions_at(current_.data(), n_)) {
          record.objective = f_;
          record.constraint_violation = max_violation(c_, meq_);
        }
        record.x = &current_;
      }
      records_.push_back(record);
      records_.back().x = nullptr;
      return !options_.callback || options_.callback(record) == CallbackAction::kContinue;
    });
  }

  /// Evaluates f, c and the derivatives at the final point and fills the summary's numbers.
  void final_values(SolverSummary& summary) {
    summary.x = x_final_;
    summary.multipliers = multipliers_.size() == m_ ? multipliers_ : Eigen::VectorXd();
    summary.start_point_clipped = start_point_clipped_;
    summary.elastic_iterations = restoration_iterations_;
    // Appended: a continuation's records follow those of the solves before it.
    summary.records.insert(summary.records.end(), records_.begin(), records_.end());
    records_.clear();
    if (!functions_at(x_final_.data(), n_)) return;
    summary.objective = f_;
    summary.max_constraint_violation = max_violation(c_, meq_);
    if (summary.multipliers.size() == m_ && gradients_at(x_final_.data(), n_)) {
      if (jacobian_stale_) {
        // g - J' r from the entries: a dense m x n Jacobian of a large sparse NLP would cost
        // more than the whole solve.
        Eigen::VectorXd gradient = g_;
        for (std::size_t k = 0; k < rows_.size(); ++k)
          gradient(cols_[k]) -=
              values_(static_cast<Eigen::Index>(k)) * summary.multipliers(rows_[k]);
        summary.kkt_measure = kkt_measure_of_gradient(
            x_final_, f_, c_, g_, gradient, summary.multipliers, lower_, upper_, meq_);
        return;
      }
      summary.kkt_measure =
          kkt_measure(x_final_, f_, c_, g_, jacobian_, summary.multipliers, lower_, upper_, meq_);
    }
  }

  int function_evaluations() const noexcept { return function_evaluations_; }
  int gradient_evaluations() const noexcept { return gradient_evaluations_; }
  int fd_evaluations() const noexcept { return fd_evaluations_; }
  int hessian_evaluations() const noexcept { return hessian_evaluations_; }
  bool exact_hessian() const noexcept { return exact_hessian_; }
  std::exception_ptr error() const noexcept { return error_; }

 private:
  // Runs an evaluation; an exception is kept for the solve to rethrow and aborts IPOPT.
  template <class F>
  bool guarded(F&& f) {
    try {
      return f();
    } catch (...) {
      error_ = std::current_exception();
      throw;
    }
  }

  bool functions_at(const Number* x, Index n) {
    if (same_point(f_point_, x, n)) return f_ok_;
    f_point_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    f_ok_ = false;  // stays so if the evaluation throws
    ++function_evaluations_;
    f_ok_ = evaluate_functions(problem_, f_point_, f_, c_);
    return f_ok_;
  }

  bool gradients_at(const Number* x, Index n) {
    if (same_point(g_point_, x, n)) return g_ok_;
    // The differences need f and c at x.
    const bool need_values = !problem_.gradients && !structure_.gradients;
    if (need_values && !functions_at(x, n)) return false;
    g_point_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    g_ok_ = false;
    ++gradient_evaluations_;
    const auto nnz = static_cast<Eigen::Index>(rows_.size());
    if (structure_.gradients && !dense_pattern_) {
      g_.setConstant(n_, kNaN);
      values_.setConstant(nnz, kNaN);
      if (!structure_.gradients(g_point_, g_, values_)) return false;
      // No dense Jacobian (final_values forms J' r from the entries): an m x n matrix per
      // iteration would make the iteration's cost quadratic in the size.
      jacobian_stale_ = true;
    } else {
      if (!dense_gradients(
              problem_, structure_, g_point_, f_, c_, options_, g_, jacobian_, fd_evaluations_))
        return false;
      values_.resize(nnz);
      if (dense_pattern_) {
        std::copy_n(jacobian_.data(), nnz, values_.data());
      } else {
        for (Eigen::Index k = 0; k < nnz; ++k) values_(k) = jacobian_(rows_[k], cols_[k]);
      }
    }
    g_ok_ = g_.allFinite() && values_.allFinite();
    return g_ok_;
  }

  // The current iterate in the problem's variables (IPOPT removes fixed variables and keeps
  // its own vectors); not available in the restoration phase, whose NLP is another one.
  bool current_point(const Ipopt::IpoptData* ip_data, Ipopt::IpoptCalculatedQuantities* ip_cq) {
    if (ip_data == nullptr || ip_cq == nullptr) return false;
    auto* original = dynamic_cast<Ipopt::OrigIpoptNLP*>(Ipopt::GetRawPtr(ip_cq->GetIpoptNLP()));
    if (original == nullptr) return false;
    auto* adapter = dynamic_cast<Ipopt::TNLPAdapter*>(Ipopt::GetRawPtr(original->nlp()));
    if (adapter == nullptr) return false;
    current_.resize(n_);
    adapter->ResortX(*ip_data->curr()->x(), current_.data());
    return true;
  }

  const NlpProblem& problem_;
  const JacobianStructure& structure_;
  const SlsqpOptions& options_;
  Index n_, meq_, m_;
  bool exact_hessian_;  // IPOPT gets the problem's Hessian (else its limited-memory one)
  Eigen::VectorXd lower_, upper_, x0_;
  bool start_point_clipped_ = false;
  std::vector<int> rows_, cols_;
  bool dense_pattern_ = false;

  Eigen::VectorXd f_point_, c_;
  double f_ = kNaN;
  bool f_ok_ = false;
  Eigen::VectorXd g_point_, g_, values_;
  Eigen::MatrixXd jacobian_;
  bool jacobian_stale_ = false;  // jacobian_ not formed: only values_ (sparse gradients)
  bool g_ok_ = false;
  Eigen::VectorXd current_;
  Eigen::VectorXd hessian_point_, weights_, hessian_values_;

  int hessian_evaluations_ = 0;
  int function_evaluations_ = 0, gradient_evaluations_ = 0, fd_evaluations_ = 0;
  int restoration_iterations_ = 0;
  std::vector<IterationRecord> records_;
  Eigen::VectorXd x_final_, multipliers_;
  // IPOPT's own multipliers at the final point (its signs), for a continuation.
  Eigen::VectorXd z_lower_, z_upper_, lambda_;
  double final_mu_ = kNaN;
  bool warm_ = false;
  Index iteration_offset_ = 0;
  std::exception_ptr error_;
};

class IpoptSolver final : public Solver {
 public:
  explicit IpoptSolver(SolverOptions options) : options_(std::move(options)) {
    if (options_.ipopt.print_level < 0 || options_.ipopt.print_level > 12)
      throw InvalidArgument(
          fmt::format("ipopt.print_level: {}, expected 0..12", options_.ipopt.print_level));
    if (options_.ipopt.mumps_mem_percent < 0)
      throw InvalidArgument(fmt::format("ipopt.mumps_mem_percent: {}, expected >= 0",
                                        options_.ipopt.mumps_mem_percent));
    if (options_.ipopt.mumps_permuting_scaling < -1 || options_.ipopt.mumps_permuting_scaling > 7)
      throw InvalidArgument(fmt::format("ipopt.mumps_permuting_scaling: {}, expected -1..7",
                                        options_.ipopt.mumps_permuting_scaling));
    if (options_.ipopt.limited_memory_history < 1)
      throw InvalidArgument(fmt::format("ipopt.limited_memory_history: {}, expected >= 1",
                                        options_.ipopt.limited_memory_history));
    if (options_.ipopt.continuations < 0)
      throw InvalidArgument(
          fmt::format("ipopt.continuations: {}, expected >= 0", options_.ipopt.continuations));
  }

  NlpSolver kind() const noexcept override { return NlpSolver::kIpopt; }

 private:
  SolverSummary do_solve(const NlpProblem& problem,
                         const Eigen::VectorXd& x0,
                         const JacobianStructure& structure) override {
    validate_problem(problem, structure, x0);
    if (problem.num_equalities < 0 || problem.num_inequalities < 0 || problem.num_variables < 1 ||
        problem.num_equalities > problem.num_variables)
      throw InvalidArgument(
          fmt::format("problem: n = {}, m_eq = {}, m_in = {}; expected n >= 1, "
                      "0 <= m_eq <= n and m_in >= 0 (as for SLSQP)",
                      problem.num_variables,
                      problem.num_equalities,
                      problem.num_inequalities));
    check_bounds(problem);
    check_hessian(problem, structure.hessian);
    const auto start = Clock::now();
    // No console journal unless IPOPT's output is wanted: not even its banner is printed.
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app =
        new Ipopt::IpoptApplication(options_.ipopt.print_level > 0);
    configure(*app, options_.ipopt.hessian == IpoptHessian::kExact && !structure.hessian.empty());
    // An empty file name: IPOPT must not read a stray ./ipopt.opt.
    if (const auto status = app->Initialize(std::string()); status != Ipopt::Solve_Succeeded)
      throw InvalidArgument(
          fmt::format("IPOPT: initialization failed ({})", ipopt_outcome(status).name));
    auto* adapter = new Adapter(problem, structure, x0, options_);
    const Ipopt::SmartPtr<Ipopt::TNLP> tnlp = adapter;  // owns it (intrusive count)
    SolverSummary summary;
    summary.solver = NlpSolver::kIpopt;
    summary.iterations = 0;
    for (int continuation = 0;; ++continuation) {
      const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(tnlp);
      const IpoptOutcome outcome = ipopt_outcome(status);
      if (outcome.kind == IpoptOutcomeKind::kRethrow && adapter->error())
        std::rethrow_exception(adapter->error());
      if (outcome.kind == IpoptOutcomeKind::kContractError)
        throw InvalidArgument(
            fmt::format("IPOPT rejected the problem or an option ({})", outcome.name));
      summary.backend_status = std::string(outcome.name);
      summary.status = outcome.status;
      summary.message = fmt::format("IPOPT: {}", outcome.name);
      if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics(); Ipopt::IsValid(stats))
        summary.iterations += stats->IterationCount();
      adapter->final_values(summary);
      // tomp's own test (the one SLSQP's "converged" means) decides whenever IPOPT stopped at
      // a point it deems optimal: after its own test passed, and after an acceptable-level
      // stop (progress stalled within the acceptable_* tolerances, as SLSQP stops when f and
      // x no longer change): that point is converged exactly when it passes tomp's KKT and
      // feasibility checks, as a point of SLSQP's would.
      const bool acceptable = status == Ipopt::Solved_To_Acceptable_Level;
      if (summary.status != SolverStatus::kConverged && !acceptable) {
        // The point is the continuation's: say where it came from.
        if (continuation > 0)
          summary.message += fmt::format(
              " (in continuation {}, from a point IPOPT deemed optimal that failed tomp's check)",
              continuation);
        break;
      }
      const bool passes =
          summary.max_constraint_violation <= options_.common.feasibility_tolerance &&
          summary.kkt_measure <= options_.common.kkt_tolerance;
      const std::string check = fmt::format(
          "tomp's check {} at its point (max violation {:.3g}, tolerance {:.3g}; KKT measure "
          "{:.3g}, tolerance {:.3g})",
          passes ? "passes" : "fails",
          summary.max_constraint_violation,
          options_.common.feasibility_tolerance,
          summary.kkt_measure,
          options_.common.kkt_tolerance);
      const std::string continued = continuation == 0 ? std::string()
                                                      : fmt::format(" (after {} continuation{})",
                                                                    continuation,
                                                                    continuation == 1 ? "" : "s");
      if (passes) {
        summary.status = SolverStatus::kConverged;
        summary.message = fmt::format("IPOPT: {}{}, and {}", outcome.name, continued, check);
        break;
      }
      summary.status = SolverStatus::kLineSearchFailed;
      summary.message = fmt::format("IPOPT: {}{}, but {}", outcome.name, continued, check);
      const int remaining = options_.common.max_iterations - summary.iterations;
      const double mu = adapter->final_mu();
      if (continuation >= options_.ipopt.continuations || remaining < 1 || !std::isfinite(mu) ||
          !std::isfinite(summary.kkt_measure))
        break;
      // IPOPT's tests hold, tomp's does not: typically variables a distance d from an active
      // bound with bound multiplier z, d z ~ mu (IPOPT's complementarity, small), where
      // tomp's projected gradient sees min(d, z) ~ sqrt(mu). That measure shrinks like
      // sqrt(mu): the continuation takes mu and IPOPT's tolerances down by the square of
      // the ratio still missing (at least 100x), from the point and its multipliers.
      const double ratio = options_.common.kkt_tolerance / summary.kkt_measure;
      const double factor = std::min(1e-2, 0.1 * ratio * ratio);
      continue_configuration(*app, remaining, factor, factor * mu);
      adapter->continue_from_final(summary.iterations);
    }
    summary.function_evaluations = adapter->function_evaluations();
    summary.gradient_evaluations = adapter->gradient_evaluations();
    summary.finite_difference_evaluations = adapter->fd_evaluations();
    summary.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return summary;
  }

  static void check_bounds(const NlpProblem& problem) {
    const auto n = static_cast<Eigen::Index>(problem.num_variables);
    if (problem.lower.size() != 0 && problem.lower.size() != n)
      throw InvalidArgument(fmt::format("lower: size {}, expected {}", problem.lower.size(), n));
    if (problem.upper.size() != 0 && problem.upper.size() != n)
      throw InvalidArgument(fmt::format("upper: size {}, expected {}", problem.upper.size(), n));
    for (Eigen::Index i = 0; i < n; ++i) {
      const double lo = problem.lower.size() == 0 ? -kInf : problem.lower(i);
      const double hi = problem.upper.size() == 0 ? kInf : problem.upper(i);
      if (std::isnan(lo) || std::isnan(hi) || lo > hi)
        throw InvalidArgument(
            fmt::format("bounds of variable {}: lower {} > upper {} (or NaN)", i, lo, hi));
    }
  }

  static void check_hessian(const NlpProblem& problem, const LagrangianHessian& hessian) {
    if (hessian.empty()) return;
    if (hessian.rows.size() != hessian.cols.size())
      throw InvalidArgument(
          fmt::format("hessian: {} rows but {} cols", hessian.rows.size(), hessian.cols.size()));
    for (std::size_t k = 0; k < hessian.rows.size(); ++k) {
      const int i = hessian.rows[k], j = hessian.cols[k];
      if (j < 0 || i < j || i >= problem.num_variables)
        throw InvalidArgument(fmt::format(
            "hessian entry {}: ({}, {}), expected 0 <= col <= row < n = {} (lower triangle)",
            k,
            i,
            j,
            problem.num_variables));
    }
  }

  void configure(Ipopt::IpoptApplication& app, bool exact_hessian) const {
    auto& list = *app.Options();
    auto set_string = [&](const std::string& name, const std::string& value) {
      if (!list.SetStringValue(name, value))
        throw InvalidArgument(fmt::format("IPOPT option {} = \"{}\": rejected", name, value));
    };
    auto set_number = [&](const std::string& name, double value) {
      if (!list.SetNumericValue(name, value))
        throw InvalidArgument(fmt::format("IPOPT option {} = {}: rejected", name, value));
    };
    auto set_integer = [&](const std::string& name, int value) {
      if (!list.SetIntegerValue(name, value))
        throw InvalidArgument(fmt::format("IPOPT option {} = {}: rejected", name, value));
    };
    const SlsqpOptions& common = options_.common;
    set_integer("print_level", options_.ipopt.print_level);
    set_string("hessian_approximation", exact_hessian ? "exact" : "limited-memory");
    set_integer("limited_memory_max_history", options_.ipopt.limited_memory_history);
    set_integer("mumps_mem_percent", options_.ipopt.mumps_mem_percent);
    // -1: MUMPS's automatic choice, unless the caller (ocp::solve) chose for its structure.
    set_integer(
        "mumps_permuting_scaling",
        options_.ipopt.mumps_permuting_scaling < 0 ? 7 : options_.ipopt.mumps_permuting_scaling);
    set_string("linear_solver", options_.ipopt.linear_solver);
    set_string("mu_strategy", options_.ipopt.mu_strategy);
    set_number("tol", common.accuracy);
    set_integer("max_iter", common.max_iterations);
    set_number("constr_viol_tol", common.feasibility_tolerance);
    set_number("dual_inf_tol", common.kkt_tolerance);
    set_number("compl_inf_tol", common.kkt_tolerance);
    set_number("diverging_iterates_tol", common.divergence_limit);
    for (const auto& [name, value] : options_.ipopt.string_options) set_string(name, value);
    for (const auto& [name, value] : options_.ipopt.numeric_options) set_number(name, value);
    for (const auto& [name, value] : options_.ipopt.integer_options) set_integer(name, value);
  }

  // The options of a continuation: IPOPT's warm start (the point and multipliers as given,
  // pushed from the bounds by no more than the barrier allows), the smaller mu and tolerances,
  // the iterations left. IPOPT's tolerances (as configured, overrides included) times `factor`.
  static void continue_configuration(Ipopt::IpoptApplication& app,
                                     int max_iterations,
                                     double factor,
                                     double mu) {
    auto& list = *app.Options();
    double tol = 0.0, dual_tol = 0.0, compl_tol = 0.0;
    const double push = std::max(mu, std::numeric_limits<double>::min());
    const bool ok = list.GetNumericValue("tol", tol, "") &&
                    list.GetNumericValue("dual_inf_tol", dual_tol, "") &&
                    list.GetNumericValue("compl_inf_tol", compl_tol, "") &&
                    list.SetStringValue("warm_start_init_point", "yes") &&
                    list.SetNumericValue("warm_start_bound_push", push) &&
                    list.SetNumericValue("warm_start_bound_frac", push) &&
                    list.SetNumericValue("warm_start_slack_bound_push", push) &&
                    list.SetNumericValue("warm_start_slack_bound_frac", push) &&
                    list.SetNumericValue("warm_start_mult_bound_push", push) &&
                    list.SetNumericValue("mu_init", push) &&
                    list.SetNumericValue("mu_min", std::min(push, 1e-11)) &&
                    list.SetNumericValue("tol", factor * tol) &&
                    list.SetNumericValue("dual_inf_tol", factor * dual_tol) &&
                    list.SetNumericValue("compl_inf_tol", factor * compl_tol) &&
                    list.SetIntegerValue("max_iter", max_iterations);
    if (!ok) throw InvalidArgument("IPOPT rejected the options of a continuation");
  }

  SolverOptions options_;
};

}  // namespace

std::unique_ptr<Solver> make_ipopt_solver(const SolverOptions& options) {
  return std::make_unique<IpoptSolver>(options);
}

#endif

}  // namespace tomp::nlp::detail
