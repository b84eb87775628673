// SPDX-License-Identifier: Apache-2.0
#include "scaling.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace tomp::ocp::detail {

namespace {

/// 1 / magnitude clamped into [1 / NlpScaling::kMaxFactor, largest]; 1 for a magnitude
/// that is 0 or not finite (nothing to measure there).
double inverse_clamped(double magnitude, double largest) {
  if (!(magnitude > 0.0) || !std::isfinite(magnitude)) return 1.0;
  return std::clamp(1.0 / magnitude, 1.0 / NlpScaling::kMaxFactor, largest);
}

}  // namespace

NlpScaling NlpScaling::identity(int num_rows) {
  NlpScaling scaling;
  scaling.rows_ = Eigen::VectorXd::Ones(num_rows);
  return scaling;
}

NlpScaling NlpScaling::from_derivatives(const Eigen::VectorXd& g, const Eigen::MatrixXd& jacobian) {
  NlpScaling scaling = identity(static_cast<int>(jacobian.rows()));
  if (g.size() > 0) scaling.objective_ = inverse_clamped(g.cwiseAbs().maxCoeff(), kMaxFactor);
  for (Eigen::Index i = 0; i < jacobian.rows() && jacobian.cols() > 0; ++i) {
    scaling.rows_[i] = inverse_clamped(jacobian.row(i).cwiseAbs().maxCoeff(), 1.0);
  }
  return scaling;
}

double NlpScaling::solver_feasibility_tolerance(double tolerance) const {
  return rows_.size() == 0 ? tolerance : tolerance * rows_.minCoeff();
}

nlp::NlpProblem NlpScaling::wrap(const nlp::NlpProblem& inner,
                                 const Eigen::VectorXd& start,
                                 Eigen::VectorXd start_g,
                                 Eigen::MatrixXd start_jacobian) const {
  nlp::NlpProblem outer = inner;
  outer.functions = [this, functions = inner.functions](
                        const Eigen::VectorXd& x, double& f, Eigen::VectorXd& c) {
    if (!functions(x, f, c)) return false;
    last_ = {x, f, c};
    f *= objective_;
    c.array() *= rows_.array();
    return true;
  };
  // The derivatives at the start are deterministic: a request there (the solver's first)
  // is answered with the ones the scaling was made from.
  outer.gradients = [this,
                     gradients = inner.gradients,
                     start,
                     start_g = std::move(start_g),
                     start_jacobian = std::move(start_jacobian)](
                        const Eigen::VectorXd& x, Eigen::VectorXd& g, Eigen::MatrixXd& jacobian) {
    if (start_g.size() > 0 && x == start) {
      g = start_g;
      jacobian = start_jacobian;
    } else if (!gradients(x, g, jacobian)) {
      return false;
    }
    g *= objective_;
    jacobian = rows_.asDiagonal() * jacobian;
    return true;
  };
  return outer;
}

std::optional<NlpScaling::Unscaled> NlpScaling::last_evaluation(const Eigen::VectorXd& x) const {
  if (last_.x.size() != x.size() || last_.x != x) return std::nullopt;
  return Unscaled{last_.f, last_.c};
}

}  // namespace tomp::ocp::detail
