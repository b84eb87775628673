// SPDX-License-Identifier: Apache-2.0
// minimize(): the callback driver over the reverse-communication Slsqp, with bound-respecting
// relative finite differences when the problem has no gradient callable (slsqp.md §12.8); the
// checked evaluation and the derivatives every backend shares (solver_internal.hpp).
#include "tomp/nlp/minimize.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "solver_internal.hpp"
#include "tomp/error.hpp"
#include "tomp/nlp/slsqp.hpp"

namespace tomp::nlp {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A marked NaN fills f and c before each call: an entry that keeps exactly these bits was
// not written by `functions` (uninitialized memory before: "converged" in release builds).
constexpr std::uint64_t kUnwrittenBits = 0x7ff8'0000'dead'0002;

}  // namespace

bool detail::evaluate_functions(const NlpProblem& problem,
                                const Eigen::VectorXd& x,
                                double& f,
                                Eigen::VectorXd& c) {
  const Eigen::Index m = problem.num_equalities + problem.num_inequalities;
  const double unwritten = std::bit_cast<double>(kUnwrittenBits);
  c.setConstant(m, unwritten);
  f = unwritten;
  const bool ok = problem.functions(x, f, c);
  if (c.size() != m) {
    throw InvalidArgument(fmt::format(
        "problem.functions: c was resized to size {}; it must keep its size {}", c.size(), m));
  }
  if (ok) {
    if (std::bit_cast<std::uint64_t>(f) == kUnwrittenBits) {
      throw InvalidArgument("problem.functions: f was not written");
    }
    for (Eigen::Index j = 0; j < m; ++j) {
      if (std::bit_cast<std::uint64_t>(c(j)) == kUnwrittenBits) {
        throw InvalidArgument(fmt::format(
            "problem.functions: c[{}] was not written; set all {} constraint values", j, m));
      }
    }
  }
  if (!ok) f = kNaN;
  return ok && std::isfinite(f) && c.allFinite();
}

namespace {

double bound_or(const Eigen::VectorXd& v, Eigen::Index i, double fallback) {
  return v.size() == 0 ? fallback : v(i);
}

}  // namespace

int finite_difference_gradients(const NlpProblem& problem,
                                const Eigen::VectorXd& x,
                                double f0,
                                const Eigen::VectorXd& c0,
                                const SlsqpOptions& options,
                                Eigen::VectorXd& g,
                                Eigen::MatrixXd& jacobian) {
  const Eigen::Index n = x.size();
  const Eigen::Index m = c0.size();
  g.resize(n);
  jacobian.resize(m, n);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  int evaluations = 0;
  Eigen::VectorXd xp = x;
  Eigen::VectorXd cp(m), cm(m);
  double fp = 0.0, fm = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double lo = bound_or(problem.lower, i, -kInf);
    const double hi = bound_or(problem.upper, i, kInf);
    const double h = options.finite_difference_step * std::max(1.0, std::abs(x(i)));
    const double hc =
        std::pow(options.finite_difference_step, 2.0 / 3.0) * std::max(1.0, std::abs(x(i)));
    const double room_up = hi - x(i);
    const double room_down = x(i) - lo;
    if (!(room_up > 0.0) && !(room_down > 0.0)) {
      // A fixed variable (lower == upper): it cannot move, so its derivatives never enter
      // a step (the QP's bounds fix d_i = 0) nor the KKT measure (projected to 0).
      g(i) = 0.0;
      jacobian.col(i).setZero();
      continue;
    }
    bool done = false;
    if (options.central_differences && room_up >= hc && room_down >= hc) {
      xp(i) = x(i) + hc;
      const double step_up = xp(i) - x(i);
      const bool ok_up = detail::evaluate_functions(problem, xp, fp, cp);
      xp(i) = x(i) - hc;
      const double step_down = x(i) - xp(i);
      const bool ok_down = detail::evaluate_functions(problem, xp, fm, cm);
      evaluations += 2;
      xp(i) = x(i);
      if (ok_up && ok_down) {
        g(i) = (fp - fm) / (step_up + step_down);
        jacobian.col(i) = (cp - cm) / (step_up + step_down);
        done = true;
      }
    }
    // One-sided: forward when there is room, else backward; the other side if it fails.
    const double sides[2] = {room_up >= h || room_up >= room_down ? 1.0 : -1.0,
                             room_up >= h || room_up >= room_down ? -1.0 : 1.0};
    for (int k = 0; k < 2 && !done; ++k) {
      const double room = sides[k] > 0 ? room_up : room_down;
      const double step = std::min(h, room);
      if (!(step > 0.0)) continue;
      xp(i) = x(i) + sides[k] * step;
      const double actual = xp(i) - x(i);
      const bool ok = detail::evaluate_functions(problem, xp, fp, cp);
      ++evaluations;
      xp(i) = x(i);
      if (ok && actual != 0.0) {
        g(i) = (fp - f0) / actual;
        jacobian.col(i) = (cp - c0) / actual;
        done = true;
      }
    }
    if (!done) return -1;
  }
  return evaluations;
}

