// SPDX-License-Identifier: Apache-2.0
// The sparse derivatives tomp hands IPOPT. The Jacobian of multiple shooting: its structure
// (by columns) holds every nonzero of the dense Jacobian, and the sparse values equal the
// dense Jacobian's at those positions, for exact gradients and for differences, on problems
// with several segments, free times and path constraints (pointwise and integral). The exact
// Hessian of the Lagrangian (Transcription::hessian_coloring, Evaluator::lagrangian_hessian):
// against a column-by-column reference (Richardson-extrapolated central differences of the
// exact Lagrangian gradient, each perturbed point simulated with its own steps), its structure
// holds every nonzero of that reference, its values agree, the coloring is much smaller than n
// for multiple shooting, and threads do not change a bit; in single and multiple shooting,
// with free times, path constraints (pointwise, integral), boundary conditions and every
// control interpolation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <tomp/loader/problem_file.hpp>
#include <tomp/tomp.hpp>

#include "examples/brachistochrone.hpp"
#include "src/ocp/evaluator.hpp"
#include "src/ocp/transcription.hpp"

namespace {

namespace fs = std::filesystem;
constexpr double kAgreement = 1e-4;  // relative to the largest entry, see reference_hessian
using tomp::ocp::GradientMethod;
using tomp::ocp::Problem;
using tomp::ocp::SolveOptions;
using tomp::ocp::TranscriptionMethod;
using tomp::ocp::detail::Evaluator;
using tomp::ocp::detail::HessianColoring;
using tomp::ocp::detail::JacobianColumns;
using tomp::ocp::detail::Transcription;

SolveOptions multiple(SolveOptions options, int segments) {
  options.transcription = tomp::ocp::TranscriptionMethod::kMultiple;
  options.shooting_segments = segments;
  return options;
}

// A point away from the guess (every variable moved inside its bounds), so that the
// derivatives are not those of a special start (e.g. theta = 0 everywhere).
Eigen::VectorXd moved(const Transcription& tr) {
  Eigen::VectorXd x = tr.guess();
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    const double shift = 0.05 * std::sin(1.0 + 0.7 * static_cast<double>(j));
    x[j] = std::clamp(x[j] + shift, tr.lower()[j], tr.upper()[j]);
  }
  return x;
}

SolveOptions hessian_options(SolveOptions options, TranscriptionMethod method, int segments) {
  options.transcription = method;
  options.shooting_segments = segments;
  options.ode_tolerance = 1e-11;  // a smooth reference: adaptive-step noise far below 1e-6
  return options;
}

