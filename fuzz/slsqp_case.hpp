// SPDX-License-Identifier: Apache-2.0
// One fuzz case for SLSQP, shared by the libFuzzer target (fuzz/slsqp_fuzz.cpp) and the
// corpus replay test (tests/fuzz/corpus_test.cpp): the bytes become a small dense NLP —
// a convex or indefinite quadratic plus a sine term, linear and one quadratic constraint,
// bounds with occasional infinities — solved by nlp::minimize with exact gradients.
// The case fails (returns a message) when the solver crashes through an exception other than
// InvalidArgument, or reports "converged" at a point that violates its bounds or
// constraints, or with a non-finite objective: a silent wrong answer.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

#include "tomp/error.hpp"
#include "tomp/nlp/minimize.hpp"

namespace tomp::fuzz {

/// Reads the input bytes in order; past the end every read gives 0.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  /// The next byte.
  std::uint8_t byte() { return position_ < size_ ? data_[position_++] : 0; }
  /// A number in [-range, range] from two bytes, or a special value for a few codes.
  double number(double range) {
    const int code = byte();
    const int low = byte();
    if (code == 255) return std::numeric_limits<double>::infinity();
    if (code == 254) return -std::numeric_limits<double>::infinity();
    if (code == 253) return 0.0;
    return range * (static_cast<double>(code * 256 + low) / 32767.5 - 1.0);
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t position_ = 0;
};

/// Runs one case; returns an empty string when every invariant held, else what failed.
inline std::string run_slsqp_case(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  const int n = 1 + in.byte() % 4;
  const int m_eq = in.byte() % (n + 1);
  const int m_in = in.byte() % 4;
  const int m = m_eq + m_in;
  Eigen::MatrixXd q(n, n);
  Eigen::VectorXd g(n), lower(n), upper(n), x0(n), d(m);
  Eigen::MatrixXd a(m, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) q(i, j) = in.number(4.0);
  }
  q = 0.5 * (q + q.transpose()).eval();
  for (int i = 0; i < n; ++i) g(i) = in.number(10.0);
  const double wave = in.number(2.0);
  for (int i = 0; i < n; ++i) {
    double lo = in.number(10.0), hi = in.number(10.0);
    if (!std::isfinite(lo) && !std::isfinite(hi) && lo > 0) lo = -lo;  // keep lower <= upper
    if (lo > hi) std::swap(lo, hi);
    lower(i) = lo;
    upper(i) = hi;
    const double start = in.number(10.0);
    x0(i) = std::isfinite(start) ? start : 0.0;
  }
  for (int r = 0; r < m; ++r) {
    for (int j = 0; j < n; ++j) {
      const double v = in.number(3.0);
      a(r, j) = std::isfinite(v) ? v : 0.0;
    }
    const double v = in.number(5.0);
    d(r) = std::isfinite(v) ? v : 0.0;
  }
  const bool quadratic_row = m_in > 0 && in.byte() % 2 == 1;
  nlp::NlpProblem problem;
  problem.num_variables = n;
  problem.num_equalities = m_eq;
  problem.num_inequalities = m_in;
  problem.lower = lower;
  problem.upper = upper;
  // f = x'Qx/2 + g'x + wave sin(x_0); c = A x - d, the last inequality 10 - |x|^2 if chosen.
  problem.functions = [&](const Eigen::VectorXd& x, double& f, Eigen::VectorXd& c) {
    f = 0.5 * x.dot(q * x) + g.dot(x) + wave * std::sin(x(0));
    c = a * x - d;
    if (quadratic_row) c(m - 1) = 10.0 - x.squaredNorm();
    return true;
  };
  problem.gradients = [&](const Eigen::VectorXd& x, Eigen::VectorXd& grad, Eigen::MatrixXd& jac) {
    grad = q * x + g;
    grad(0) += wave * std::cos(x(0));
    jac = a;
    if (quadratic_row) jac.row(m - 1) = -2.0 * x.transpose();
    return true;
  };
  nlp::SlsqpOptions options;
  options.max_iterations = 60;
  nlp::SlsqpSummary summary;
  try {
    summary = nlp::minimize(problem, x0, options);
  } catch (const InvalidArgument&) {
    return {};  // a rejected input (e.g. bounds) is a valid answer
  } catch (const std::exception& e) {
    return std::string("unexpected exception: ") + e.what();
  }
  if (summary.message.empty()) return "empty message";
  if (summary.status != nlp::SlsqpStatus::kConverged) return {};
  const Eigen::VectorXd& x = summary.x;
  if (x.size() != n || !x.allFinite()) return "converged at a non-finite or missized x";
  if (!std::isfinite(summary.objective)) return "converged with a non-finite objective";
  for (int i = 0; i < n; ++i) {
    const double slack = 1e-8 * (1.0 + std::abs(x(i)));
    if (x(i) < lower(i) - slack || x(i) > upper(i) + slack) {
      return "converged outside the bounds at x[" + std::to_string(i) + "]";
    }
  }
  double f = 0.0;
  Eigen::VectorXd c(m);
  problem.functions(x, f, c);
  double violation = 0.0;
  for (int r = 0; r < m; ++r) violation += r < m_eq ? std::abs(c(r)) : std::max(0.0, -c(r));
  // The solver's feasibility test is on the scaled sum of violations; allow for the scaling.
  const double largest_a = m > 0 ? a.cwiseAbs().maxCoeff() : 0.0;  // maxCoeff needs entries
  const double scale = 1.0 + (largest_a + 2.0) * (1.0 + x.cwiseAbs().maxCoeff());
  if (violation > 1e2 * options.feasibility_tolerance * scale) {
    return "converged with constraint violation " + std::to_string(violation);
  }
  return {};
}

}  // namespace tomp::fuzz
