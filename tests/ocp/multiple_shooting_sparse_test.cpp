// SPDX-License-Identifier: Apache-2.0
// The sparse Jacobian that multiple shooting hands IPOPT: its structure (by columns) holds
// every nonzero of the dense Jacobian, and the sparse values equal the dense Jacobian's at
// those positions, for exact gradients and for differences, on problems with several
// segments, free times and path constraints (pointwise and integral).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <tomp/loader/problem_file.hpp>
#include <tomp/tomp.hpp>

#include "examples/brachistochrone.hpp"
#include "src/ocp/evaluator.hpp"
#include "src/ocp/transcription.hpp"

namespace {

namespace fs = std::filesystem;
using tomp::ocp::GradientMethod;
using tomp::ocp::Problem;
using tomp::ocp::SolveOptions;
using tomp::ocp::detail::Evaluator;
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

// Files with free final times, path constraints, state bounds, boundary conditions.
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
                         testing::Values("S2-brachistochrone-free-tf.toml",
                                         "S8-goddard-rocket.toml",
                                         "S9-robot-arm-min-time.toml",
                                         "S13-hang-glider.toml"));

}  // namespace
