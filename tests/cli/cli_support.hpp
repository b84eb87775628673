// SPDX-License-Identifier: Apache-2.0
// Runs the built `tomp` binary (path from the TOMP_CLI_BINARY compile definition) with
// arguments and captures its exit status, standard output and standard error.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace tomp::cli::testing {

/// What a run of tomp produced.
struct Run {
  int status = -1;  ///< exit status (-1: did not exit normally)
  std::string out;  ///< standard output
  std::string err;  ///< standard error
};

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

/// A single-quoted shell word.
inline std::string shell_word(const std::string& text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  out += '\'';
  return out;
}

/// Runs `tomp ARGS...` in the source folder (so relative paths like examples/x.toml work);
/// environment is prepended to the command (e.g. "PATH=/x").
inline Run run_tomp(const std::vector<std::string>& arguments,
                    const std::filesystem::path& scratch,
                    const std::string& environment = "") {
  const auto out_file = scratch / "stdout.txt";
  const auto err_file = scratch / "stderr.txt";
  std::string command = "cd ";
  command += shell_word(TOMP_SOURCE_DIR);
  command += " && ";
  command += environment;
  command += ' ';
  command += shell_word(TOMP_CLI_BINARY);
  for (const auto& a : arguments) {
    command += ' ';
    command += shell_word(a);
  }
  command += " >";
  command += shell_word(out_file.string());
  command += " 2>";
  command += shell_word(err_file.string());
  const int raw = std::system(command.c_str());
  Run run;
  run.status = raw != -1 && WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  run.out = read_file(out_file);
  run.err = read_file(err_file);
  return run;
}

}  // namespace tomp::cli::testing
