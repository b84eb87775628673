// SPDX-License-Identifier: Apache-2.0
// A fixture of tests/CMakeLists.txt (layering.*), never compiled: a private header of ocp.
#include "../ocp/simulator.hpp"
#include "tomp/error.hpp"
