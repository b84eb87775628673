// SPDX-License-Identifier: Apache-2.0
// Exact gradients for nlp::minimize without writing them: a model written once, generic over
// the scalar, becomes an NlpProblem whose gradients come from forward-mode dual numbers
// (tomp/ad), kDirections variables per pass.
//
//     struct Hs071 {
//       template <class T>
//       T operator()(const Eigen::Matrix<T, Eigen::Dynamic, 1>& x,
//                    Eigen::Matrix<T, Eigen::Dynamic, 1>& c) const {
//         c[0] = x[0] * x[0] + x[1] * x[1] - 1.0;   // equality row (c = 0)
//         return (x[0] - 2.0) * (x[0] - 2.0) + x[1] * x[1];
//       }
//     };
//     auto problem = tomp::nlp::make_ad_problem(Hs071{}, {.num_variables = 2,
//                                                         .num_equalities = 1});
//     auto summary = tomp::nlp::minimize(problem, x0);
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <utility>

#include "tomp/ad/dual.hpp"
#include "tomp/ad/eigen.hpp"
#include "tomp/nlp/problem.hpp"

namespace tomp::nlp {

/// Number of derivative directions per dual pass of make_ad_problem: the gradients of an NLP
/// with n variables take ceil(n / kAdDirections) evaluations on dual numbers.
inline constexpr int kAdDirections = 8;

/// The shape of an NLP given by a model functor (see make_ad_problem).
struct AdProblemShape {
  int num_variables = 0;     ///< n >= 1
  int num_equalities = 0;    ///< rows of c that must be 0 (first)
  int num_inequalities = 0;  ///< rows of c that must be >= 0 (after the equalities)
  Eigen::VectorXd lower{};   ///< bounds (n entries, or empty for none)
  Eigen::VectorXd upper{};   ///< bounds (n entries, or empty for none)
};

/// An NlpProblem from `model`, a callable generic over the scalar T (double and
/// ad::Dual<kAdDirections>): `T model(const Eigen::Matrix<T, -1, 1>& x,
/// Eigen::Matrix<T, -1, 1>& c)` returns f(x) and writes the m = num_equalities +
/// num_inequalities constraint values (c arrives sized m). The gradients are exact: the model
/// is evaluated on dual numbers seeded with kAdDirections variables at a time. A model
/// returning NaN or Inf marks a point that cannot be evaluated.
template <class Model>
NlpProblem make_ad_problem(Model model, AdProblemShape shape) {
  using Dual = ad::Dual<kAdDirections>;
  NlpProblem problem;
  problem.num_variables = shape.num_variables;
  problem.num_equalities = shape.num_equalities;
  problem.num_inequalities = shape.num_inequalities;
  problem.lower = std::move(shape.lower);
  problem.upper = std::move(shape.upper);
  const int m = shape.num_equalities + shape.num_inequalities;
  problem.functions = [model, m](const Eigen::VectorXd& x, double& f, Eigen::VectorXd& c) {
    c.resize(m);
    f = model(x, c);
    return true;
  };
  problem.gradients = [model, m](
                          const Eigen::VectorXd& x, Eigen::VectorXd& g, Eigen::MatrixXd& jacobian) {
    const Eigen::Index n = x.size();
    g.resize(n);
    jacobian.resize(m, n);
    Eigen::Matrix<Dual, Eigen::Dynamic, 1> c(m);
    for (Eigen::Index first = 0; first < n; first += kAdDirections) {
      const auto count = static_cast<int>(std::min<Eigen::Index>(kAdDirections, n - first));
      const Eigen::Matrix<Dual, Eigen::Dynamic, 1> xd = ad::seed<Dual>(x, first, count);
      const Dual f = model(xd, c);
      for (int j = 0; j < count; ++j) {
        g(first + j) = f.derivative(j);
        for (int i = 0; i < m; ++i) jacobian(i, first + j) = c(i).derivative(j);
      }
    }
    return true;
  };
  return problem;
}

}  // namespace tomp::nlp
