// SPDX-License-Identifier: Apache-2.0
// Umbrella header of the nlp module: SLSQP (reverse communication and minimize()) and the NLP
// backend interface (SLSQP, IPOPT).
#pragma once

#include "tomp/nlp/minimize.hpp"
#include "tomp/nlp/problem.hpp"
#include "tomp/nlp/slsqp.hpp"
#include "tomp/nlp/slsqp_options.hpp"
#include "tomp/nlp/slsqp_summary.hpp"
#include "tomp/nlp/solver.hpp"
