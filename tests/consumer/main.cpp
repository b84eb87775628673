// SPDX-License-Identifier: Apache-2.0
// The consumer test's program: the README's example, built against the installed package, and a
// small NLP through the backend interface (with IPOPT when this tomp has it, so that a static
// libtomp's IPOPT dependency is linked).
#include <iostream>
#include <tomp/tomp.hpp>

int main() {
  tomp::ocp::Problem problem;
  problem.add_state("x", {.initial = 0.0, .final = 1.0});
  problem.add_state("y", {.initial = 0.0});
  problem.add_state("v", {.initial = 0.0});
  problem.add_control("theta", {.lower = -6.3, .upper = 6.3, .knots = 21});
  auto tb = problem.add_parameter("tB", {.guess = 2.0, .lower = 0.0, .upper = 10.0});
  problem.set_final_time(tb);
  problem.set_dynamics([](const auto&, const auto& z, const auto& u, const auto&, auto& dz) {
    using std::cos, std::sin;
    dz[0] = z[2] * cos(u[0]);
    dz[1] = z[2] * sin(u[0]);
    dz[2] = sin(u[0]);
  });
  problem.set_mayer_cost([](const auto& end) { return end.parameter(0); });
  problem.add_path_constraint(
      "y <= 0.4x + 0.2",
      [](const auto&, const auto& z, const auto&, const auto&) { return 0.4 * z[0] + 0.2 - z[1]; },
      {.lower = 0.0});
  const auto solution = tomp::ocp::solve(problem, {.tolerance = 1e-6, .ode_tolerance = 1e-8});
  std::cout << "tomp " << tomp::kVersion << ": " << solution.brief_report() << "\n";

  // min (x0 - 2)^2 + x1^2 s.t. x0^2 + x1^2 = 1: x* = (1, 0), f* = 1.
  tomp::nlp::NlpProblem nlp{2, 1, 0, {}, {}, {}, {}};
  nlp.functions = [](const Eigen::VectorXd& x, double& f, Eigen::VectorXd& c) {
    f = (x[0] - 2.0) * (x[0] - 2.0) + x[1] * x[1];
    c[0] = x.squaredNorm() - 1.0;
    return true;
  };
  tomp::nlp::SolverOptions options;
  if (tomp::nlp::is_available(tomp::nlp::NlpSolver::kIpopt)) {
    options.solver = tomp::nlp::NlpSolver::kIpopt;
  }
  const auto summary = tomp::nlp::minimize(nlp, Eigen::Vector2d(0.5, 0.5), options);
  std::cout << summary.brief_report() << "\n";
  const bool nlp_ok = summary.converged() && std::abs(summary.objective - 1.0) < 1e-5;
  return nlp_ok && solution.converged() && std::abs(solution.parameter("tB") - 1.795) < 2e-3 ? 0
                                                                                             : 1;
}
