// SPDX-License-Identifier: Apache-2.0
// The names problem files use for methods read back to the same value (to_string and its
// parse_ partner), and other names are rejected.
#include <gtest/gtest.h>

#include <tomp/tomp.hpp>

namespace {

TEST(EnumNames, IntegratorsRoundTrip) {
  for (const auto method : {tomp::ode::Method::kRk4,
                            tomp::ode::Method::kRkf45,
                            tomp::ode::Method::kDopri5,
                            tomp::ode::Method::kDop853}) {
    EXPECT_EQ(tomp::ode::parse_method(tomp::ode::to_string(method)), method);
  }
  EXPECT_THROW(tomp::ode::parse_method("euler"), tomp::InvalidArgument);
}

TEST(EnumNames, GradientMethodsRoundTrip) {
  for (const auto method : {tomp::ocp::GradientMethod::kExact,
                            tomp::ocp::GradientMethod::kForward,
                            tomp::ocp::GradientMethod::kCentral,
                            tomp::ocp::GradientMethod::kAutomatic}) {
    EXPECT_EQ(tomp::ocp::parse_gradient_method(tomp::ocp::to_string(method)), method);
  }
  EXPECT_THROW(tomp::ocp::parse_gradient_method("Exact"), tomp::InvalidArgument);
}

TEST(EnumNames, InterpolationsRoundTrip) {
  for (const auto order : {tomp::control::Interpolation::kConstant,
                           tomp::control::Interpolation::kLinear,
                           tomp::control::Interpolation::kCubic}) {
    EXPECT_EQ(tomp::control::parse_interpolation(tomp::control::to_string(order)), order);
  }
}

}  // namespace
