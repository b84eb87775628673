// SPDX-License-Identifier: Apache-2.0
// The Manutec r3 industrial robot with its hand joints blocked (3 degrees of freedom,
// "DFVLR model 2") and the time-optimal point-to-point problem of Kraft (1994),
// Section 4.2. The model follows the closed form of shared/design/manutec-r3.md (mass
// matrix, Coriolis/centrifugal and gravity terms from named body data), written once
// generic over the scalar so that tomp differentiates it exactly. The load mass L [kg]
// is a parameter of the model (ManutecR3Model::load), not a constant.
//
// This header lives in examples/ (not in the installed include/ tree) because it is an
// application of the library, shared by the example program, its tests and the benchmark.
#pragma once

#include <array>
#include <string>
#include <tomp/tomp.hpp>

namespace tomp::examples {

/// The rigid-body dynamics qdd = M(q)⁻¹ (T − h(q, qd) − G(q)) of the Manutec r3 with a point
/// load L at the tool tip. The lumped coefficients (linear in L) are computed once per load.
class ManutecR3Model {
 public:
  /// Torque limits at the gear outputs [N m] (7.5 V times |Fc|).
  static constexpr std::array<double, 3> kTorqueLimit = {945.0, 1890.0, 540.0};
  /// Hardware angle limits |q_i| [rad].
  static constexpr std::array<double, 3> kAngleLimit = {2.97, 2.01, 2.86};
  /// Hardware speed limits |qd_i| [rad/s].
  static constexpr std::array<double, 3> kSpeedLimit = {3.0, 1.5, 5.2};

  /// The model with load mass `load` [kg] (the data is given for 0..15 kg).
  explicit ManutecR3Model(double load = 0.0) : load_(load) {
    constexpr double J1 = 1.16, m2 = 56.5, a2x = 0.172, a2z = 0.205;
    constexpr double A2xx = 2.58, A2yy = 2.73, A2zz = 0.64, A2xz = -0.46;
    constexpr double m3 = 60.3, a3x = 0.028, a3z = 0.202;
    constexpr double A3xx = 5.41, A3yy = 5.6, A3zz = 0.39, A3xz = 0.33;
    constexpr double l2 = 0.5, l3 = 0.98, Im = 1.3e-3, r1 = -105.0, r2 = 210.0, r3 = 60.0;
    const double L = load;
    p11_ = J1 + Im * r1 * r1 + A2zz + A3zz + m2 * a2x * a2x + m3 * a3x * a3x;
    alpha2_ = A2yy - A2zz + m2 * a2z * a2z + (m3 + L) * l2 * l2;
    alpha3_ = A3yy - A3zz + m3 * a3z * a3z + L * l3 * l3;
    delta2_ = m2 * a2z + (m3 + L) * l2;
    delta3_ = m3 * a3z + L * l3;
    beta_ = l2 * delta3_;
    gamma2_ = A2xz - m2 * a2x * a2z - m3 * a3x * l2;
    gamma3_ = A3xz - m3 * a3x * a3z;
    p22_ = A2xx + m2 * a2z * a2z + Im * r2 * r2 + A3xx + m3 * (l2 * l2 + a3z * a3z) +
           L * (l2 * l2 + l3 * l3);
    p23_ = A3xx + m3 * a3z * a3z + L * l3 * l3 + Im * r3;
    p33_ = A3xx + m3 * a3z * a3z + L * l3 * l3 + Im * r3 * r3;
  }

  /// The load mass [kg].
  double load() const { return load_; }

  /// Joint accelerations qdd from angles q, rates qd and gear-output torques T (each
  /// indexable by 0..2; any scalar type with sin/cos found by ADL or in std).
  template <class Q, class Qd, class Torque, class Out>
  void accelerations(const Q& q, const Qd& qd, const Torque& T, Out& qdd) const {
    using std::cos, std::sin;
    constexpr double g = 9.81;
    const auto s2 = sin(q[1]), c2 = cos(q[1]), s3 = sin(q[2]), c3 = cos(q[2]);
    const auto s23 = sin(q[1] + q[2]), c23 = cos(q[1] + q[2]);
    const auto &qd1 = qd[0], &qd2 = qd[1], &qd3 = qd[2];

    // Mass matrix (symmetric; depends on q2 and q3 only).
    const auto m11 = p11_ + alpha2_ * s2 * s2 + alpha3_ * s23 * s23 + 2.0 * beta_ * s2 * s23;
    const auto m12 = gamma2_ * c2 + gamma3_ * c23;
    const auto m13 = gamma3_ * c23;
    const auto m22 = p22_ + 2.0 * beta_ * c3;
    const auto m23 = p23_ + beta_ * c3;
    const double m33 = p33_;

    // Coriolis and centrifugal terms through D2 = ∂M11/∂q2 and D3 = ∂M11/∂q3.
    const auto sin_2q2 = 2.0 * s2 * c2;
    const auto sin_2q23 = 2.0 * s23 * c23;
    const auto sin_2q2_q3 = s2 * c23 + c2 * s23;  // sin(2 q2 + q3)
    const auto d2 = alpha2_ * sin_2q2 + alpha3_ * sin_2q23 + 2.0 * beta_ * sin_2q2_q3;
    const auto d3 = alpha3_ * sin_2q23 + 2.0 * beta_ * s2 * c23;
    const auto qd23 = qd2 + qd3;
    const auto h1 =
        d2 * qd1 * qd2 + d3 * qd1 * qd3 - gamma2_ * s2 * qd2 * qd2 - gamma3_ * s23 * qd23 * qd23;
    const auto h2 = -0.5 * d2 * qd1 * qd1 - beta_ * s3 * (2.0 * qd2 * qd3 + qd3 * qd3);
    const auto h3 = -0.5 * d3 * qd1 * qd1 + beta_ * s3 * qd2 * qd2;

    // Gravity G = dV/dq with V = g (δ2 c2 + δ3 c23); G1 = 0.
    const auto g2 = -g * (delta2_ * s2 + delta3_ * s23);
    const auto g3 = -g * delta3_ * s23;

    const auto b1 = T[0] - h1;
    const auto b2 = T[1] - h2 - g2;
    const auto b3 = T[2] - h3 - g3;

    // M⁻¹ b by the symmetric adjugate: the cofactors of a symmetric 3×3 matrix.
    const auto c11 = m22 * m33 - m23 * m23;
    const auto c12 = m13 * m23 - m12 * m33;
    const auto c13 = m12 * m23 - m13 * m22;
    const auto c22 = m11 * m33 - m13 * m13;
    const auto c23m = m12 * m13 - m11 * m23;
    const auto c33 = m11 * m22 - m12 * m12;
    const auto det = m11 * c11 + m12 * c12 + m13 * c13;
    qdd[0] = (c11 * b1 + c12 * b2 + c13 * b3) / det;
    qdd[1] = (c12 * b1 + c22 * b2 + c23m * b3) / det;
    qdd[2] = (c13 * b1 + c23m * b2 + c33 * b3) / det;
  }

