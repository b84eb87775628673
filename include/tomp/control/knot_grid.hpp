// SPDX-License-Identifier: Apache-2.0
// KnotGrid: the immutable, strictly increasing knot sequence 0 = s_0 < s_1 < ... < s_{K-1} = 1
// of one control in normalized time s = (t - a)/(b - a), and the lookup of the interval
// [s_i, s_{i+1}) that contains a given s. Copies share the knot storage, so a grid is cheap to
// copy and to keep inside every ControlFunction built on it.
#pragma once

#include <algorithm>
#include <memory>
#include <span>
#include <vector>

#include "tomp/assert.hpp"

namespace tomp::control {

/// An immutable grid of K >= 2 knots in normalized time, s_0 = 0 < s_1 < ... < s_{K-1} = 1.
///
/// The grid has K - 1 intervals; interval i is [s_i, s_{i+1}), the last one closed at 1.
/// Copying is cheap (the knots are shared, never modified) and a grid is safe to read from
/// several threads.
class KnotGrid {
 public:
  /// The 2-knot grid {0, 1} (one interval), so that KnotGrid is a regular value type.
  KnotGrid();

  /// K equally spaced knots s_i = i / (K - 1).
  /// Precondition: num_knots >= 2; otherwise throws tomp::InvalidArgument.
  /// Interval lookup on a uniform grid is O(1).
  static KnotGrid uniform(int num_knots);

  /// Shortest interval a grid may have, in normalized time. Slopes of linear and cubic pieces
  /// divide by the spacing (1 / 5e-324 overflows to inf and the controls become NaN), and the
  /// integrator steps exactly onto every knot, which needs room above its step floor of a few
  /// eps; 1e-12 keeps four orders of magnitude of room on both counts.
  static constexpr double kMinSpacing = 1e-12;

  /// A grid with the given knots. Preconditions (each violation throws tomp::InvalidArgument
  /// naming the problem and the index of the offending point): at least 2 points, all finite,
  /// points[0] == 0, points.back() == 1, strictly increasing with every interval at least
  /// kMinSpacing long. Points that are exactly the
  /// uniform knots i / (K - 1) give a uniform grid (O(1) lookup).
  static KnotGrid from_points(std::vector<double> points);

  /// Number of knots K (>= 2).
  int num_knots() const noexcept { return num_knots_; }

  /// Number of intervals K - 1 (>= 1).
  int num_intervals() const noexcept { return num_knots_ - 1; }

  /// Knot s_i. Precondition: 0 <= i < num_knots() (checked by TOMP_ASSERT only, which throws
  /// InternalError: this and the lookups below are therefore not noexcept).
  double knot(int i) const {
    TOMP_ASSERT(i >= 0 && i < num_knots_);
    return data_[i];
  }

  /// All knots, s_0 ... s_{K-1}.
  std::span<const double> knots() const noexcept {
    return {data_, static_cast<std::size_t>(num_knots_)};
  }

  /// Length h_i = s_{i+1} - s_i of interval i. Precondition: 0 <= i < num_intervals().
  double spacing(int i) const { return knot(i + 1) - knot(i); }

  /// Whether the knots are exactly i / (K - 1).
  bool is_uniform() const noexcept { return uniform_; }

  /// The index i of the interval with s in [s_i, s_{i+1}); the last interval is closed at 1,
  /// so interval(1.0) == num_intervals() - 1. A value s < 0 (or NaN) gives 0 and s > 1 gives
  /// the last interval. O(1) on uniform grids, O(log K) (binary search) otherwise.
  int interval(double s) const {
    const int last = num_knots_ - 2;  // index of the last interval
    if (!(s >= data_[1])) {
      return 0;  // s < s_1, below the grid, or NaN
    }
    if (s >= data_[last]) {
      return last;  // s in [s_{K-2}, 1] or above the grid
    }
    // Here s_1 <= s < s_{K-2}, so the answer lies in [1, K - 3] (and K >= 4).
    if (uniform_) {
      int i = std::clamp(static_cast<int>(s * (num_knots_ - 1)), 1, last - 1);
      // The product may round across a knot; one step corrects it.
      if (s < data_[i]) {
        --i;
      } else if (s >= data_[i + 1]) {
        ++i;
      }
      TOMP_ASSERT(data_[i] <= s && s < data_[i + 1]);
      return i;
    }
    const double* first_greater = std::upper_bound(data_ + 2, data_ + last + 1, s);
    return static_cast<int>(first_greater - data_) - 1;
  }

  /// Whether both grids have exactly the same knots.
  friend bool operator==(const KnotGrid& a, const KnotGrid& b) noexcept;

 private:
  KnotGrid(std::shared_ptr<const std::vector<double>> knots, bool uniform);

  std::shared_ptr<const std::vector<double>> storage_;
  const double* data_ = nullptr;  // storage_->data(), cached for the lookups
  int num_knots_ = 0;
  bool uniform_ = false;
};

}  // namespace tomp::control
