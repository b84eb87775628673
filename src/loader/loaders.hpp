// SPDX-License-Identifier: Apache-2.0
// The two kinds of problem file: each reads its sections (after the common ones) and builds
// the problem through the public API of ocp or nlp.
#pragma once

#include "file_reader.hpp"

namespace tomp::loader::detail {

/// Builds an optimal-control problem from a file with [states] / [dynamics].
OcpFile load_ocp(Source& source, const toml::table& root);

/// Builds a static NLP from a file with [variables].
NlpFile load_nlp(Source& source, const toml::table& root);

/// The expression of a TOML value at `key`: a string, or a number taken as its text.
const model::Expression* expression_at(Source& source,
                                       Names& names,
                                       const toml::node& node,
                                       std::string_view key);

/// Constraint bounds from the keys equals / lower / upper of `table` (numbers or constant
/// expressions); fails when none or a contradictory set is given.
struct Bounds {
  std::optional<double> equals;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
};
Bounds read_bounds(Source& source,
                   Names& names,
                   const toml::table& table,
                   std::string_view key,
                   bool allow_equals);

/// Evaluates the [definitions] once in the widest scope, so that unknown names and cycles
/// are reported even in definitions nothing uses.
void check_definitions(Names& names, Context context);

/// Declares the [definitions] and parses their expressions.
void declare_definitions(Source& source, Names& names, const toml::table* definitions, bool ocp);

}  // namespace tomp::loader::detail
