// SPDX-License-Identifier: Apache-2.0
// Solve time, iterations and evaluations of the time-optimal Manutec r3 problem (Kraft 1994,
// Section 4.2), unconstrained and constrained, at 11, 21 and 41 knots from the plain guess
// (zero torques, tf = 1), side by side: the C++ model (examples/manutec_r3.hpp) with
// forward-difference and with exact gradients, and the problem file
// (examples/manutec-r3*.toml, the model as compiled expressions) with exact gradients. The
// variants alternate in every repetition; medians of the times and of the per-repetition
// ratios forward / exact and file / C++.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <tomp/loader/problem_file.hpp>
#include <vector>

#include "examples/manutec_r3.hpp"

namespace {

using tomp::ocp::GradientMethod;

struct Variant {
  const char* name;
  GradientMethod gradients;
  bool from_file;
};
constexpr Variant kVariants[] = {{"C++ forward", GradientMethod::kForward, false},
                                 {"C++ exact", GradientMethod::kExact, false},
                                 {".toml exact", GradientMethod::kExact, true}};
constexpr int kNumVariants = 3;

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

/// The problem file with every control on `knots` equally spaced knots.
tomp::ocp::Problem file_problem(bool constrained, int knots) {
  const auto path = std::filesystem::path(TOMP_SOURCE_DIR) / "examples" /
                    (constrained ? "manutec-r3-constrained.toml" : "manutec-r3.toml");
  auto problem =
      std::get<tomp::loader::OcpFile>(tomp::loader::load_problem_file(path).content).problem;
  for (int c = 0; c < static_cast<int>(problem.controls().size()); ++c) {
    problem.set_control_grid(tomp::ocp::Control{c}, tomp::control::KnotGrid::uniform(knots));
  }
  return problem;
}

double timed_solve(const tomp::ocp::Problem& problem,
                   GradientMethod gradients,
                   tomp::ocp::Solution& solution) {
  // The file states the same options as manutec_r3_options(); the C++ ones serve both.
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
      "the variants alternate in each of {} repetitions; medians\n",
      repetitions);
  fmt::print("{:>13} {:>5} {:>12} {:>10} {:>10} {:>6} {:>6} {:>6} {:>10} {:>10}\n",
             "problem",
             "knots",
             "variant",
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
      const tomp::ocp::Problem problems[2] = {
          tomp::examples::make_manutec_r3({.constrained = constrained, .knots = knots}),
          file_problem(constrained, knots)};
      std::vector<double> seconds[kNumVariants];
      std::vector<double> forward_ratios, file_ratios;
      tomp::ocp::Solution solutions[kNumVariants];
      for (int r = 0; r < repetitions; ++r) {
        for (int v = 0; v < kNumVariants; ++v) {
          seconds[v].push_back(timed_solve(
              problems[kVariants[v].from_file ? 1 : 0], kVariants[v].gradients, solutions[v]));
        }
        forward_ratios.push_back(seconds[0].back() / seconds[1].back());
        file_ratios.push_back(seconds[2].back() / seconds[1].back());
      }
      for (int v = 0; v < kNumVariants; ++v) {
        const auto& s = solutions[v];
        all_converged = all_converged && s.converged();
        fmt::print("{:>13} {:>5} {:>12} {:>10} {:>10.6f} {:>6} {:>6} {:>6} {:>10} {:>10.1f}\n",
                   constrained ? "constrained" : "unconstrained",
                   knots,
                   kVariants[v].name,
                   tomp::ocp::to_string(s.status),
                   s.parameter("tf"),
                   s.iterations,
                   s.function_evaluations,
                   s.gradient_evaluations,
                   s.rhs_evaluations,
                   1e3 * median(seconds[v]));
      }
      fmt::print(
          "{:>13} {:>5} time ratios forward/exact {:.2f}, file/C++ {:.2f}; tf forward - exact "
          "{:.2e}, file - C++ {:.2e}, |x file - x C++| {:.2e}\n",
          "",
          knots,
          median(forward_ratios),
          median(file_ratios),
          solutions[0].parameter("tf") - solutions[1].parameter("tf"),
          solutions[2].parameter("tf") - solutions[1].parameter("tf"),
          (solutions[2].x - solutions[1].x).lpNorm<Eigen::Infinity>());
    }
  }
  fmt::print("all solves converged: {}\n", all_converged ? "yes" : "NO");
  return 0;
}
