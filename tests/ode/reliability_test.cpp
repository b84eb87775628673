// SPDX-License-Identifier: Apache-2.0
// Inputs that once integrated nothing and reported success: a fixed step so small that the
// step count overflows, and a Method value outside the enum. Each is now an error or a
// failure status, never a silent success.
#include <gtest/gtest.h>

#include <Eigen/Core>

#include "tomp/error.hpp"
#include "tomp/ode.hpp"

namespace {

using tomp::ode::IntegrationStatus;
using tomp::ode::Method;

auto decay() {
  return [](double, const auto& y, auto& dy) { dy[0] = -y[0]; };
}

TEST(OdeReliability, TinyFixedStepIsTooManyStepsNotSuccess) {
  // 1 / 1e-300 steps: the count does not fit a long; it once wrapped and nothing ran.
  Eigen::Matrix<double, 1, 1> y(1.0);
  const auto result =
      tomp::ode::integrate(Method::kRk4, decay(), 0.0, 1.0, y, {.fixed_step = 1e-300});
  EXPECT_EQ(result.status, IntegrationStatus::kTooManySteps) << result.message;
  EXPECT_EQ(result.t_reached, 0.0);
}

TEST(OdeReliability, FixedStepCountAboveMaxStepsFailsAtOnce) {
  Eigen::Matrix<double, 1, 1> y(1.0);
  const auto result = tomp::ode::integrate(
      Method::kDopri5, decay(), 0.0, 1.0, y, {.max_steps = 10, .fixed_step = 1e-3});
  EXPECT_EQ(result.status, IntegrationStatus::kTooManySteps) << result.message;
  EXPECT_EQ(result.stats.num_accepted_steps, 0);
}

TEST(OdeReliability, FixedStepsWithinTheLimitStillIntegrate) {
  Eigen::Matrix<double, 1, 1> y(1.0);
  const auto result = tomp::ode::integrate(
      Method::kRk4, decay(), 0.0, 1.0, y, {.max_steps = 10, .fixed_step = 0.1});
  EXPECT_EQ(result.status, IntegrationStatus::kSuccess) << result.message;
  EXPECT_NEAR(y[0], std::exp(-1.0), 1e-5);
}

TEST(OdeReliability, InvalidMethodValueThrows) {
  Eigen::Matrix<double, 1, 1> y(1.0);
  const auto bad = static_cast<Method>(42);
  try {
    (void)tomp::ode::integrate(bad, decay(), 0.0, 1.0, y, {});
    FAIL() << "an invalid Method was accepted";
  } catch (const tomp::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("method"), std::string::npos) << e.what();
  }
  EXPECT_EQ(tomp::ode::to_string(bad), "unknown");
}

}  // namespace

TEST(OdeReliability, AnEntryTheRhsDoesNotWriteIsANonFiniteDerivative) {
  // dy[1] is forgotten: it once held the previous stage's value and the run "succeeded".
  for (const Method m : {Method::kRk4, Method::kRkf45, Method::kDopri5, Method::kDop853}) {
    SCOPED_TRACE(std::string(tomp::ode::to_string(m)));
    Eigen::Vector2d y(1.0, 1.0);
    const auto forgets = [](double, const auto& z, auto& dz) { dz[0] = -z[0]; };
    const auto result = tomp::ode::integrate(
        m, forgets, 0.0, 1.0, y, {.fixed_step = m == Method::kRk4 ? 0.1 : 0.0});
    EXPECT_EQ(result.status, IntegrationStatus::kNonFiniteDerivative) << result.message;
  }
}

TEST(OdeReliability, AnRhsThatResizesDyIsAnError) {
  Eigen::VectorXd y = Eigen::VectorXd::Ones(2);
  const auto resizes = [](double, const auto& z, auto& dz) {
    dz.resize(3);
    dz.setConstant(-z[0]);
  };
  EXPECT_THROW(tomp::ode::integrate(Method::kDopri5, resizes, 0.0, 1.0, y, {}),
               tomp::InvalidArgument);
}
