// SPDX-License-Identifier: Apache-2.0
// The node states' guesses of multiple shooting (a white-box test of the transcription):
// a simulation of the control guess, the straight line where that simulation fails, the
// user's value, function of time or values, clipped into the state bounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tomp/tomp.hpp>

#include "examples/brachistochrone.hpp"
#include "src/ocp/evaluator.hpp"
#include "src/ocp/transcription.hpp"

namespace {

using tomp::ocp::Problem;
using tomp::ocp::SolveOptions;
using tomp::ocp::detail::Transcription;

SolveOptions multiple() {
  return {.ode_tolerance = 1e-10, .transcription = tomp::ocp::TranscriptionMethod::kMultiple};
}

/// The guess of state i at node q, physical.
double node_guess(const Transcription& tr, int q, int i) {
  const int j = tr.node_variable(q, i);
  return tr.guess()[j] * tr.scale()[j];
}

double node_time(const Transcription& tr, int q) {
  return tr.breakpoints()[static_cast<std::size_t>(tr.node_breakpoint(q))];
}

TEST(StateGuess, SimulatesTheControlGuess) {
  // θ = 0.4 everywhere, t_B = 2: v = sin θ t, x = sin θ cos θ t²/2, y = sin² θ t²/2.
  const Problem problem = tomp::examples::make_brachistochrone({.theta_guess = 0.4});
  const Transcription tr(problem, multiple());
  ASSERT_EQ(tr.num_nodes(), 20);
  for (int q = 1; q < tr.num_nodes(); ++q) {
    const double t = 2.0 * node_time(tr, q);
    EXPECT_NEAR(node_guess(tr, q, 0), std::sin(0.4) * std::cos(0.4) * t * t / 2, 1e-8);
    EXPECT_NEAR(node_guess(tr, q, 1), std::sin(0.4) * std::sin(0.4) * t * t / 2, 1e-8);
    EXPECT_NEAR(node_guess(tr, q, 2), std::sin(0.4) * t, 1e-8);
  }
}

Problem blow_up() {
  // z' = z² from z(0) = 1 blows up at t = 1 of [0, 2]; z(2) = 3 is the fixed final value.
  Problem problem;
  problem.add_state("z", {.initial = 1.0, .final = 3.0});
  problem.add_control("u", {.knots = 11});
  problem.set_final_time(2.0);
  problem.set_dynamics([](const auto&, const auto& z, const auto& u, const auto&, auto& dz) {
    dz[0] = z[0] * z[0] + 0.0 * u[0];
  });
  problem.set_lagrange_cost(
      [](const auto&, const auto&, const auto& u, const auto&) { return u[0] * u[0]; });
  return problem;
}

TEST(StateGuess, TheLineWhereTheSimulationFails) {
  const Problem problem = blow_up();  // the transcription refers to it
  const Transcription tr(problem, multiple());
  ASSERT_EQ(tr.num_nodes(), 10);
  for (int q = 1; q < tr.num_nodes(); ++q) {
    const double s = node_time(tr, q);
    const double t = 2.0 * s;
    if (t < 0.9) {
      EXPECT_NEAR(node_guess(tr, q, 0), 1.0 / (1.0 - t), 1e-6) << "t = " << t;
    } else if (t > 1.0) {
      EXPECT_DOUBLE_EQ(node_guess(tr, q, 0), 1.0 + 2.0 * s) << "t = " << t;
    }
  }
}

TEST(StateGuess, TheUsersGuessClippedIntoTheBounds) {
  Problem problem = tomp::examples::make_brachistochrone();
  problem.set_state_guess(tomp::ocp::State{0}, [](double t) { return 0.25 * t; });
  problem.set_state_guess(tomp::ocp::State{1}, 0.3);
  problem.set_state_guess(tomp::ocp::State{2}, std::vector<double>{0.0, 2.0});
  const Transcription tr(problem, multiple());
  for (int q = 1; q < tr.num_nodes(); ++q) {
    const double s = node_time(tr, q);
    EXPECT_DOUBLE_EQ(node_guess(tr, q, 0), 0.25 * 2.0 * s);  // t = t_B s, t_B guess 2
    EXPECT_DOUBLE_EQ(node_guess(tr, q, 1), 0.3);
    EXPECT_NEAR(node_guess(tr, q, 2), 2.0 * s, 1e-15);
  }
  EXPECT_TRUE(tr.warnings().empty());

  Problem bounded;
  bounded.add_state("z", {.initial = 0.0, .lower = -1.0, .upper = 1.0});
  bounded.add_control("u", {.knots = 5});
  bounded.set_dynamics(
      [](const auto&, const auto&, const auto& u, const auto&, auto& dz) { dz[0] = u[0]; });
  bounded.set_lagrange_cost(
      [](const auto&, const auto&, const auto& u, const auto&) { return u[0] * u[0]; });
  bounded.set_state_guess(tomp::ocp::State{0}, 5.0);
  const Transcription clipped(bounded, multiple());
  EXPECT_EQ(node_guess(clipped, 2, 0), 1.0);
  EXPECT_EQ(clipped.warnings().size(), 3U);  // one per interior node
  EXPECT_THROW(bounded.set_state_guess(tomp::ocp::State{0}, std::vector<double>{1.0}),
               tomp::InvalidArgument);
}

}  // namespace

namespace {

TEST(JacobianStructure, HoldsEveryNonzeroOfTheDenseJacobian) {
  using tomp::control::Interpolation;
  for (const auto order :
       {Interpolation::kLinear, Interpolation::kConstant, Interpolation::kCubic}) {
    for (const int segments : {0, 7}) {
      SCOPED_TRACE(::testing::Message()
                   << "order " << static_cast<int>(order) << ", segments " << segments);
      const Problem problem = tomp::examples::make_brachistochrone(
          {.knots = 11, .order = order, .theta_guess = 0.4, .constraint_points = 23});
      SolveOptions options = multiple();
      options.shooting_segments = segments;
      const Transcription tr(problem, options);
      tomp::ocp::detail::Evaluator evaluator(tr, options, tomp::ocp::GradientMethod::kExact);
      Eigen::VectorXd g;
      Eigen::MatrixXd jacobian;
      ASSERT_TRUE(evaluator.gradients(tr.guess(), g, jacobian)) << evaluator.message();
      const auto structure = tr.jacobian_structure();
      ASSERT_EQ(static_cast<Eigen::Index>(structure.size()), jacobian.rows());
      std::size_t entries = 0;
      for (Eigen::Index r = 0; r < jacobian.rows(); ++r) {
        const auto& columns = structure[static_cast<std::size_t>(r)];
        entries += columns.size();
        for (Eigen::Index j = 0; j < jacobian.cols(); ++j) {
          if (jacobian(r, j) != 0.0) {
            EXPECT_TRUE(std::binary_search(columns.begin(), columns.end(), static_cast<int>(j)))
                << tr.row_name(static_cast<int>(r)) << " / "
                << tr.variable_name(static_cast<int>(j));
          }
        }
      }
      // Sparse: far from the dense count for local controls.
      if (order != Interpolation::kCubic) {
        EXPECT_LT(entries, static_cast<std::size_t>(jacobian.size()) / 2);
      }
    }
  }
}

}  // namespace
