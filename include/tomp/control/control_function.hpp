// SPDX-License-Identifier: Apache-2.0
// ControlFunction<Scalar>: one control u(s) in normalized time s in [0, 1], the piecewise
// polynomial (constant, linear or not-a-knot cubic spline) through its knot values. Scalar is
// double or a forward-mode dual number; the coefficients are computed once from the values,
// in Scalar arithmetic, so derivatives with respect to the knot values flow through the
// evaluation. Evaluation is an interval lookup and a Horner step, without allocation.
//
//     const auto grid = tomp::control::KnotGrid::uniform(11);
//     std::vector<double> q(11, 0.0);                          // the NLP's knot values
//     tomp::control::ControlFunction<double> u(grid, tomp::control::Interpolation::kCubic, q);
//     double value = u(0.25);                                   // u at s = 0.25
//     double left = u.value_in_interval(3, grid.knot(4));       // one-sided value at s_4
#pragma once

#include <Eigen/Core>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "tomp/ad/scalar.hpp"
#include "tomp/assert.hpp"
#include "tomp/control/interpolation.hpp"
#include "tomp/control/knot_grid.hpp"
#include "tomp/control/spline_system.hpp"
#include "tomp/error.hpp"

namespace tomp::control {

/// A control u(s), s in [0, 1], interpolating its values on a KnotGrid.
///
/// Scalar: double or a dual number supporting + - * / with itself and with double and
/// construction from double. Decisions never depend on Scalar values. On interval i the
/// control is the polynomial u(s) = c0 + c1 tau + c2 tau^2 + c3 tau^3 with tau = s - s_i
/// (degree 0, 1 or 3 by interpolation). Outside [0, 1] the first and last pieces are extended.
/// The object is immutable except through set_values(), which allocates nothing. Bounds on
/// the values hold at the knots; interpolation.hpp says what they imply between knots.
template <class Scalar>
class ControlFunction {
 public:
  /// The control on `grid` with the given interpolation and values: for kConstant value i is
  /// u on [s_i, s_{i+1}) (K - 1 values), otherwise value k is u(s_k) (K values).
  /// Throws tomp::InvalidArgument if values.size() != num_values(grid, interpolation) or
  /// interpolation is not one of the Interpolation values.
  ControlFunction(KnotGrid grid, Interpolation interpolation, std::span<const Scalar> values)
      : grid_(std::move(grid)), interpolation_(interpolation) {
    allocate();
    set_values(values);
  }

  /// As above, from a std::vector of values.
  ControlFunction(KnotGrid grid, Interpolation interpolation, const std::vector<Scalar>& values)
      : ControlFunction(std::move(grid), interpolation, std::span<const Scalar>(values)) {}

  /// As above, from an Eigen vector expression (e.g. a segment of the NLP vector) whose
  /// coefficients convert to Scalar.
  template <class Derived>
  ControlFunction(KnotGrid grid,
                  Interpolation interpolation,
                  const Eigen::DenseBase<Derived>& values)
      : grid_(std::move(grid)), interpolation_(interpolation) {
    allocate();
    check_size(static_cast<std::size_t>(values.size()));
    for (Eigen::Index k = 0; k < values.size(); ++k) {
      values_[static_cast<std::size_t>(k)] = Scalar(values.derived().coeff(k));
    }
    compute_coefficients();
  }

  /// Replaces the values (same grid and interpolation) and recomputes the coefficients,
  /// reusing the storage: no heap allocation for heap-free scalar types.
  /// Throws tomp::InvalidArgument if values.size() != num_values().
  void set_values(std::span<const Scalar> values) {
    check_size(values.size());
    for (std::size_t k = 0; k < values.size(); ++k) {
      values_[k] = values[k];
    }
    compute_coefficients();
  }

  /// The grid.
  const KnotGrid& grid() const noexcept { return grid_; }

  /// The interpolation.
  Interpolation interpolation() const noexcept { return interpolation_; }

  /// Number of values, num_values(grid(), interpolation()).
  int num_values() const noexcept { return static_cast<int>(values_.size()); }

  /// The values the control was built from.
  std::span<const Scalar> values() const noexcept { return values_; }

  /// u(s), using the interval grid().interval(s): at an interior knot the piece to the right
  /// (so a piecewise-constant control is right-continuous).
  Scalar operator()(double s) const { return value_in_interval(grid_.interval(s), s); }

  /// The polynomial piece of interval `interval` evaluated at s, also at (or beyond) its end
  /// points: value_in_interval(i, grid().knot(i + 1)) is the left limit of u at s_{i+1}.
  /// Precondition: 0 <= interval < grid().num_intervals() (checked by TOMP_ASSERT only).
  Scalar value_in_interval(int interval, double s) const {
    TOMP_ASSERT(interval >= 0 && interval < grid_.num_intervals());
    const double tau = s - grid_.knot(interval);
    const Scalar* c = coefficients_.data() + stride() * interval;
    switch (interpolation_) {
      case Interpolation::kConstant:
        return c[0];
      case Interpolation::kLinear:
        return c[0] + tau * c[1];
      case Interpolation::kCubic:
        break;
    }
    return c[0] + tau * (c[1] + tau * (c[2] + tau * c[3]));
  }

  /// du/ds at s, using the interval grid().interval(s). Zero for kConstant (away from jumps).
  Scalar derivative(double s) const { return derivative_in_interval(grid_.interval(s), s); }

