// SPDX-License-Identifier: Apache-2.0
// Grids and lookups that once gave NaN controls or std::terminate: degenerate intervals,
// invalid interpolation values, and TOMP_ASSERT inside noexcept functions.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tomp/control.hpp"
#include "tomp/error.hpp"

namespace {

using tomp::control::ControlFunction;
using tomp::control::Interpolation;
using tomp::control::KnotGrid;

std::string grid_error(std::vector<double> points) {
  try {
    (void)KnotGrid::from_points(std::move(points));
  } catch (const tomp::InvalidArgument& e) {
    return e.what();
  }
  return "no exception";
}

TEST(ControlReliability, SubnormalIntervalIsRejected) {
  // 1 / 5e-324 overflows: the linear slopes were NaN.
  const auto message = grid_error({0.0, 5e-324, 1.0});
  EXPECT_NE(message.find("interval 0"), std::string::npos) << message;
  EXPECT_NE(message.find("too short"), std::string::npos) << message;
  EXPECT_NE(grid_error({0.0, 0.5, 0.5 + 1e-15, 1.0}).find("interval 1"), std::string::npos);
}

TEST(ControlReliability, ShortButSaneIntervalsAreAccepted) {
  const auto grid = KnotGrid::from_points({0.0, 1e-9, 0.5, 1.0});
  const std::vector<double> values{0.0, 1.0, 2.0, 3.0};
  const ControlFunction<double> u(grid, Interpolation::kLinear, values);
  EXPECT_TRUE(std::isfinite(u(0.5e-9)));
}

TEST(ControlReliability, InvalidInterpolationValueThrows) {
  const auto grid = KnotGrid::uniform(5);
  const std::vector<double> values(5, 1.0);
  EXPECT_THROW(ControlFunction<double>(grid, static_cast<Interpolation>(9), values),
               tomp::InvalidArgument);
  EXPECT_EQ(tomp::control::to_string(static_cast<Interpolation>(9)), "unknown");
}

TEST(ControlReliability, FunctionsWithAssertionsAreNotNoexcept) {
  // A failed TOMP_ASSERT throws InternalError; inside a noexcept function it would call
  // std::terminate instead, contrary to assert.hpp.
  const auto grid = KnotGrid::uniform(5);
  const std::vector<double> values(5, 1.0);
  const ControlFunction<double> u(grid, Interpolation::kLinear, values);
  EXPECT_FALSE(noexcept(grid.knot(0)));
  EXPECT_FALSE(noexcept(grid.spacing(0)));
  EXPECT_FALSE(noexcept(grid.interval(0.5)));
  EXPECT_FALSE(noexcept(u.coefficients(0)));
}

#if defined(TOMP_ENABLE_ASSERTS)
TEST(ControlReliability, FailedAssertionThrowsInternalError) {
  const auto grid = KnotGrid::uniform(5);
  const std::vector<double> values(5, 1.0);
  const ControlFunction<double> u(grid, Interpolation::kLinear, values);
  EXPECT_THROW((void)grid.knot(7), tomp::InternalError);
  EXPECT_THROW((void)u.coefficients(4), tomp::InternalError);
}
#endif

}  // namespace
