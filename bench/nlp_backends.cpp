// SPDX-License-Identifier: Apache-2.0
// Benchmark: the two NLP backends behind tomp's interface (nlp::minimize with SolverOptions),
// SLSQP (ours) and IPOPT (limited-memory Hessian, MUMPS), on the Hock–Schittkowski set of
// tests/nlp/hs_problems.hpp with the same analytic gradients, start and default options.
// One row per problem: status, iterations, gradient evaluations and the median wall time of
// several repetitions of each backend (same run); the last lines total them and give the time
// ratio IPOPT / SLSQP. --smoke runs a few problems once.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <string>
#include <vector>

#include "../tests/nlp/hs_problems.hpp"
#include "tomp/nlp/minimize.hpp"

namespace {

using tomp::testing::HsProblem;

struct Row {
  std::string status;
  int iterations = -1, gradient_evaluations = -1;
  double seconds = 0.0;  // median
  bool solved = false;
};

Row run(const HsProblem& p, tomp::nlp::NlpSolver solver, int repetitions) {
  const tomp::nlp::NlpProblem q = tomp::testing::nlp_problem_of(p);
  const tomp::nlp::SolverOptions options{.solver = solver};
  std::vector<double> times;
  Row row;
  for (int r = 0; r < repetitions; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const auto s = tomp::nlp::minimize(q, p.x0, options);
    times.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    row.status = std::string(tomp::nlp::to_string(s.status));
    row.iterations = s.iterations;
    row.gradient_evaluations = s.gradient_evaluations;
    double f = 0.0;
    Eigen::VectorXd c(p.m());
    p.functions(s.x, f, c);
    row.solved =
        s.converged() && tomp::testing::hs_solved(p, f, tomp::testing::hs_max_violation(p, c));
  }
  std::nth_element(times.begin(), times.begin() + static_cast<long>(times.size() / 2), times.end());
  row.seconds = times[times.size() / 2];
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  const bool smoke = argc > 1 && std::strcmp(argv[1], "--smoke") == 0;
  if (!tomp::nlp::is_available(tomp::nlp::NlpSolver::kIpopt)) {
    fmt::print("nlp_backends: built without IPOPT, nothing to compare\n");
    return 0;
  }
  const int repetitions = smoke ? 1 : 21;
  auto problems = tomp::testing::hs_problems();
  if (smoke) problems.resize(3);
  fmt::print("{:<6} | {:<20} {:>4} {:>4} {:>10} | {:<20} {:>4} {:>4} {:>10}\n",
             "",
             "SLSQP status",
             "it",
             "ge",
             "median/ms",
             "IPOPT status",
             "it",
             "ge",
             "median/ms");
  int solved[2] = {0, 0}, iterations[2] = {0, 0}, gradients[2] = {0, 0};
  double seconds[2] = {0.0, 0.0};
  for (const auto& p : problems) {
    const Row rows[2] = {run(p, tomp::nlp::NlpSolver::kSlsqp, repetitions),
                         run(p, tomp::nlp::NlpSolver::kIpopt, repetitions)};
    fmt::print("{:<6}", p.name);
    for (int k = 0; k < 2; ++k) {
      const auto& r = rows[k];
      fmt::print(" | {:<20} {:>4} {:>4} {:>10.3f}",
                 r.status + (r.solved ? "" : "*"),
                 r.iterations,
                 r.gradient_evaluations,
                 1e3 * r.seconds);
      solved[k] += r.solved ? 1 : 0;
      iterations[k] += r.iterations;
      gradients[k] += r.gradient_evaluations;
      seconds[k] += r.seconds;
    }
    fmt::print("\n");
  }
  for (int k = 0; k < 2; ++k) {
    fmt::print(
        "{}: {} of {} solved (* = not solved to f*), {} iterations, {} gradient "
        "evaluations, {:.3f} ms (sum of the medians of {} repetitions)\n",
        k == 0 ? "SLSQP" : "IPOPT",
        solved[k],
        problems.size(),
        iterations[k],
        gradients[k],
        1e3 * seconds[k],
        repetitions);
  }
  fmt::print("time ratio IPOPT / SLSQP: {:.2f}\n", seconds[1] / seconds[0]);
  return 0;
}
