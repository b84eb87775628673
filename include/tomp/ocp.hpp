// SPDX-License-Identifier: Apache-2.0
// The optimal-control module: problem description, options, solve and solution.
#pragma once

#include "tomp/ocp/model_functions.hpp"
#include "tomp/ocp/options.hpp"
#include "tomp/ocp/problem.hpp"
#include "tomp/ocp/refine.hpp"
#include "tomp/ocp/solution.hpp"
#include "tomp/ocp/solve.hpp"
