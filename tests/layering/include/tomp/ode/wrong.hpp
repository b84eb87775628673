// SPDX-License-Identifier: Apache-2.0
// A fixture of tests/CMakeLists.txt (layering.*), never compiled: ode may not know ocp.
#pragma once
#include "tomp/ocp/solve.hpp"
