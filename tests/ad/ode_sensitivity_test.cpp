// SPDX-License-Identifier: Apache-2.0
// Forward-mode AD through the Runge-Kutta integrators of tomp::ode: integrating with
// dual-valued states and parameters gives the sensitivities of the trajectory with respect
// to the initial states and the parameters. Checked against
//   - the analytic sensitivities of a linear system y' = A(p) y: y(T) = exp(A T) y0 and
//     dy(T)/dp from the block exponential exp([[A, dA/dp], [0, A]] T);
//   - the exact derivative of the discrete RK4 map, a matrix polynomial (machine precision);
//   - central differences of replays of the double run's frozen step sequence, for a
//     nonlinear damped pendulum (and the linear system);
// and the dual run is shown to take bitwise the double run's steps and values.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <span>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "tomp/ad.hpp"
#include "tomp/ode.hpp"

namespace tomp::ad {
namespace {

using ode::IntegrationStatus;
using ode::Integrator;
using ode::IntegratorOptions;
using ode::Method;

constexpr double kEndTime = 2.0;
constexpr double kP0 = 1.3;  // the parameter of A
const Eigen::Vector2d kY0(1.0, -0.5);

// A(p) = [[-0.5, p], [-p, -0.3]]: a damped rotation; dA/dp = [[0, 1], [-1, 0]].
Eigen::Matrix2d matrix_a(double p) {
  Eigen::Matrix2d a;
  a << -0.5, p, -p, -0.3;
  return a;
}
Eigen::Matrix2d matrix_a_slope() {
  Eigen::Matrix2d a;
  a << 0.0, 1.0, -1.0, 0.0;
  return a;
}

// y' = A(p) y for a parameter of any scalar type (double or dual).
template <class P>
auto linear_rhs(const P& p) {
  return [p](double, const auto& y, auto& dy) {
    dy[0] = -0.5 * y[0] + p * y[1];
    dy[1] = -p * y[0] - 0.3 * y[1];
  };
}

// The damped pendulum theta'' = -a sin(theta) - c theta' with parameters a, c.
template <class P>
auto pendulum_rhs(const P& a, const P& c) {
  return [a, c](double, const auto& y, auto& dy) {
    using tomp::sin;
    dy[0] = y[1];
    dy[1] = -a * sin(y[0]) - c * y[1];
  };
}

// Inputs of the pendulum: theta0, omega0, a, c.
const std::array<double, 4> kPendulumInputs = {2.0, 0.3, 4.0, 0.2};

// The d/dp sensitivity of the linear system, analytic: upper-right block of the block
// exponential, applied to y0.
Eigen::Vector2d analytic_parameter_sensitivity() {
  Eigen::Matrix4d block = Eigen::Matrix4d::Zero();
  block.topLeftCorner<2, 2>() = matrix_a(kP0);
  block.topRightCorner<2, 2>() = matrix_a_slope();
  block.bottomRightCorner<2, 2>() = matrix_a(kP0);
  const Eigen::Matrix4d e = (block * kEndTime).exp();
  return e.topRightCorner<2, 2>() * kY0;
}

// (Dynamic-size states: the ode branch's Integrator<Scalar, 2> constructor trips GCC's
// -Wmaybe-uninitialized, reported to its owner.)
// Integrates the linear system on Dual<3> (directions y0[0], y0[1], p) adaptively; returns
// the integrator for inspection.
template <class D>
Integrator<D> integrate_linear_dual(Method method, const IntegratorOptions& options) {
  const VectorX<D> y0 = seed<D>(Eigen::Vector3d(kY0(0), kY0(1), kP0)).head(2);
  D p;
  if constexpr (requires { D::constant(0.0, 0); }) {
    p = D::variable(kP0, 2, 3);
  } else {
    p = D::variable(kP0, 2);
  }
  Integrator<D> integrator(method, options, 2);
  integrator.set_recording(true);
  integrator.reset(0.0, y0);
  EXPECT_EQ(integrator.advance_to(linear_rhs(p), kEndTime), IntegrationStatus::kSuccess);
  return integrator;
}

template <class D>
class OdeSensitivity : public ::testing::Test {};
using SensitivityTypes = ::testing::Types<Dual<3>, DynamicDual<8>>;
TYPED_TEST_SUITE(OdeSensitivity, SensitivityTypes);

TYPED_TEST(OdeSensitivity, LinearSystemMatchesTheMatrixExponential) {
  using D = TypeParam;
  // rtol = atol = 1e-12 with DOPRI5 and DOP853: the global error of y(T) is the local
  // errors (~1e-12 each) amplified by at most |exp(A t)| <= 1 over ~100 steps; the
  // sensitivities with respect to y0 solve the same linear ODE from unit vectors, and the
  // one with respect to p the variational equation driven by dA/dp y, so their errors are
  // of the same size. 1e-10 bounds all of them with a margin (measured: <= 6e-12).
  const Eigen::Matrix2d exact_state_sensitivity = (matrix_a(kP0) * kEndTime).exp();
  const Eigen::Vector2d exact_parameter_sensitivity = analytic_parameter_sensitivity();
  const Eigen::Vector2d exact_value = exact_state_sensitivity * kY0;
  for (const Method method : {Method::kDopri5, Method::kDop853, Method::kRkf45}) {
    SCOPED_TRACE(::testing::Message() << "method " << static_cast<int>(method));
    const auto integrator = integrate_linear_dual<D>(method, {.rtol = 1e-12, .atol = 1e-12});
    const Eigen::MatrixXd jac = jacobian(integrator.y());
    ASSERT_EQ(jac.cols(), 3);
    EXPECT_LT((values(integrator.y()) - exact_value).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((jac.leftCols<2>() - exact_state_sensitivity).cwiseAbs().maxCoeff(), 1e-10) << jac;
    EXPECT_LT((jac.col(2) - exact_parameter_sensitivity).cwiseAbs().maxCoeff(), 1e-10) << jac;
  }
}

TYPED_TEST(OdeSensitivity, FixedStepRk4GivesTheExactDerivativeOfTheDiscreteMap) {
  using D = TypeParam;
  // With fixed RK4 steps h_i the discrete solution is y_N = prod_i R(h_i A) y0 with
  // R(Z) = I + Z + Z^2/2 + Z^3/6 + Z^4/24. Its derivative in y0 is the product itself, in p
  // the upper-right block of the same product over the block matrix [[A, dA/dp], [0, A]].
  // Both are computed in double: the AD result must agree to rounding, ~N eps = 3e-14 for
  // N = 128 steps (measured: 6e-15). Asserted: 1e-13.
  const IntegratorOptions options{.fixed_step = 1.0 / 64.0};
  const auto integrator = integrate_linear_dual<D>(Method::kRk4, options);
  Eigen::Matrix4d block = Eigen::Matrix4d::Zero();
  block.topLeftCorner<2, 2>() = matrix_a(kP0);
  block.topRightCorner<2, 2>() = matrix_a_slope();
  block.bottomRightCorner<2, 2>() = matrix_a(kP0);
  Eigen::Matrix4d product = Eigen::Matrix4d::Identity();
  double previous = 0.0;
  for (const double t : integrator.recorded_steps()) {
    const Eigen::Matrix4d z = (t - previous) * block;
    const Eigen::Matrix4d z2 = z * z;
    const Eigen::Matrix4d r =
        Eigen::Matrix4d::Identity() + z + z2 / 2.0 + z2 * z / 6.0 + z2 * z2 / 24.0;
    product = r * product;
    previous = t;
  }
  ASSERT_EQ(integrator.recorded_steps().size(), 128u);
  const Eigen::MatrixXd jac = jacobian(integrator.y());
  EXPECT_LT((jac.leftCols<2>() - product.topLeftCorner<2, 2>()).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((jac.col(2) - product.topRightCorner<2, 2>() * kY0).cwiseAbs().maxCoeff(), 1e-13);
}

TEST(OdeSensitivity, DualRunTakesBitwiseTheStepsAndValuesOfTheDoubleRun) {
  const auto dual = integrate_linear_dual<Dual<3>>(Method::kDopri5, {.rtol = 1e-9, .atol = 1e-9});
  Integrator<double> plain(Method::kDopri5, {.rtol = 1e-9, .atol = 1e-9}, 2);
  plain.set_recording(true);
  plain.reset(0.0, kY0);
  ASSERT_EQ(plain.advance_to(linear_rhs(kP0), kEndTime), IntegrationStatus::kSuccess);
  EXPECT_EQ(dual.recorded_steps(), plain.recorded_steps());
  EXPECT_EQ(dual.stats().num_rejected_steps, plain.stats().num_rejected_steps);
  EXPECT_EQ(dual.y()(0).value(), plain.y()(0));
  EXPECT_EQ(dual.y()(1).value(), plain.y()(1));
}

// The pendulum's y(T) integrated adaptively on dual numbers with every input seeded.
template <class D>
VectorX<D> integrate_pendulum(Method method, const IntegratorOptions& options) {
  const VectorX<D> seeded = seed<D>(Eigen::Vector4d(kPendulumInputs.data()));
  Integrator<D> integrator(method, options, 2);
  integrator.reset(0.0, seeded.head(2));
  EXPECT_EQ(integrator.advance_to(pendulum_rhs(seeded(2), seeded(3)), kEndTime),
            IntegrationStatus::kSuccess);
  return integrator.y();
}

TEST(OdeSensitivity, FixedLaneStageSumsAreBitwiseThoseOfTheScalarExpression) {
  // Dual<N> forms the stage sums lane by lane on plain arrays; DynamicDual goes through
  // the scalar operators. Both must give the same bits, value and derivatives, for every
  // method (fixed steps for RK4).
  for (const Method method : {Method::kRk4, Method::kRkf45, Method::kDopri5, Method::kDop853}) {
    SCOPED_TRACE(::testing::Message() << "method " << static_cast<int>(method));
    const IntegratorOptions options = method == Method::kRk4
                                          ? IntegratorOptions{.fixed_step = 1.0 / 64.0}
                                          : IntegratorOptions{.rtol = 1e-9, .atol = 1e-9};
    const VectorX<Dual<4>> lanes = integrate_pendulum<Dual<4>>(method, options);
    const VectorX<DynamicDual<8>> scalar = integrate_pendulum<DynamicDual<8>>(method, options);
    for (Eigen::Index i = 0; i < 2; ++i) {
      EXPECT_EQ(lanes(i).value(), scalar(i).value());
      for (int d = 0; d < 4; ++d) EXPECT_EQ(lanes(i).derivative(d), scalar(i).derivative(d));
    }
  }
}

// The pendulum's y(T) replayed on the frozen steps for inputs (theta0, omega0, a, c).
template <class S>
Eigen::Matrix<S, Eigen::Dynamic, 1> replay_pendulum(const std::array<S, 4>& inputs,
                                                    std::span<const double> steps) {
  Integrator<S> integrator(Method::kDopri5, {.rtol = 1e-9, .atol = 1e-9}, 2);
  Eigen::Matrix<S, Eigen::Dynamic, 1> y0(2);
  y0 << inputs[0], inputs[1];
  integrator.reset(0.0, y0);
  EXPECT_EQ(integrator.replay_to(pendulum_rhs(inputs[2], inputs[3]), steps),
            IntegrationStatus::kSuccess);
  return integrator.y();
}

TEST(OdeSensitivity, NonlinearPendulumMatchesCentralDifferencesOfReplays) {
  // The nominal adaptive double run fixes the step sequence.
  Integrator<double> plain(Method::kDopri5, {.rtol = 1e-9, .atol = 1e-9}, 2);
  plain.set_recording(true);
  plain.reset(0.0, Eigen::Vector2d(kPendulumInputs[0], kPendulumInputs[1]));
  ASSERT_EQ(plain.advance_to(pendulum_rhs(kPendulumInputs[2], kPendulumInputs[3]), kEndTime),
            IntegrationStatus::kSuccess);
  const std::vector<double> steps = plain.recorded_steps();
  ASSERT_GT(steps.size(), 10u);

  // The dual run (adaptive, all four inputs seeded) takes the same steps.
  using D = Dual<4>;
  const VectorX<D> seeded = seed<D>(Eigen::Vector4d(kPendulumInputs.data()));
  Integrator<D> dual(Method::kDopri5, {.rtol = 1e-9, .atol = 1e-9}, 2);
  dual.set_recording(true);
  VectorX<D> y0(2);
  y0 << seeded(0), seeded(1);
  dual.reset(0.0, y0);
  ASSERT_EQ(dual.advance_to(pendulum_rhs(seeded(2), seeded(3)), kEndTime),
            IntegrationStatus::kSuccess);
  EXPECT_EQ(dual.recorded_steps(), steps);
  const Eigen::MatrixXd jac = jacobian(dual.y());

  // Fourth-order central differences of the replayed double map with h = 1e-3 (inputs of
  // size 0.2 ... 4): the map is smooth, truncation ~h^4 |y^(5)|/30 ~ 1e-13 |y^(5)|, rounding
  // ~ N eps |y| / h ~ 1e-11 with N ~ 100 steps (measured: <= 5e-12). Asserted: 1e-10
  // absolute (|y| ~ 1).
  const double h = 1e-3;
  for (std::size_t j = 0; j < 4; ++j) {
    auto at = [&](double offset) {
      std::array<double, 4> inputs = kPendulumInputs;
      inputs[j] += offset;
      return Eigen::Vector2d(replay_pendulum(inputs, steps));
    };
    const Eigen::Vector2d cd = (at(-2 * h) - 8 * at(-h) + 8 * at(h) - at(2 * h)) / (12 * h);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(jac(i, static_cast<Eigen::Index>(j)), cd(i), 1e-10)
          << "d y" << i << " / d input " << j;
    }
  }
  // Replaying on duals gives bitwise the adaptive dual run.
  const std::array<D, 4> dual_inputs = {seeded(0), seeded(1), seeded(2), seeded(3)};
  const VectorX<D> replayed = replay_pendulum(dual_inputs, steps);
  EXPECT_EQ(jacobian(replayed), jac);
}

TEST(OdeSensitivity, LinearSystemMatchesCentralDifferencesOfReplays) {
  Integrator<double> plain(Method::kDopri5, {.rtol = 1e-10, .atol = 1e-10}, 2);
  plain.set_recording(true);
  plain.reset(0.0, kY0);
  ASSERT_EQ(plain.advance_to(linear_rhs(kP0), kEndTime), IntegrationStatus::kSuccess);
  const std::vector<double> steps = plain.recorded_steps();
  const auto dual = integrate_linear_dual<Dual<3>>(Method::kDopri5, {.rtol = 1e-10, .atol = 1e-10});
  ASSERT_EQ(dual.recorded_steps(), steps);
  const Eigen::MatrixXd jac = jacobian(dual.y());
  auto replay = [&](const Eigen::Vector2d& y0, double p) {
    Integrator<double> integrator(Method::kDopri5, {.rtol = 1e-10, .atol = 1e-10}, 2);
    integrator.reset(0.0, y0);
    EXPECT_EQ(integrator.replay_to(linear_rhs(p), steps), IntegrationStatus::kSuccess);
    return Eigen::Vector2d(integrator.y());
  };
  // In y0 the replayed map is linear: a central difference is exact up to rounding,
  // ~ N eps |y| / h = 1e-13 for h = 1e-2 (measured: 1.3e-14). In p it is a polynomial:
  // fourth-order differences with h = 1e-3, error ~1e-11 as for the pendulum (measured:
  // 7e-13).
  for (int j = 0; j < 2; ++j) {
    const double h = 1e-2;
    const Eigen::Vector2d e = Eigen::Vector2d::Unit(j);
    const Eigen::Vector2d cd = (replay(kY0 + h * e, kP0) - replay(kY0 - h * e, kP0)) / (2 * h);
    EXPECT_LT((jac.col(j) - cd).cwiseAbs().maxCoeff(), 1e-12);
  }
  const double h = 1e-3;
  const Eigen::Vector2d cd = (replay(kY0, kP0 - 2 * h) - 8 * replay(kY0, kP0 - h) +
                              8 * replay(kY0, kP0 + h) - replay(kY0, kP0 + 2 * h)) /
                             (12 * h);
  EXPECT_LT((jac.col(2) - cd).cwiseAbs().maxCoeff(), 1e-10);
}

}  // namespace
}  // namespace tomp::ad
