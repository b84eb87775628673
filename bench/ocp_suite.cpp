// SPDX-License-Identifier: Apache-2.0
// The optimal-control suite of issue 9: every problem file of tests/data (the shared
// benchmark files) and tests/data/robustness (the failure-class reproducers), each with its
// own [options] and exact gradients where possible, plus the brachistochrone of Kraft (1994)
// with and without its state constraint and the Manutec r3 robot (Kraft 1994, Section 4.2)
// at 11 and 21 knots, with and without its speed limits, from the cold guess. One line per
// problem: status, objective against the
// file's verified reference, iterations (elastic ones), evaluations, time; then "N of M
// within tolerance" and the goal "no problem above 150 iterations".
// Usage: ocp_suite [--smoke] [--log PREFIX] [--derivative-scaling on|off] [directory ...]
// (default: the source tree's tests/data); --log writes the iteration log of the problems
// whose name starts with PREFIX; --derivative-scaling overrides SolveOptions::
// derivative_scaling for every problem (to compare the suite with and without it).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "examples/brachistochrone.hpp"
#include "examples/manutec_r3.hpp"
#include "tomp/loader/problem_file.hpp"

namespace {

namespace fs = std::filesystem;

struct Entry {
  std::string name;
  tomp::ocp::Problem problem;
  tomp::ocp::SolveOptions options;
  double reference = std::nan("");
  double tolerance = std::nan("");
};

std::vector<fs::path> problem_files(const std::vector<fs::path>& directories) {
  std::vector<fs::path> files;
  for (const auto& directory : directories) {
    if (!fs::is_directory(directory)) continue;
    for (const auto& item : fs::recursive_directory_iterator(directory)) {
      if (item.is_regular_file() && item.path().extension() == ".toml")
        files.push_back(item.path());
    }
  }
  // S1, S2, ..., S14, then R1, ...: by the prefix letter, then its number.
  auto key = [](const fs::path& p) {
    const std::string name = p.filename().string();
    const char kind = name.empty() ? ' ' : name[0];
    const int number = std::atoi(name.c_str() + 1);
    return std::tuple{kind == 'S' ? 0 : 1, number, name};
  };
  std::sort(
      files.begin(), files.end(), [&](const auto& a, const auto& b) { return key(a) < key(b); });
  return files;
}

}  // namespace

int main(int argc, char** argv) {
  bool smoke = false;
  std::string log_prefix;
  std::optional<bool> derivative_scaling;
  std::vector<fs::path> directories;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--smoke") == 0) {
      smoke = true;
    } else if (std::strcmp(argv[i], "--log") == 0 && i + 1 < argc) {
      log_prefix = argv[++i];
    } else if (std::strcmp(argv[i], "--derivative-scaling") == 0 && i + 1 < argc) {
      derivative_scaling = std::strcmp(argv[++i], "on") == 0;
    } else {
      directories.emplace_back(argv[i]);
    }
  }
  if (directories.empty()) directories.emplace_back(fs::path(TOMP_SOURCE_DIR) / "tests" / "data");

  std::vector<Entry> entries;
  for (const auto& path : problem_files(directories)) {
    const std::string name = path.stem().string();
    // The smoke run (ctest) keeps three quick files.
    if (smoke && name.rfind("S3-", 0) != 0 && name.rfind("S4-", 0) != 0 &&
        name.rfind("R2a-", 0) != 0)
      continue;
    auto file = tomp::loader::load_problem_file(path);
    if (!file.is_ocp()) continue;
    auto& ocp = std::get<tomp::loader::OcpFile>(file.content);
    Entry entry{name, std::move(ocp.problem), ocp.options};
    if (file.reference) {
      entry.reference = file.reference->objective;
      entry.tolerance = file.reference->tolerance;
    }
    entries.push_back(std::move(entry));
  }
  // The brachistochrone with the paper's settings. Unconstrained, the optimal angle is
  // linear in time, so the linear control on any grid reaches the analytic t_B = sqrt(pi);
  // constrained, the converged value on this grid (1.7952 in Kraft 1994, Table I).
  for (const bool constrained : {true, false}) {
    if (smoke && !constrained) continue;
    Entry entry{constrained ? "brachistochrone-constrained-21" : "brachistochrone-free-21",
                tomp::examples::make_brachistochrone({.constrained = constrained, .knots = 21}),
                tomp::examples::brachistochrone_options()};
    entry.reference = constrained ? 1.795243 : std::sqrt(std::numbers::pi);
    entry.tolerance = 1e-5;
    entries.push_back(std::move(entry));
  }

  // The robot from u = 0, tf = 1 with the paper's settings. References: at 11 knots those of
  // examples/manutec-r3{,-constrained}.toml (an independent implementation of the same
  // discretization); at 21 knots tomp's own converged values (docs/examples.md, load study,
  // L = 0), as no independent value exists. The goals: constrained tf <= 0.8236 in
  // <= 60 iterations at 11 knots, tf <= 0.8200 in <= 80 at 21; unconstrained <= 50 at 11.
  if (!smoke) {
    for (const int knots : {11, 21}) {
      for (const bool constrained : {false, true}) {
        Entry entry{fmt::format("manutec-r3{}-{}", constrained ? "-constrained" : "", knots),
                    tomp::examples::make_manutec_r3({.constrained = constrained, .knots = knots}),
                    tomp::examples::manutec_r3_options()};
        entry.reference =
            knots == 11 ? (constrained ? 0.8235 : 0.5977) : (constrained ? 0.8199 : 0.5931);
        entry.tolerance = 1e-3;
        entries.push_back(std::move(entry));
      }
    }
  }

  fmt::print("{:<40} {:>18} {:>14} {:>14} {:>9} {:>9} {:>6} {:>6} {:>9}\n",
             "problem",
             "status",
             "objective",
             "reference",
             "|diff|",
             "iter(el)",
             "fevals",
             "gevals",
             "seconds");
  int within = 0, bounded = 0;
  for (auto& entry : entries) {
    entry.options.check_solution = false;
    if (derivative_scaling) entry.options.derivative_scaling = *derivative_scaling;
    std::ostringstream log;
    const bool logged = !log_prefix.empty() && entry.name.rfind(log_prefix, 0) == 0;
    if (logged) entry.options.log = &log;
    const auto start = std::chrono::steady_clock::now();
    const auto solution = tomp::ocp::solve(entry.problem, entry.options);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double diff = std::abs(solution.objective - entry.reference);
    const bool ok = solution.converged() && diff <= entry.tolerance;
    within += ok ? 1 : 0;
    bounded += solution.iterations <= 150 ? 1 : 0;
    fmt::print("{:<40} {:>18} {:>14.9g} {:>14.9g} {:>9.2e} {:>9} {:>6} {:>6} {:>9.3f} {}\n",
               entry.name,
               tomp::ocp::to_string(solution.status),
               solution.objective,
               entry.reference,
               diff,
               fmt::format("{}({})", solution.iterations, solution.elastic_iterations),
               solution.function_evaluations,
               solution.gradient_evaluations,
               seconds,
               ok ? "" : "!");
    if (logged) fmt::print("{}{}\n", log.str(), solution.message);
  }
  fmt::print("{} of {} within tolerance (converged and |objective - reference| <= tolerance)\n",
             within,
             entries.size());
  fmt::print("{} of {} in at most 150 iterations\n", bounded, entries.size());
  return 0;
}