namespace detail {

void validate_problem(const NlpProblem& problem,
                      const JacobianStructure& pattern,
                      const Eigen::VectorXd& x0) {
  if (!problem.functions) throw InvalidArgument("problem.functions: not set");
  if (x0.size() != problem.num_variables)
    throw InvalidArgument(
        fmt::format("x0: size {}, expected {}", x0.size(), problem.num_variables));
  if (pattern.rows.size() != pattern.cols.size())
    throw InvalidArgument(
        fmt::format("structure: {} rows but {} cols", pattern.rows.size(), pattern.cols.size()));
  if (pattern.gradients && pattern.dense() && problem.num_equalities + problem.num_inequalities > 0)
    throw InvalidArgument(
        "structure.gradients: set, but the structure has no entries (the values need their "
        "positions)");
  const int m = problem.num_equalities + problem.num_inequalities;
  std::vector<std::int64_t> positions;
  positions.reserve(pattern.rows.size());
  for (std::size_t k = 0; k < pattern.rows.size(); ++k) {
    const int i = pattern.rows[k];
    const int j = pattern.cols[k];
    if (i < 0 || i >= m || j < 0 || j >= problem.num_variables)
      throw InvalidArgument(
          fmt::format("structure: entry {} is ({}, {}), outside the {} x {} Jacobian",
                      k,
                      i,
                      j,
                      m,
                      problem.num_variables));
    positions.push_back(static_cast<std::int64_t>(i) * problem.num_variables + j);
  }
  std::sort(positions.begin(), positions.end());
  if (const auto twice = std::adjacent_find(positions.begin(), positions.end());
      twice != positions.end())
    throw InvalidArgument(fmt::format("structure: entry ({}, {}) appears twice",
                                      *twice / problem.num_variables,
                                      *twice % problem.num_variables));
}

bool dense_gradients(const NlpProblem& problem,
                     const JacobianStructure& structure,
                     const Eigen::VectorXd& x,
                     double f0,
                     const Eigen::VectorXd& c0,
                     const SlsqpOptions& options,
                     Eigen::VectorXd& g,
                     Eigen::MatrixXd& jacobian,
                     int& fd_evaluations) {
  const Eigen::Index n = problem.num_variables;
  const Eigen::Index m = problem.num_equalities + problem.num_inequalities;
  g.setConstant(n, kNaN);
  jacobian.setConstant(m, n, kNaN);
  if (problem.gradients) {
    if (!problem.gradients(x, g, jacobian)) {
      g.setConstant(n, kNaN);
      return false;
    }
    // Without constraints, a Jacobian from ad::jacobian of an empty vector is 0x0: it has
    // no entries either way, so take it as the 0 x n it stands for.
    if (m == 0 && jacobian.size() == 0) jacobian.resize(0, n);
    return true;
  }
  if (structure.gradients) {
    Eigen::VectorXd values =
        Eigen::VectorXd::Constant(static_cast<Eigen::Index>(structure.rows.size()), kNaN);
    if (!structure.gradients(x, g, values)) {
      g.setConstant(n, kNaN);
      return false;
    }
    jacobian.setZero(m, n);
    for (std::size_t k = 0; k < structure.rows.size(); ++k)
      jacobian(structure.rows[k], structure.cols[k]) = values(static_cast<Eigen::Index>(k));
    return true;
  }
  const int used = finite_difference_gradients(problem, x, f0, c0, options, g, jacobian);
  if (used < 0) {
    g.setConstant(n, kNaN);
    return false;
  }
  fd_evaluations += used;
  return true;
}

SlsqpSummary run_slsqp(const NlpProblem& problem,
                       const JacobianStructure& structure,
                       const Eigen::VectorXd& x0,
                       const SlsqpOptions& options) {
  validate_problem(problem, structure, x0);
  SlsqpOptions solver_options = options;
  if (!problem.gradients && !structure.gradients) {
    // Difference rows are accurate to about the step: rows that differ by less are
    // dependent (slsqp.md §12.4, §12.8).
    solver_options.dependency_tolerance =
        std::max(options.dependency_tolerance, 100.0 * options.finite_difference_step);
    // The sizing of B takes y's / s'Bs at face value; with difference gradients y carries
    // their error, and near a degenerate minimum (HS46) B shrank to that noise level, where
    // the noise in g made the QP steps long (SlsqpOptions::self_scaling).
    solver_options.self_scaling = false;
  }
  Slsqp solver(problem.num_variables,
               problem.num_equalities,
               problem.num_inequalities,
               problem.lower,
               problem.upper,
               solver_options);
  const Eigen::Index n = problem.num_variables;
  const Eigen::Index m = problem.num_equalities + problem.num_inequalities;
  double f = 0.0;
  Eigen::VectorXd c(m), g(n);
  Eigen::MatrixXd jacobian(m, n);
  int fd_evaluations = 0;
  Request request = solver.start(x0);
  while (request != Request::kDone) {
    const Eigen::VectorXd& x = solver.x();
    if (request == Request::kEvaluateFunctions || request == Request::kEvaluateAll) {
      evaluate_functions(problem, x, f, c);
      solver.set_functions(f, c);
    }
    // For kEvaluateGradients, f and c still hold the values at x (the accepted trial point),
    // which the finite differences need.
    if (request == Request::kEvaluateGradients || request == Request::kEvaluateAll) {
      dense_gradients(problem, structure, x, f, c, options, g, jacobian, fd_evaluations);
      solver.set_gradients(g, jacobian);
    }
    request = solver.resume();
  }
  SlsqpSummary summary = solver.summary();
  summary.finite_difference_evaluations = fd_evaluations;
  return summary;
}

double max_violation(const Eigen::VectorXd& c, int num_equalities) {
  double worst = 0.0;
  for (Eigen::Index j = 0; j < c.size(); ++j)
    worst = std::max(worst, j < num_equalities ? std::abs(c(j)) : std::max(0.0, -c(j)));
  return worst;
}

}  // namespace detail

SlsqpSummary minimize(const NlpProblem& problem,
                      const Eigen::VectorXd& x0,
                      const SlsqpOptions& options) {
  return detail::run_slsqp(problem, {}, x0, options);
}

SolverSummary minimize(const NlpProblem& problem,
                       const Eigen::VectorXd& x0,
                       const SolverOptions& options,
                       const JacobianStructure& structure) {
  return make_solver(options)->solve(problem, x0, structure);
}

}  // namespace tomp::nlp
