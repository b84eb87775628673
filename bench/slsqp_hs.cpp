// SPDX-License-Identifier: Apache-2.0
// Benchmark: tomp's SLSQP against NLopt's SLSQP (NLOPT_LD_SLSQP) on the Hock–Schittkowski set
// of hs-problems.md, both with the same analytic gradients and the same start point clipped
// into the bounds. One row per problem: status, f, f*, iterations and evaluations; the last
// lines count the solved problems (pass criterion of hs-problems.md).
// Counting: "it" is tomp's number of QP iterations; "ge" is gradient evaluations (NLopt's
// SLSQP evaluates one gradient per iteration, so its ge is its iteration count and the two
// solvers are compared on ge). --smoke runs a few problems.
#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "../tests/nlp/hs_problems.hpp"
#include "tomp/nlp/minimize.hpp"

#if defined(TOMP_HAVE_NLOPT)
#include <nlopt.h>
#endif

namespace {

using tomp::testing::HsProblem;

struct Row {
  std::string status;
  double f = std::nan("");
  int iterations = -1, function_evaluations = -1, gradient_evaluations = -1;
  bool solved = false;
};

Row run_tomp(const HsProblem& p) {
  const tomp::nlp::NlpProblem q = tomp::testing::nlp_problem_of(p);
  const auto s = tomp::nlp::minimize(q, p.x0, tomp::nlp::SlsqpOptions{});
  Row row;
  row.status = std::string(tomp::nlp::to_string(s.status));
  row.f = s.objective;
  row.iterations = s.iterations;
  row.function_evaluations = s.function_evaluations;
  row.gradient_evaluations = s.gradient_evaluations;
  row.solved =
      s.converged() && tomp::testing::hs_solved(p, s.objective, s.max_constraint_violation);
  return row;
}

#if defined(TOMP_HAVE_NLOPT)
struct NloptData {
  const HsProblem* p;
  int f_evals = 0, g_evals = 0;
};

double nlopt_objective(unsigned n, const double* x, double* grad, void* data) {
  auto* d = static_cast<NloptData*>(data);
  const Eigen::Map<const Eigen::VectorXd> xv(x, n);
  double f = 0.0;
  Eigen::VectorXd c;
  d->p->functions(xv, f, c);
  ++d->f_evals;
  if (grad != nullptr) {
    Eigen::VectorXd g;
    Eigen::MatrixXd a;
    d->p->gradients(xv, g, a);
    ++d->g_evals;
    for (unsigned i = 0; i < n; ++i) grad[i] = g(i);
  }
  return f;
}

// NLopt wants h(x) = 0 and fc(x) <= 0: equalities as they are, inequalities negated.
template <bool kEquality>
void nlopt_constraints(
    unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto* d = static_cast<NloptData*>(data);
  const Eigen::Map<const Eigen::VectorXd> xv(x, n);
  double f = 0.0;
  Eigen::VectorXd c;
  d->p->functions(xv, f, c);
  const int offset = kEquality ? 0 : d->p->num_equalities;
  const double sign = kEquality ? 1.0 : -1.0;
  for (unsigned i = 0; i < m; ++i) result[i] = sign * c(offset + static_cast<int>(i));
  if (grad != nullptr) {
    Eigen::VectorXd g;
    Eigen::MatrixXd a;
    d->p->gradients(xv, g, a);
    for (unsigned i = 0; i < m; ++i)
      for (unsigned j = 0; j < n; ++j) grad[i * n + j] = sign * a(offset + static_cast<int>(i), j);
  }
}

Row run_nlopt(const HsProblem& p) {
  const auto n = static_cast<unsigned>(p.n);
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, n);
  NloptData data{&p};
  nlopt_set_min_objective(opt, nlopt_objective, &data);
  std::vector<double> lower(n), upper(n), x(n);
  for (unsigned i = 0; i < n; ++i) {
    lower[i] = std::isfinite(p.lower(i)) ? p.lower(i) : -HUGE_VAL;
    upper[i] = std::isfinite(p.upper(i)) ? p.upper(i) : HUGE_VAL;
    x[i] = std::clamp(p.x0(i), p.lower(i), p.upper(i));
  }
  nlopt_set_lower_bounds(opt, lower.data());
  nlopt_set_upper_bounds(opt, upper.data());
  if (p.num_equalities > 0) {
    std::vector<double> tol(static_cast<std::size_t>(p.num_equalities), 1e-8);
    nlopt_add_equality_mconstraint(
        opt, static_cast<unsigned>(p.num_equalities), nlopt_constraints<true>, &data, tol.data());
  }
  if (p.num_inequalities > 0) {
    std::vector<double> tol(static_cast<std::size_t>(p.num_inequalities), 1e-8);
    nlopt_add_inequality_mconstraint(opt,
                                     static_cast<unsigned>(p.num_inequalities),
                                     nlopt_constraints<false>,
                                     &data,
                                     tol.data());
  }
  nlopt_set_ftol_rel(opt, 1e-6);  // as tomp's accuracy = 1e-6 (relative)
  nlopt_set_xtol_rel(opt, 1e-6);
  nlopt_set_maxeval(opt, 2000);
  double f = 0.0;
  const nlopt_result result = nlopt_optimize(opt, x.data(), &f);
  nlopt_destroy(opt);
  Row row;
  row.status = nlopt_result_to_string(result);
  Eigen::VectorXd c;
  const Eigen::Map<const Eigen::VectorXd> xv(x.data(), p.n);
  p.functions(xv, f, c);
  row.f = f;
  row.function_evaluations = data.f_evals;
  row.gradient_evaluations = data.g_evals;
  row.iterations = data.g_evals;
  row.solved = result > 0 && tomp::testing::hs_solved(p, f, tomp::testing::hs_max_violation(p, c));
  return row;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  const bool smoke = argc > 1 && std::strcmp(argv[1], "--smoke") == 0;
  auto problems = tomp::testing::hs_problems();
  if (smoke) problems.resize(6);
  fmt::print(
      "SLSQP on the Hock-Schittkowski set (analytic gradients, x0 clipped into the bounds)\n");
  fmt::print("{:<6} | {:<16} {:>14} {:>14} {:>4} {:>4} {:>4} | {:<16} {:>14} {:>4} {:>4}\n",
             "prob",
             "tomp status",
             "f",
             "f*",
             "it",
             "fe",
             "ge",
             "NLopt status",
             "f",
             "fe",
             "ge");
  int ours = 0, theirs = 0, compared = 0, not_more = 0;
  for (const auto& p : problems) {
    const Row a = run_tomp(p);
    ours += a.solved;
#if defined(TOMP_HAVE_NLOPT)
    const Row b = run_nlopt(p);
    theirs += b.solved;
    ++compared;
    not_more += a.gradient_evaluations <= b.gradient_evaluations;
#else
    const Row b{"(no NLopt)"};
#endif
    fmt::print(
        "{:<6} | {:<16} {:>14.9g} {:>14.9g} {:>4} {:>4} {:>4} | {:<16} {:>14.9g} {:>4} {:>4}{}\n",
        p.name,
        a.status + (a.solved ? "" : "*"),
        a.f,
        p.f_star,
        a.iterations,
        a.function_evaluations,
        a.gradient_evaluations,
        b.status + (b.solved ? "" : "*"),
        b.f,
        b.function_evaluations,
        b.gradient_evaluations,
        "");
  }
  fmt::print("(* = not solved by the hs-problems.md criterion)\n");
  fmt::print("tomp: {} of {} problems solved\n", ours, problems.size());
#if defined(TOMP_HAVE_NLOPT)
  fmt::print("NLopt LD_SLSQP: {} of {} problems solved\n", theirs, problems.size());
  fmt::print(
      "tomp needs no more gradient evaluations (= iterations) than NLopt on {} of {} problems\n",
      not_more,
      compared);
#endif
  return ours == static_cast<int>(problems.size()) ? 0 : 1;
}