 private:
  double load_;
  double p11_, alpha2_, alpha3_, delta2_, delta3_, beta_, gamma2_, gamma3_, p22_, p23_, p33_;
};

/// The variants of the time-optimal Manutec r3 problem (Kraft 1994, Section 4.2).
struct ManutecR3Setup {
  bool constrained = false;  ///< impose the hardware angle and speed limits as state bounds
  double load = 0.0;         ///< load mass L [kg]
  int knots = 11;            ///< control knots of each normalized torque
  control::Interpolation order = control::Interpolation::kLinear;  ///< torque interpolation
  double tf_guess = 1.0;                                           ///< guess of the final time [s]
};

/// Builds the problem: states (q1, q2, q3, qd1, qd2, qd3), controls u1..u3 ∈ [-1, 1]
/// (T_i = Tmax_i u_i, guess 0), parameter tf ∈ [0.1, 5] (time scaled to [0, 1] by tomp),
/// cost tf, rest-to-rest boundary values of the paper. The state bounds of the
/// constrained variant are imposed on SolveOptions::communication_points.
inline ocp::Problem make_manutec_r3(const ManutecR3Setup& setup = {}) {
  constexpr std::array<double, 3> q0 = {0.2286, 0.3107, 1.7541};
  constexpr std::array<double, 3> qf = {-0.1466, 0.7313, -1.8929};
  constexpr std::array<const char*, 3> kAngleNames = {"q1", "q2", "q3"};
  constexpr std::array<const char*, 3> kSpeedNames = {"qd1", "qd2", "qd3"};
  constexpr std::array<const char*, 3> kControlNames = {"u1", "u2", "u3"};
  ocp::Problem problem;
  for (int i = 0; i < 3; ++i) {
    const double limit = setup.constrained ? ManutecR3Model::kAngleLimit[i] : ocp::kInfinity;
    problem.add_state(kAngleNames[i],
                      {.initial = q0[i], .final = qf[i], .lower = -limit, .upper = limit});
  }
  for (int i = 0; i < 3; ++i) {
    const double limit = setup.constrained ? ManutecR3Model::kSpeedLimit[i] : ocp::kInfinity;
    problem.add_state(kSpeedNames[i],
                      {.initial = 0.0, .final = 0.0, .lower = -limit, .upper = limit});
  }
  for (int i = 0; i < 3; ++i) {
    problem.add_control(
        kControlNames[i],
        {.lower = -1.0, .upper = 1.0, .guess = 0.0, .knots = setup.knots, .order = setup.order});
  }
  const auto tf =
      problem.add_parameter("tf", {.guess = setup.tf_guess, .lower = 0.1, .upper = 5.0});
  problem.set_final_time(tf);
  problem.set_dynamics(
      [model = ManutecR3Model(setup.load)](
          const auto& /*t*/, const auto& z, const auto& u, const auto& /*p*/, auto& dz) {
        using Scalar = std::decay_t<decltype(dz[0])>;
        const std::array<Scalar, 3> q = {z[0], z[1], z[2]};
        const std::array<Scalar, 3> qd = {z[3], z[4], z[5]};
        const std::array<Scalar, 3> torque = {ManutecR3Model::kTorqueLimit[0] * u[0],
                                              ManutecR3Model::kTorqueLimit[1] * u[1],
                                              ManutecR3Model::kTorqueLimit[2] * u[2]};
        std::array<Scalar, 3> qdd;
        model.accelerations(q, qd, torque, qdd);
        for (int i = 0; i < 3; ++i) {
          dz[i] = qd[i];
          dz[3 + i] = qdd[i];
        }
      });
  problem.set_mayer_cost([](const auto& end) { return end.parameter(0); });
  return problem;
}

/// The paper's settings: NLP accuracy 1e-6, integrator tolerance 1e-8; an iteration limit
/// that today's SLSQP needs on the constrained problem.
inline ocp::SolveOptions manutec_r3_options() {
  return {.tolerance = 1e-6, .max_iterations = 1000, .ode_tolerance = 1e-8};
}

}  // namespace tomp::examples
