// SPDX-License-Identifier: Apache-2.0
// The CSV result: header t,<states…>,<controls…> and one row per output point that reads back
// to the trajectory's numbers exactly.
#include "tomp/io/csv_trajectory.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "tests/io/solved_brachistochrone.hpp"

namespace tomp::io {
namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    lines.push_back(line);
  }
  return lines;
}

TEST(TrajectoryCsv, HeaderAndOneRowPerOutputPoint) {
  const auto& trajectory = testing::solved_brachistochrone().solution.trajectory;
  const auto lines = lines_of(trajectory_csv(trajectory));
  ASSERT_EQ(lines.size(), trajectory.time.size() + 1);
  EXPECT_EQ(lines.front(), "t,x,y,v,theta");
  for (std::size_t k = 0; k < trajectory.time.size(); ++k) {
    std::istringstream row(lines[k + 1]);
    std::vector<double> values;
    for (std::string cell; std::getline(row, cell, ',');) {
      values.push_back(std::stod(cell));
    }
    ASSERT_EQ(values.size(), 5u) << lines[k + 1];
    EXPECT_EQ(values[0], trajectory.time[k]);
    for (Eigen::Index i = 0; i < 3; ++i) {
      EXPECT_EQ(values[static_cast<std::size_t>(1 + i)],
                trajectory.states(i, static_cast<Eigen::Index>(k)));
    }
    EXPECT_EQ(values[4], trajectory.controls(0, static_cast<Eigen::Index>(k)));
  }
}

TEST(TrajectoryCsv, ProblemWithoutControls) {
  ocp::Trajectory trajectory;
  trajectory.time = {0.0, 0.5};
  trajectory.state_names = {"w"};
  trajectory.states = Eigen::MatrixXd{{1.0, 0.25}};
  trajectory.controls.resize(0, 2);
  EXPECT_EQ(trajectory_csv(trajectory), "t,w\n0,1\n0.5,0.25\n");
}

TEST(TrajectoryCsv, RejectsMismatchedNames) {
  ocp::Trajectory trajectory;
  trajectory.time = {0.0, 1.0};
  trajectory.state_names = {"a", "b"};
  trajectory.states = Eigen::MatrixXd::Zero(1, 2);
  EXPECT_THROW(trajectory_csv(trajectory), InvalidArgument);
}

}  // namespace
}  // namespace tomp::io