void expect_sparse_equals_dense(const Problem& problem,
                                const SolveOptions& options,
                                GradientMethod method,
                                bool expect_sparse) {
  const Transcription tr(problem, options);
  ASSERT_GT(tr.num_nodes(), 2);
  const JacobianColumns columns = tr.jacobian_columns();
  const int n = tr.num_variables();
  const int m = tr.num_equalities() + tr.num_inequalities();
  ASSERT_EQ(static_cast<int>(columns.starts.size()), n + 1);
  ASSERT_EQ(columns.starts.back(), static_cast<int>(columns.rows.size()));
  const std::vector<int> entry_columns = columns.entry_columns();
  ASSERT_EQ(entry_columns.size(), columns.rows.size());
  for (const Eigen::VectorXd& x : {tr.guess(), moved(tr)}) {
    Evaluator dense_evaluator(tr, options, method);
    Evaluator sparse_evaluator(tr, options, method);
    Eigen::VectorXd g, g_sparse, values;
    Eigen::MatrixXd jacobian;
    ASSERT_TRUE(dense_evaluator.gradients(x, g, jacobian)) << dense_evaluator.message();
    ASSERT_TRUE(sparse_evaluator.sparse_gradients(x, columns, g_sparse, values))
        << sparse_evaluator.message();
    ASSERT_EQ(values.size(), static_cast<Eigen::Index>(columns.rows.size()));
    // The same computations: bit for bit.
    EXPECT_EQ(g_sparse, g);
    Eigen::MatrixXd scattered = Eigen::MatrixXd::Zero(m, n);
    for (std::size_t k = 0; k < columns.rows.size(); ++k) {
      const int r = columns.rows[k];
      const int j = entry_columns[k];
      ASSERT_EQ(scattered(r, j), 0.0) << "entry repeated: " << tr.row_name(r);
      if (k > 0 && entry_columns[k - 1] == j) {
        ASSERT_LT(columns.rows[k - 1], r);
      }
      EXPECT_EQ(values[static_cast<Eigen::Index>(k)], jacobian(r, j))
          << tr.row_name(r) << " / " << tr.variable_name(j);
      scattered(r, j) = values[static_cast<Eigen::Index>(k)];
      if (scattered(r, j) == 0.0) scattered(r, j) = 1e-300;  // marks a present entry
    }
    // Every nonzero of the dense Jacobian lies inside the structure.
    int outside = 0;
    for (int r = 0; r < m; ++r) {
      for (int j = 0; j < n; ++j) {
        if (jacobian(r, j) != 0.0 && scattered(r, j) == 0.0) {
          ++outside;
          ADD_FAILURE() << "nonzero outside the structure: " << tr.row_name(r) << " / "
                        << tr.variable_name(j) << " = " << jacobian(r, j);
        }
      }
    }
    EXPECT_EQ(outside, 0);
    if (expect_sparse) {
      // Block sparse: far from dense.
      EXPECT_LT(columns.rows.size(), static_cast<std::size_t>(m) * n / 2);
    }
  }
}

TEST(MultipleShootingSparse, BrachistochroneExactAndDifferences) {
  using tomp::control::Interpolation;
  for (const auto order :
       {Interpolation::kLinear, Interpolation::kConstant, Interpolation::kCubic}) {
    for (const int segments : {0, 7}) {
      for (const auto method : {GradientMethod::kExact, GradientMethod::kCentral}) {
        SCOPED_TRACE(::testing::Message() << "order " << static_cast<int>(order) << ", segments "
                                          << segments << ", method " << static_cast<int>(method));
        const Problem problem = tomp::examples::make_brachistochrone(
            {.knots = 11, .order = order, .theta_guess = 0.4, .constraint_points = 23});
        expect_sparse_equals_dense(problem,
                                   multiple(tomp::examples::brachistochrone_options(), segments),
                                   method,
                                   order != Interpolation::kCubic);
      }
    }
  }
}

TEST(MultipleShootingSparse, IntegralPathConstraint) {
  const Problem problem = tomp::examples::make_brachistochrone(
      {.knots = 11, .theta_guess = 0.4, .constraint_method = tomp::ocp::PathMethod::kIntegral});
  expect_sparse_equals_dense(problem,
                             multiple(tomp::examples::brachistochrone_options(), 0),
                             GradientMethod::kExact,
                             true);
}

// Shared dual directions with a Lagrange term, a Mayer term and maximize together: the
// objective's derivative of each variable of a shared direction is the sum of its
// segments' integrals (negated), bit for bit the dense one.
TEST(MultipleShootingSparse, LagrangeAndMayerTermsMaximized) {
  for (const bool maximize : {false, true}) {
    SCOPED_TRACE(::testing::Message() << "maximize " << maximize);
    Problem problem = tomp::examples::make_brachistochrone(
        {.knots = 11, .theta_guess = 0.4, .constraint_points = 23});
    problem.set_lagrange_cost([](const auto&, const auto& z, const auto& u, const auto&) {
      return 0.1 * u[0] * u[0] + 0.01 * z[2] * z[2];
    });
    problem.set_maximize(maximize);
    expect_sparse_equals_dense(problem,
                               multiple(tomp::examples::brachistochrone_options(), 7),
                               GradientMethod::kExact,
                               true);
  }
}