  /// du/ds of the polynomial piece of interval `interval` at s (one-sided at its end points).
  /// Precondition: 0 <= interval < grid().num_intervals() (checked by TOMP_ASSERT only).
  Scalar derivative_in_interval(int interval, double s) const {
    TOMP_ASSERT(interval >= 0 && interval < grid_.num_intervals());
    const double tau = s - grid_.knot(interval);
    const Scalar* c = coefficients_.data() + stride() * interval;
    switch (interpolation_) {
      case Interpolation::kConstant:
        return Scalar(0.0);
      case Interpolation::kLinear:
        return c[1];
      case Interpolation::kCubic:
        break;
    }
    return c[1] + tau * (2.0 * c[2] + tau * (3.0 * c[3]));
  }

  /// The coefficients (c0 ... c_degree) of interval `interval` in tau = s - s_i; 1, 2 or 4 of
  /// them for kConstant, kLinear, kCubic. Precondition: 0 <= interval < grid().num_intervals()
  /// (checked by TOMP_ASSERT only).
  std::span<const Scalar> coefficients(int interval) const {
    TOMP_ASSERT(interval >= 0 && interval < grid_.num_intervals());
    return {coefficients_.data() + stride() * interval, static_cast<std::size_t>(stride())};
  }

 private:
  int stride() const noexcept {
    switch (interpolation_) {
      case Interpolation::kConstant:
        return 1;
      case Interpolation::kLinear:
        return 2;
      case Interpolation::kCubic:
        break;
    }
    return 4;
  }

  void allocate() {
    if (to_string(interpolation_) == "unknown") {
      // stride() and compute_coefficients() would take it for a cubic without a spline system.
      throw InvalidArgument(
          "control: interpolation = " + std::to_string(static_cast<int>(interpolation_)) +
          " is not an Interpolation (constant, linear, cubic)");
    }
    const auto n = static_cast<std::size_t>(control::num_values(grid_, interpolation_));
    values_.assign(n, Scalar(0.0));
    coefficients_.assign(static_cast<std::size_t>(stride() * grid_.num_intervals()), Scalar(0.0));
    if (interpolation_ == Interpolation::kCubic) {
      slopes_.assign(static_cast<std::size_t>(grid_.num_knots()), Scalar(0.0));
      if (grid_.num_knots() >= 4) {
        system_ = std::make_shared<const detail::SplineSystem>(detail::make_spline_system(grid_));
      }
    }
  }

  void check_size(std::size_t size) const {
    if (size != values_.size()) {
      throw InvalidArgument("control values: " + std::to_string(size) + " given, expected " +
                            std::to_string(values_.size()) + " for " +
                            std::string(to_string(interpolation_)) + " interpolation on " +
                            std::to_string(grid_.num_knots()) + " knots");
    }
  }

  void compute_coefficients() {
    const int num_intervals = grid_.num_intervals();
    switch (interpolation_) {
      case Interpolation::kConstant:
        for (std::size_t i = 0; i < values_.size(); ++i) {
          coefficients_[i] = values_[i];
        }
        return;
      case Interpolation::kLinear:
        for (int i = 0; i < num_intervals; ++i) {
          const auto u = static_cast<std::size_t>(i);
          coefficients_[2 * u] = values_[u];
          coefficients_[2 * u + 1] = (values_[u + 1] - values_[u]) * (1.0 / grid_.spacing(i));
        }
        return;
      case Interpolation::kCubic:
        break;
    }
    compute_cubic();
  }

  // The divided differences go into the c2 slots, the slopes into slopes_; then each piece
  // is the cubic Hermite polynomial with those end values and slopes.
  void compute_cubic() {
    const int num_knots = grid_.num_knots();
    const int num_intervals = num_knots - 1;
    const auto inverse_spacing = [this](int i) {
      return system_ ? system_->inverse_spacing[static_cast<std::size_t>(i)]
                     : 1.0 / grid_.spacing(i);
    };
    for (int i = 0; i < num_intervals; ++i) {
      const auto u = static_cast<std::size_t>(i);
      coefficients_[4 * u] = values_[u];
      coefficients_[4 * u + 2] = (values_[u + 1] - values_[u]) * inverse_spacing(i);
    }
    if (num_knots == 2) {
      slopes_[0] = coefficients_[2];
      slopes_[1] = coefficients_[2];
    } else if (num_knots == 3) {
      // The parabola q0 + delta0 (s - s0) + c (s - s0)(s - s1), c = (delta1 - delta0)/(h0 + h1).
      const double h0 = grid_.spacing(0);
      const double h1 = grid_.spacing(1);
      const Scalar curvature = (coefficients_[6] - coefficients_[2]) * (1.0 / (h0 + h1));
      slopes_[0] = coefficients_[2] - h0 * curvature;
      slopes_[1] = coefficients_[2] + h0 * curvature;
      slopes_[2] = coefficients_[2] + (h0 + 2.0 * h1) * curvature;
    } else {
      detail::solve_spline_slopes(*system_, coefficients_.data() + 2, 4, slopes_.data());
    }
    for (int i = 0; i < num_intervals; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const double inverse_h = inverse_spacing(i);
      const Scalar& left_slope = slopes_[u];
      const Scalar& right_slope = slopes_[u + 1];
      const Scalar difference = coefficients_[4 * u + 2];
      coefficients_[4 * u + 1] = left_slope;
      coefficients_[4 * u + 2] = (3.0 * difference - 2.0 * left_slope - right_slope) * inverse_h;
      coefficients_[4 * u + 3] =
          (left_slope + right_slope - 2.0 * difference) * (inverse_h * inverse_h);
    }
  }

  KnotGrid grid_;
  Interpolation interpolation_;
  std::vector<Scalar> values_;
  std::vector<Scalar> coefficients_;  // stride() per interval
  std::vector<Scalar> slopes_;        // kCubic: knot slopes, workspace of compute_cubic
  // kCubic with K >= 4: the factored slope system; depends on the grid only, shared by copies.
  std::shared_ptr<const detail::SplineSystem> system_;
};

}  // namespace tomp::control
