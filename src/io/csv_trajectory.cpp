// SPDX-License-Identifier: Apache-2.0
// CSV of a trajectory; fmt's "{}" gives the shortest decimal that reads back exactly.
#include "tomp/io/csv_trajectory.hpp"

#include <fmt/format.h>

#include "tomp/error.hpp"

namespace tomp::io {

std::string trajectory_csv(const ocp::Trajectory& trajectory) {
  const auto points = static_cast<Eigen::Index>(trajectory.time.size());
  const auto num_states = static_cast<Eigen::Index>(trajectory.state_names.size());
  const auto num_controls = static_cast<Eigen::Index>(trajectory.control_names.size());
  if (trajectory.states.rows() != num_states || trajectory.controls.rows() != num_controls ||
      (num_states > 0 && trajectory.states.cols() != points) ||
      (num_controls > 0 && trajectory.controls.cols() != points)) {
    throw InvalidArgument("trajectory_csv: the trajectory's names, rows and times do not match");
  }
  std::string out = "t";
  for (const auto& name : trajectory.state_names) {
    out += ',';
    out += name;
  }
  for (const auto& name : trajectory.control_names) {
    out += ',';
    out += name;
  }
  out += '\n';
  for (Eigen::Index k = 0; k < points; ++k) {
    out += fmt::format("{}", trajectory.time[static_cast<std::size_t>(k)]);
    for (Eigen::Index i = 0; i < num_states; ++i) {
      out += fmt::format(",{}", trajectory.states(i, k));
    }
    for (Eigen::Index i = 0; i < num_controls; ++i) {
      out += fmt::format(",{}", trajectory.controls(i, k));
    }
    out += '\n';
  }
  return out;
}

}  // namespace tomp::io