// The shared directions integrate fewer segments than chunks of consecutive variables (the
// dense path): one dual run over the segments instead of overlapping chunks.
TEST(MultipleShootingSparse, SharedDirectionsIntegrateLess) {
  const Problem problem = tomp::examples::make_brachistochrone({.constrained = true, .knots = 21});
  const SolveOptions options = multiple(tomp::examples::brachistochrone_options(), 0);
  const Transcription tr(problem, options);
  const JacobianColumns columns = tr.jacobian_columns();
  Evaluator dense(tr, options, GradientMethod::kExact);
  Evaluator sparse(tr, options, GradientMethod::kExact);
  const Eigen::VectorXd x = moved(tr);
  double f = 0.0;
  Eigen::VectorXd c, g, values;
  Eigen::MatrixXd jacobian;
  ASSERT_TRUE(dense.functions(x, f, c));
  ASSERT_TRUE(sparse.functions(x, f, c));
  const long dense_before = dense.rhs_evaluations(), sparse_before = sparse.rhs_evaluations();
  ASSERT_TRUE(dense.gradients(x, g, jacobian));
  ASSERT_TRUE(sparse.sparse_gradients(x, columns, g, values));
  EXPECT_LT(2 * (sparse.rhs_evaluations() - sparse_before),
            1.5 * static_cast<double>(dense.rhs_evaluations() - dense_before));
}

// Files with free final times, path constraints, state bounds, boundary conditions, Lagrange
// terms (S1, S6, S11).
class MultipleShootingSparseFile : public testing::TestWithParam<const char*> {};

TEST_P(MultipleShootingSparseFile, SparseValuesEqualTheDenseJacobian) {
  const fs::path path = fs::path(TOMP_SOURCE_DIR) / "tests/data" / GetParam();
  const auto loaded = tomp::loader::load_problem_file(path);
  const auto& ocp = std::get<tomp::loader::OcpFile>(loaded.content);
  for (const int segments : {0, 5}) {
    SCOPED_TRACE(::testing::Message() << "segments " << segments);
    expect_sparse_equals_dense(
        ocp.problem, multiple(ocp.options, segments), GradientMethod::kExact, false);
  }
}

INSTANTIATE_TEST_SUITE_P(TestData,
                         MultipleShootingSparseFile,
                         testing::Values("S1-bryson-denham.toml",
                                         "S2-brachistochrone-free-tf.toml",
                                         "S6-rayleigh-unconstrained.toml",
                                         "S8-goddard-rocket.toml",
                                         "S9-robot-arm-min-time.toml",
                                         "S11-hanging-chain.toml",
                                         "S13-hang-glider.toml"));

// --- The exact Hessian of the Lagrangian ------------------------------------------------

// Weights of the constraints, neither all equal nor all of one sign.
Eigen::VectorXd weights_for(const Transcription& tr) {
  const int m = tr.num_equalities() + tr.num_inequalities();
  Eigen::VectorXd w(m);
  for (int r = 0; r < m; ++r) w[r] = 0.5 + std::cos(0.3 + 1.1 * r);
  return w;
}

// sigma g + J' w from the dense exact gradients at x.
Eigen::VectorXd lagrangian_gradient(Evaluator& evaluator,
                                    const Eigen::VectorXd& x,
                                    double sigma,
                                    const Eigen::VectorXd& w) {
  Eigen::VectorXd g;
  Eigen::MatrixXd jacobian;
  EXPECT_TRUE(evaluator.gradients(x, g, jacobian)) << evaluator.message();
  return sigma * g + jacobian.transpose() * w;
}

