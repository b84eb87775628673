// SPDX-License-Identifier: Apache-2.0
// KnotGrid construction, validation and interval lookup.
#include "tomp/control/knot_grid.hpp"

#include <fmt/format.h>

#include <cmath>
#include <utility>

#include "tomp/error.hpp"

namespace tomp::control {

namespace {

// The uniform knots i / (K - 1); the division is correctly rounded, so the last knot is 1.
std::vector<double> uniform_knots(int num_knots) {
  std::vector<double> knots(static_cast<std::size_t>(num_knots));
  const double denominator = num_knots - 1;
  for (int i = 0; i < num_knots; ++i) {
    knots[static_cast<std::size_t>(i)] = i / denominator;
  }
  knots.back() = 1.0;
  return knots;
}

}  // namespace

KnotGrid::KnotGrid()
    : KnotGrid(std::make_shared<const std::vector<double>>(uniform_knots(2)), true) {}

KnotGrid::KnotGrid(std::shared_ptr<const std::vector<double>> knots, bool uniform)
    : storage_(std::move(knots)),
      data_(storage_->data()),
      num_knots_(static_cast<int>(storage_->size())),
      uniform_(uniform) {}

KnotGrid KnotGrid::uniform(int num_knots) {
  if (num_knots < 2) {
    throw InvalidArgument(
        fmt::format("control grid: num_knots is {}, expected at least 2", num_knots));
  }
  return {std::make_shared<const std::vector<double>>(uniform_knots(num_knots)), true};
}

KnotGrid KnotGrid::from_points(std::vector<double> points) {
  const auto size = points.size();
  if (size < 2) {
    throw InvalidArgument(
        fmt::format("control grid: {} point(s) given, expected at least 2 (0 and 1)", size));
  }
  for (std::size_t i = 0; i < size; ++i) {
    if (!std::isfinite(points[i])) {
      throw InvalidArgument(
          fmt::format("control grid: point {} is {}, expected a finite number", i, points[i]));
    }
  }
  if (points.front() != 0.0) {
    throw InvalidArgument(
        fmt::format("control grid: point 0 is {}, expected 0 (grids are in normalized time "
                    "s = (t - a)/(b - a))",
                    points.front()));
  }
  for (std::size_t i = 1; i < size; ++i) {
    if (!(points[i] > points[i - 1])) {
      throw InvalidArgument(
          fmt::format("control grid: point {} ({}) is not greater than point {} ({}); points "
                      "must be strictly increasing",
                      i,
                      points[i],
                      i - 1,
                      points[i - 1]));
    }
  }
  for (std::size_t i = 1; i < size; ++i) {
    if (points[i] - points[i - 1] < kMinSpacing) {
      throw InvalidArgument(
          fmt::format("control grid: interval {} [{}, {}] is too short: length {:.3g} < {:g} "
                      "(merge the two knots or space them further apart)",
                      i - 1,
                      points[i - 1],
                      points[i],
                      points[i] - points[i - 1],
                      kMinSpacing));
    }
  }
  if (points.back() != 1.0) {
    throw InvalidArgument(
        fmt::format("control grid: point {} (the last) is {}, expected 1 (grids are in "
                    "normalized time s = (t - a)/(b - a))",
                    size - 1,
                    points.back()));
  }
  const bool uniform = points == uniform_knots(static_cast<int>(size));
  return {std::make_shared<const std::vector<double>>(std::move(points)), uniform};
}

bool operator==(const KnotGrid& a, const KnotGrid& b) noexcept {
  return a.storage_ == b.storage_ || *a.storage_ == *b.storage_;
}

}  // namespace tomp::control
