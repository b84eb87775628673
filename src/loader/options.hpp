// SPDX-License-Identifier: Apache-2.0
// The [options] table and the option overrides (options.cpp holds the one table of
// options).
#pragma once

#include <toml++/toml.h>

#include "toml_access.hpp"
#include "tomp/nlp/slsqp_options.hpp"
#include "tomp/nlp/solver.hpp"
#include "tomp/ocp/options.hpp"

namespace tomp::loader::detail {

/// Reads the [options] table and the option overrides into the targets.
struct OptionTargets {
  ocp::SolveOptions* ocp = nullptr;
  nlp::SlsqpOptions* nlp = nullptr;
  bool* nlp_exact_gradients = nullptr;
  nlp::NlpSolver* nlp_solver = nullptr;  ///< NLP files: the backend
};
void read_options(Source& source, const toml::table* options, OptionTargets targets);

}  // namespace tomp::loader::detail