// The dense Hessian by central differences of the exact Lagrangian gradient, column by
// column, Richardson-extrapolated (error O(step^4)): no coloring, no structure, no replayed
// steps. Each point's own adaptive steps make it noisy (measured on the cubic-spline
// brachistochrone in single shooting: about 1e-9 / step relative, 1e-5 at step 1e-4), and
// the Goddard rocket's drag exp(-500 h) needs small steps (at step 1e-3 plain central
// differences were 2% off); hence steps 2e-4 and 1e-4, and kAgreement = 1e-4 relative. A
// wrong coloring or structure errs by O(1).
Eigen::MatrixXd reference_hessian(const Transcription& tr,
                                  const SolveOptions& options,
                                  const Eigen::VectorXd& x,
                                  double sigma,
                                  const Eigen::VectorXd& w) {
  Evaluator evaluator(tr, options, GradientMethod::kExact);
  const int n = tr.num_variables();
  Eigen::MatrixXd h(n, n);
  auto central = [&](int j, double step) {
    Eigen::VectorXd plus = x, minus = x;
    plus[j] += step;
    minus[j] -= step;
    return Eigen::VectorXd((lagrangian_gradient(evaluator, plus, sigma, w) -
                            lagrangian_gradient(evaluator, minus, sigma, w)) /
                           (2.0 * step));
  };
  for (int j = 0; j < n; ++j) {
    const double step = 2e-4 * std::max(1.0, std::abs(x[j]));
    h.col(j) = (4.0 * central(j, step / 2) - central(j, step)) / 3.0;
  }
  return 0.5 * (h + h.transpose());
}

void expect_hessian_matches(const Problem& problem,
                            const SolveOptions& options,
                            bool expect_few_groups) {
  const Transcription tr(problem, options);
  const int n = tr.num_variables();
  const JacobianColumns columns = tr.jacobian_columns();
  const HessianColoring coloring = tr.hessian_coloring();
  ASSERT_EQ(coloring.rows.size(), coloring.cols.size());
  ASSERT_EQ(coloring.entry_group.size(), coloring.rows.size());
  // Every variable lies in exactly one group.
  std::vector<int> seen(static_cast<std::size_t>(n), 0);
  for (const auto& group : coloring.groups) {
    for (const int j : group) ++seen[static_cast<std::size_t>(j)];
  }
  EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int k) { return k == 1; }));
  const double sigma = 0.7;
  const Eigen::VectorXd w = weights_for(tr);
  const Eigen::VectorXd x = moved(tr);
  Evaluator evaluator(tr, options, GradientMethod::kExact);
  Eigen::VectorXd values;
  ASSERT_TRUE(evaluator.lagrangian_hessian(x, sigma, w, columns, coloring, values))
      << evaluator.message();
  ASSERT_EQ(values.size(), static_cast<Eigen::Index>(coloring.rows.size()));
  const Eigen::MatrixXd reference = reference_hessian(tr, options, x, sigma, w);
  const double size = std::max(1.0, reference.cwiseAbs().maxCoeff());
  Eigen::MatrixXd present = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t k = 0; k < coloring.rows.size(); ++k) {
    const int i = coloring.rows[k], j = coloring.cols[k];
    ASSERT_GE(i, j) << "not in the lower triangle";
    ASSERT_EQ(present(i, j), 0.0) << "entry repeated";
    present(i, j) = present(j, i) = 1.0;
    EXPECT_NEAR(values[static_cast<Eigen::Index>(k)], reference(i, j), kAgreement * size)
        << tr.variable_name(i) << " / " << tr.variable_name(j);
  }
  // Every nonzero of the reference lies inside the structure (above its noise).
  int outside = 0;
  for (int j = 0; j < n; ++j) {
    for (int i = j; i < n; ++i) {
      if (present(i, j) == 0.0 && std::abs(reference(i, j)) > kAgreement * size) {
        ++outside;
        ADD_FAILURE() << "nonzero outside the structure: " << tr.variable_name(i) << " / "
                      << tr.variable_name(j) << " = " << reference(i, j);
      }
    }
  }
  EXPECT_EQ(outside, 0);
  if (expect_few_groups) {
    // Multiple shooting with local controls: far fewer gradient evaluations than variables.
    EXPECT_LT(coloring.groups.size(), static_cast<std::size_t>(n) / 2);
  }
}

