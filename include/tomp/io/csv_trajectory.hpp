// SPDX-License-Identifier: Apache-2.0
// The CSV result file of problem-format.md: the trajectory on the output grid.
#pragma once

#include <string>

#include "tomp/ocp/solution.hpp"

namespace tomp::io {

/// The CSV text of a trajectory: the header line "t,<states…>,<controls…>" and one row per
/// output point, numbers in the shortest form that reads back to the same double.
std::string trajectory_csv(const ocp::Trajectory& trajectory);

}  // namespace tomp::io
