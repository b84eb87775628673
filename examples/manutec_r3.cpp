// SPDX-License-Identifier: Apache-2.0
// Time-optimal motion of the Manutec r3 robot (Kraft 1994, Section 4.2): the unconstrained
// problem (torque limits only) and the constrained one (also the hardware angle and speed
// limits as state bounds on the communication grid), with the paper's settings (linear
// torques, NLP accuracy 1e-6, ODE tolerance 1e-8, exact gradients).
//
// The start needs no knowledge of the answer: zero torques and tf = 1 on the coarsest grid,
// then warm starts onto finer grids (6 -> 11 -> 21 -> 41 knots by default). Each solution is
// re-simulated on 2001 points (the a-posteriori check) to show how far the speed limits are
// exceeded between the communication points.
//
//   manutec_r3                      the chain for both problems
//   manutec_r3 --knots 6,11,21      another chain
//   manutec_r3 --cold               every grid from the plain guess instead of the chain
//   manutec_r3 --refine 1e-3        also solve_refined on every grid of the constrained chain
//   manutec_r3 --load-study         tf for L = 0, 5, 10, 15 kg at 11 and 21 knots (a table)
//   manutec_r3 --forward            forward-difference gradients instead of exact ones
//   manutec_r3 --log                one line per SLSQP iteration on stderr
//
// The paper reports tf = 0.599 s (unconstrained) and 0.848 s (constrained, a coarser grid).
#include "manutec_r3.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using tomp::examples::make_manutec_r3;
using tomp::examples::ManutecR3Model;
using tomp::examples::ManutecR3Setup;

struct Arguments {
  std::vector<int> knots = {6, 11, 21, 41};
  bool cold = false;
  double refine_tolerance = 0.0;  // 0: no refinement
  bool load_study = false;
  bool forward = false;
  bool log = false;
};

Arguments parse(int argc, char** argv) {
  Arguments args;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        throw std::invalid_argument(arg + " needs a value");
      }
      return argv[++i];
    };
    if (arg == "--knots") {
      args.knots.clear();
      std::stringstream list(next());
      for (std::string item; std::getline(list, item, ',');) args.knots.push_back(std::stoi(item));
    } else if (arg == "--cold") {
      args.cold = true;
    } else if (arg == "--refine") {
      args.refine_tolerance = std::stod(next());
    } else if (arg == "--load-study") {
      args.load_study = true;
    } else if (arg == "--forward") {
      args.forward = true;
    } else if (arg == "--log") {
      args.log = true;
    } else {
      throw std::invalid_argument("unknown argument " + arg);
    }
  }
  return args;
}

/// The largest excess of a speed limit on the check's grid, absolute [rad/s] and relative to
/// the limit, and which joint.
struct SpeedExcess {
  double absolute = 0.0;
  double relative = 0.0;
  std::string joint = "-";
};

SpeedExcess speed_excess(const tomp::ocp::Solution& solution) {
  SpeedExcess excess;
  for (const auto& entry : solution.check.constraints) {
    if (entry.name.rfind("qd", 0) != 0 || entry.worst_violation <= 0.0) {
      continue;
    }
    const double relative = entry.worst_violation / std::abs(entry.worst_bound);
    if (relative > excess.relative) {
      excess = {entry.worst_violation, relative, entry.name.substr(0, 3)};
    }
  }
  return excess;
}

tomp::ocp::SolveOptions solve_options(const Arguments& args) {
  auto options = tomp::examples::manutec_r3_options();
  options.check_refinement = 50;  // (41 - 1) * 50 + 1 = 2001 samples
  if (args.forward) {
    options.gradients = tomp::ocp::GradientMethod::kForward;
  }
  if (args.log) {
    options.log = &std::cerr;
  }
  return options;
}

