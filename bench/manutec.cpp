// SPDX-License-Identifier: Apache-2.0
// Solve time, iterations and evaluations of the time-optimal Manutec r3 problem (Kraft 1994,
// Section 4.2), unconstrained and constrained, at 11, 21 and 41 knots from the plain guess
// (zero torques, tf = 1), with exact and forward-difference gradients side by side: the two
// methods alternate in every repetition; medians of the times and of the per-repetition
// ratio forward / exact.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <vector>

#include "examples/manutec_r3.hpp"

namespace {

using tomp::ocp::GradientMethod;
constexpr GradientMethod kMethods[] = {GradientMethod::kForward, GradientMethod::kExact};

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

double timed_solve(const tomp::ocp::Problem& problem,
                   GradientMethod gradients,
                   tomp::ocp::Solution& solution) {
  auto options = tomp::examples::manutec_r3_options();
  options.gradients = gradients;
  options.check_solution = false;
  const auto start = std::chrono::steady_clock::now();
  solution = tomp::ocp::solve(problem, options);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  const bool smoke = argc > 1 && std::strcmp(argv[1], "--smoke") == 0;
  const int repetitions = smoke ? 1 : 3;
  const std::vector<int> knot_counts = smoke ? std::vector<int>{6} : std::vector<int>{11, 21, 41};
  fmt::print(
      "Manutec r3, linear torques, ODE tol 1e-8, NLP tol 1e-6, from zero torques and tf = 1; "
      "forward and exact gradients alternate in each of {} repetitions; medians\n",
      repetitions);
  fmt::print("{:>13} {:>5} {:>8} {:>10} {:>10} {:>6} {:>6} {:>6} {:>10} {:>10}\n",
             "problem",
             "knots",
             "grads",
             "status",
             "tf",
             "iter",
             "fevals",
             "gevals",
             "rhs",
             "ms/solve");
  bool all_converged = true;
  for (const bool constrained : {false, true}) {
    for (const int knots : knot_counts) {
      const auto problem =
          tomp::examples::make_manutec_r3({.constrained = constrained, .knots = knots});
      std::vector<double> seconds[2];
      std::vector<double> ratios;
      tomp::ocp::Solution solutions[2];
      for (int r = 0; r < repetitions; ++r) {
        for (int m = 0; m < 2; ++m) {
          seconds[m].push_back(timed_solve(problem, kMethods[m], solutions[m]));
        }
        ratios.push_back(seconds[0].back() / seconds[1].back());
      }
      for (int m = 0; m < 2; ++m) {
        const auto& s = solutions[m];
        all_converged = all_converged && s.converged();
        fmt::print("{:>13} {:>5} {:>8} {:>10} {:>10.6f} {:>6} {:>6} {:>6} {:>10} {:>10.1f}\n",
                   constrained ? "constrained" : "unconstrained",
                   knots,
                   tomp::ocp::to_string(kMethods[m]),
                   tomp::ocp::to_string(s.status),
                   s.parameter("tf"),
                   s.iterations,
                   s.function_evaluations,
                   s.gradient_evaluations,
                   s.rhs_evaluations,
                   1e3 * median(seconds[m]));
      }
      fmt::print("{:>13} {:>5} forward/exact time ratio {:.2f}, tf difference {:.2e}\n",
                 "",
                 knots,
                 median(ratios),
                 solutions[0].parameter("tf") - solutions[1].parameter("tf"));
    }
  }
  fmt::print("all solves converged: {}\n", all_converged ? "yes" : "NO");
  return 0;
}
