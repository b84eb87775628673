// SPDX-License-Identifier: Apache-2.0
// The exit statuses of `tomp` (problem-format.md, "The command line").
#pragma once

#include <stdexcept>

namespace tomp::cli {

/// What the process returns.
enum class ExitStatus : int {
  kConverged = 0,     ///< the solve converged (bench: every file passed)
  kNotConverged = 1,  ///< solved but not converged (bench: some file failed)
  kInputError = 2,    ///< unreadable file, bad TOML or expression, inconsistent problem, bad option
  kInternalError = 3,  ///< anything else: a result that cannot be written, gnuplot failing, a bug
  /// SIGINT or SIGTERM stopped the solve; the result files hold the last iterate (status
  /// "interrupted"). 128 + SIGINT, the shell's convention for a process ended by Ctrl-C.
  kInterrupted = 130,
};

/// An input error found by the command line itself (bad --set, a missing output folder, ...):
/// reported as one message, exit status 2, before any result file is written.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tomp::cli
