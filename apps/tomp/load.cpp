// SPDX-License-Identifier: Apache-2.0
// --set parsing and file loading for the commands.
#include "load.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "exit_status.hpp"

namespace tomp::cli {

std::vector<loader::Override> parse_settings(const std::vector<std::string>& settings) {
  std::vector<loader::Override> overrides;
  for (const auto& setting : settings) {
    const auto equals = setting.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == setting.size()) {
      throw UsageError(fmt::format("--set '{}': expected NAME=VALUE", setting));
    }
    overrides.push_back({setting.substr(0, equals), setting.substr(equals + 1)});
  }
  return overrides;
}

loader::ProblemFile load(const std::string& file, const std::vector<std::string>& settings) {
  const auto overrides = parse_settings(settings);
  if (std::filesystem::is_directory(file)) {
    throw UsageError(fmt::format("{}: is a folder, not a problem file", file));
  }
  // Open it here so that a missing or unreadable file gets the operating system's reason.
  std::ifstream probe(file);
  if (!probe) {
    throw UsageError(fmt::format("{}: cannot read: {}", file, std::strerror(errno)));
  }
  return loader::load_problem_file(file, overrides);
}

}  // namespace tomp::cli
