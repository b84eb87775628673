// SPDX-License-Identifier: Apache-2.0
// The Manutec r3 model against the reference accelerations of the original symbolic routine
// (R3M2SI, shared/design/manutec-r3.md Section 7): every row of the CSV, relative error
// <= 1e-12 (absolute for entries below 1); and the same model instantiated for dual numbers
// gives the same values and derivatives that agree with central differences.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "examples/manutec_r3.hpp"

namespace {

using tomp::examples::ManutecR3Model;

struct Row {
  double load;
  std::array<double, 3> q, qd, torque, qdd;
};

std::vector<Row> read_rows() {
  std::ifstream file(std::string(TOMP_SOURCE_DIR) + "/tests/manutec/data/manutec-r3-accel.csv");
  EXPECT_TRUE(file.good());
  std::vector<Row> rows;
  std::string line;
  std::getline(file, line);  // header
  while (std::getline(file, line)) {
    if (line.empty()) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream in(line);
    Row row{};
    in >> row.load;
    for (auto* group : {&row.q, &row.qd, &row.torque, &row.qdd}) {
      for (double& v : *group) in >> v;
    }
    EXPECT_FALSE(in.fail()) << line;
    rows.push_back(row);
  }
  return rows;
}

TEST(ManutecR3Model, ReproducesEveryReferenceRow) {
  const auto rows = read_rows();
  ASSERT_EQ(rows.size(), 20U);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto& row = rows[r];
    const ManutecR3Model model(row.load);
    std::array<double, 3> qdd{};
    model.accelerations(row.q, row.qd, row.torque, qdd);
    for (int i = 0; i < 3; ++i) {
      const double reference = row.qdd[static_cast<std::size_t>(i)];
      const double error = std::abs(qdd[static_cast<std::size_t>(i)] - reference) /
                           std::max(1.0, std::abs(reference));
      EXPECT_LE(error, 1e-12) << "row " << r + 1 << ", qdd" << i + 1 << ": " << qdd[i] << " vs "
                              << reference;
    }
  }
}

TEST(ManutecR3Model, RestAtTheUprightPoseIsAnEquilibriumForEveryLoad) {
  for (const double load : {0.0, 7.5, 15.0}) {
    const ManutecR3Model model(load);
    const std::array<double, 3> zero{};
    std::array<double, 3> qdd{1.0, 1.0, 1.0};
    model.accelerations(zero, zero, zero, qdd);
    for (const double a : qdd) EXPECT_EQ(a, 0.0);
  }
}

TEST(ManutecR3Model, DualNumbersGiveTheValueAndDerivativesOfTheDoubleModel) {
  using Dual = tomp::ad::Dual<3>;
  const auto rows = read_rows();
  const auto& row = rows.at(10);
  const ManutecR3Model model(row.load);
  // Derivatives with respect to q2, q3 and qd2.
  std::array<Dual, 3> q, qd, torque, qdd;
  for (int i = 0; i < 3; ++i) {
    q[i] = Dual(row.q[i]);
    qd[i] = Dual(row.qd[i]);
    torque[i] = Dual(row.torque[i]);
  }
  q[1] = Dual::variable(row.q[1], 0);
  q[2] = Dual::variable(row.q[2], 1);
  qd[1] = Dual::variable(row.qd[1], 2);
  model.accelerations(q, qd, torque, qdd);
  std::array<double, 3> value{};
  model.accelerations(row.q, row.qd, row.torque, value);
  const double h = 1e-6;
  auto at = [&](int which, double delta) {
    auto q_ = row.q;
    auto qd_ = row.qd;
    if (which == 0) q_[1] += delta;
    if (which == 1) q_[2] += delta;
    if (which == 2) qd_[1] += delta;
    std::array<double, 3> out{};
    model.accelerations(q_, qd_, row.torque, out);
    return out;
  };
  for (int d = 0; d < 3; ++d) {
    const auto plus = at(d, h), minus = at(d, -h);
    for (int i = 0; i < 3; ++i) {
      EXPECT_DOUBLE_EQ(qdd[i].value(), value[i]);
      const double central = (plus[i] - minus[i]) / (2 * h);
      EXPECT_NEAR(qdd[i].derivative(d), central, 1e-6 * std::max(1.0, std::abs(central)))
          << "d qdd" << i + 1 << " / d x" << d;
    }
  }
}

}  // namespace
