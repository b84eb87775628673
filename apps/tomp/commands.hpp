// SPDX-License-Identifier: Apache-2.0
// The subcommands of `tomp`. Each returns the process's exit status; input errors are thrown
// (tomp::ParseError, tomp::InvalidArgument, UsageError) and mapped to exit status 2 by main.
#pragma once

#include <string>
#include <vector>

#include "exit_status.hpp"

namespace tomp::cli {

/// Arguments of `tomp solve`.
struct SolveArguments {
  std::string file;
  std::string json;                   ///< --json OUT (empty: none)
  std::string csv;                    ///< --csv OUT
  std::string plot;                   ///< --plot OUT.svg|OUT.png
  std::vector<std::string> settings;  ///< --set NAME=VALUE, in order
  bool quiet = false;                 ///< no iteration log
  std::string checkpoint;             ///< --checkpoint FILE: the iterate, after every iteration
  std::string resume;                 ///< --resume FILE: start from a checkpoint's x
};

/// `tomp solve`: solves, prints the summary on stdout, writes the requested result files.
ExitStatus solve_command(const SolveArguments& arguments);

/// `tomp check FILE`: loads and validates, prints a summary of the problem.
ExitStatus check_command(const std::string& file, const std::vector<std::string>& settings);

/// `tomp bench DIR|FILE...`: solves every file, compares with the references, one line each
/// and "N of M within tolerance"; kConverged only when every file with a reference passed.
ExitStatus bench_command(const std::vector<std::string>& paths);

}  // namespace tomp::cli
