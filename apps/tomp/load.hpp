// SPDX-License-Identifier: Apache-2.0
// Reading a problem file for a command: the --set overrides and a readable-file check, so that
// an unreadable file is one clear input error.
#pragma once

#include <string>
#include <vector>

#include "tomp/loader/problem_file.hpp"

namespace tomp::cli {

/// Splits "NAME=VALUE" settings into overrides; throws UsageError for a setting without '='
/// or with an empty name or value.
std::vector<loader::Override> parse_settings(const std::vector<std::string>& settings);

/// Loads the file with the overrides; throws UsageError when the file cannot be read, and
/// whatever the loader throws for its content (ParseError, InvalidArgument).
loader::ProblemFile load(const std::string& file, const std::vector<std::string>& settings);

}  // namespace tomp::cli