/// Solves the problem on each grid of the chain (warm started from the previous grid unless
/// cold) and prints one row per grid. Returns false when a solve does not converge.
bool run_chain(const Arguments& args, bool constrained) {
  const auto options = solve_options(args);
  fmt::print("\n{} problem, {} ({})\n",
             constrained ? "Constrained" : "Unconstrained",
             args.cold ? "every grid from zero torques and tf = 1"
                       : "chain from zero torques and tf = 1, warm starts onto finer grids",
             args.forward ? "forward differences" : "exact gradients");
  fmt::print("{:>5} {:>10} {:>11} {:>6} {:>7} {:>7} {:>9}   {}\n",
             "knots",
             "status",
             "tf [s]",
             "iter",
             "f eval",
             "g eval",
             "time [s]",
             constrained ? "speed limit excess on 2001 points" : "");
  bool ok = true;
  int total_iterations = 0;
  double total_seconds = 0.0;
  tomp::ocp::Solution previous;
  for (std::size_t k = 0; k < args.knots.size(); ++k) {
    const auto problem = make_manutec_r3({.constrained = constrained, .knots = args.knots[k]});
    const auto solution = (k == 0 || args.cold) ? tomp::ocp::solve(problem, options)
                                                : tomp::ocp::solve(problem, previous, options);
    ok = ok && solution.converged();
    total_iterations += solution.iterations;
    total_seconds += solution.solve_seconds;
    std::string excess_text;
    if (constrained) {
      const auto excess = speed_excess(solution);
      excess_text = fmt::format(
          "{} by {:.3e} rad/s ({:.2f} %)", excess.joint, excess.absolute, 100 * excess.relative);
    }
    fmt::print("{:>5} {:>10} {:>11.6f} {:>6} {:>7} {:>7} {:>9.3f}   {}\n",
               args.knots[k],
               tomp::ocp::to_string(solution.status),
               solution.parameter("tf"),
               solution.iterations,
               solution.function_evaluations,
               solution.gradient_evaluations,
               solution.solve_seconds,
               excess_text);
    if (constrained && args.refine_tolerance > 0.0) {
      const auto refined = tomp::ocp::solve_refined(
          problem, solution, options, {.tolerance = args.refine_tolerance});
      const auto excess = speed_excess(refined.solution);
      fmt::print(
          "      refined to {:.1e}: tf {:.6f}, {} re-solves, {} iterations, {:.3f} s, "
          "{} extra points, {} by {:.3e} rad/s ({:.2f} %){}\n",
          args.refine_tolerance,
          refined.solution.parameter("tf"),
          refined.rounds.size() - 1,
          refined.total_iterations - refined.rounds.front().iterations,
          refined.total_seconds - refined.rounds.front().seconds,
          [&] {
            std::size_t n = 0;
            for (const auto& e : refined.extra_communication_points) n += e.points.size();
            return n;
          }(),
          excess.joint,
          excess.absolute,
          100 * excess.relative,
          refined.satisfied ? "" : " (tolerance NOT reached)");
      ok = ok && refined.solution.converged();
    }
    previous = solution;
  }
  fmt::print("{:>5} {:>10} {:>11} {:>6} {:>7} {:>7} {:>9.3f}\n",
             "all",
             "",
             "",
             total_iterations,
             "",
             "",
             total_seconds);
  if (constrained && previous.check.done) {
    std::cout << "last grid, a-posteriori check per constraint:\n" << previous.check.report();
  }
  return ok;
}

/// tf for loads 0, 5, 10, 15 kg, both problems, at 11 and 21 knots (chain 6 -> 11 -> 21).
bool run_load_study(const Arguments& args) {
  auto options = solve_options(args);
  options.check_solution = false;
  fmt::print("\nLoad study: tf [s] (chain 6 -> 11 -> 21 knots, linear torques)\n");
  fmt::print(
      "| L [kg] | unconstrained, 11 | unconstrained, 21 | constrained, 11 | constrained, 21 |\n");
  fmt::print("|---:|---:|---:|---:|---:|\n");
  bool ok = true;
  for (const double load : {0.0, 5.0, 10.0, 15.0}) {
    std::vector<double> tf;
    for (const bool constrained : {false, true}) {
      tomp::ocp::Solution previous;
      for (const int knots : {6, 11, 21}) {
        const auto problem =
            make_manutec_r3({.constrained = constrained, .load = load, .knots = knots});
        const auto solution = knots == 6 ? tomp::ocp::solve(problem, options)
                                         : tomp::ocp::solve(problem, previous, options);
        ok = ok && solution.converged();
        if (knots != 6) {
          tf.push_back(solution.converged() ? solution.parameter("tf") : NAN);
        }
        previous = solution;
      }
    }
    fmt::print(
        "| {:.0f} | {:.4f} | {:.4f} | {:.4f} | {:.4f} |\n", load, tf[0], tf[1], tf[2], tf[3]);
  }
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  Arguments args;
  try {
    args = parse(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "manutec_r3: " << e.what() << "\n";
    return 2;
  }
  fmt::print(
      "Manutec r3, time-optimal point-to-point motion (paper: tf = 0.599 s unconstrained, "
      "0.848 s constrained)\n");
  bool ok = true;
  if (args.load_study) {
    ok = run_load_study(args);
  } else {
    ok = run_chain(args, false);
    ok = run_chain(args, true) && ok;
  }
  return ok ? 0 : 1;
}