TEST(MultipleShootingHessian, BrachistochroneEveryInterpolationBothTranscriptions) {
  using tomp::control::Interpolation;
  for (const auto order :
       {Interpolation::kLinear, Interpolation::kConstant, Interpolation::kCubic}) {
    for (const auto method : {TranscriptionMethod::kSingle, TranscriptionMethod::kMultiple}) {
      for (const int segments : {0, 7}) {
        if (method == TranscriptionMethod::kSingle && segments != 0) continue;
        SCOPED_TRACE(::testing::Message() << "order " << static_cast<int>(order) << ", method "
                                          << static_cast<int>(method) << ", segments " << segments);
        const Problem problem = tomp::examples::make_brachistochrone(
            {.knots = 11, .order = order, .theta_guess = 0.4, .constraint_points = 23});
        // Fixed RK4 steps: a reference without adaptive-step noise (a cubic spline moves
        // every step of single shooting; with DOPRI5 the reference was 1e-4 off). The
        // files below run DOPRI5, whose replayed steps the Hessian's differences use.
        SolveOptions options =
            hessian_options(tomp::examples::brachistochrone_options(), method, segments);
        options.integrator = tomp::ode::Method::kRk4;
        // A cubic spline's knot values act on every segment: a dense Hessian.
        expect_hessian_matches(
            problem,
            options,
            method == TranscriptionMethod::kMultiple && order != Interpolation::kCubic);
      }
    }
  }
}

TEST(MultipleShootingHessian, IntegralPathConstraint) {
  const Problem problem = tomp::examples::make_brachistochrone(
      {.knots = 11, .theta_guess = 0.4, .constraint_method = tomp::ocp::PathMethod::kIntegral});
  expect_hessian_matches(
      problem,
      hessian_options(tomp::examples::brachistochrone_options(), TranscriptionMethod::kMultiple, 0),
      true);
}

TEST(MultipleShootingHessian, ThreadsDoNotChangeABit) {
  const Problem problem = tomp::examples::make_brachistochrone(
      {.knots = 11, .theta_guess = 0.4, .constraint_points = 23});
  SolveOptions options =
      hessian_options(tomp::examples::brachistochrone_options(), TranscriptionMethod::kMultiple, 0);
  const Transcription tr(problem, options);
  const JacobianColumns columns = tr.jacobian_columns();
  const HessianColoring coloring = tr.hessian_coloring();
  Eigen::VectorXd one, two;
  Evaluator serial(tr, options, GradientMethod::kExact);
  ASSERT_TRUE(serial.lagrangian_hessian(moved(tr), 1.0, weights_for(tr), columns, coloring, one));
  options.threads = 2;
  Evaluator parallel(tr, options, GradientMethod::kExact);
  ASSERT_TRUE(parallel.lagrangian_hessian(moved(tr), 1.0, weights_for(tr), columns, coloring, two));
  EXPECT_EQ(one, two);
}

// Files with Lagrange terms, boundary conditions, state bounds, free final times.
class MultipleShootingHessianFile : public testing::TestWithParam<const char*> {};

TEST_P(MultipleShootingHessianFile, MatchesTheReference) {
  const fs::path path = fs::path(TOMP_SOURCE_DIR) / "tests/data" / GetParam();
  const auto loaded = tomp::loader::load_problem_file(path);
  const auto& ocp = std::get<tomp::loader::OcpFile>(loaded.content);
  expect_hessian_matches(
      ocp.problem, hessian_options(ocp.options, TranscriptionMethod::kMultiple, 6), false);
}

INSTANTIATE_TEST_SUITE_P(TestData,
                         MultipleShootingHessianFile,
                         testing::Values("S1-bryson-denham.toml",
                                         "S8-goddard-rocket.toml",
                                         "S9-robot-arm-min-time.toml",
                                         "S10-catalyst-mixing.toml",
                                         "S11-hanging-chain.toml",
                                         "S13-hang-glider.toml"));

}  // namespace
