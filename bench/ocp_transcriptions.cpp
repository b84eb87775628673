// SPDX-License-Identifier: Apache-2.0
// Single against multiple shooting (SLSQP, dense) on the brachistochrone of Kraft (1994)
// (21 knots, with and without its state constraint), on every problem file of tests/data,
// and on the constrained brachistochrone with N equal shooting segments (scaling with N).
// One line per problem and transcription: status, objective, iterations, NLP variables,
// median seconds of the repetitions and seconds per iteration; then the ratio multiple /
// single of the medians.
// Usage: ocp_transcriptions [--smoke] [--repetitions R] [--threads T] [directory]
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "examples/brachistochrone.hpp"
#include "tomp/loader/problem_file.hpp"

namespace {

namespace fs = std::filesystem;
using tomp::ocp::TranscriptionMethod;

struct Entry {
  std::string name;
  tomp::ocp::Problem problem;
  tomp::ocp::SolveOptions options;
};

struct Measured {
  tomp::ocp::Solution solution;
  double median_seconds = 0.0;
};

Measured measure(const Entry& entry, TranscriptionMethod method, int segments, int repetitions) {
  tomp::ocp::SolveOptions options = entry.options;
  options.transcription = method;
  options.shooting_segments = segments;
  options.check_solution = false;
  Measured result;
  std::vector<double> seconds;
  for (int r = 0; r < repetitions; ++r) {
    const auto start = std::chrono::steady_clock::now();
    result.solution = tomp::ocp::solve(entry.problem, options);
    seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(seconds.begin(), seconds.end());
  result.median_seconds = seconds[seconds.size() / 2];
  return result;
}

void print(const std::string& name, const char* method, const Measured& m) {
  const auto& s = m.solution;
  fmt::print("{:<40} {:>9} {:>16} {:>14.9g} {:>6} {:>6} {:>10.4f} {:>10.5f}\n",
             name,
             method,
             tomp::ocp::to_string(s.status),
             s.objective,
             s.iterations,
             s.x.size(),
             m.median_seconds,
             m.median_seconds / std::max(1, s.iterations));
}

}  // namespace

int main(int argc, char** argv) {
  bool smoke = false;
  int repetitions = 5;
  int threads = 1;
  fs::path directory = fs::path(TOMP_SOURCE_DIR) / "tests" / "data";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--smoke") == 0) {
      smoke = true;
    } else if (std::strcmp(argv[i], "--repetitions") == 0 && i + 1 < argc) {
      repetitions = std::max(1, std::atoi(argv[++i]));
    } else if (std::strcmp(argv[i], "--threads") == 0 && i + 1 < argc) {
      threads = std::max(1, std::atoi(argv[++i]));
    } else {
      directory = argv[i];
    }
  }
  if (smoke) repetitions = 1;

  std::vector<Entry> entries;
  for (const bool constrained : {true, false}) {
    entries.push_back(
        {constrained ? "brachistochrone-constrained-21" : "brachistochrone-free-21",
         tomp::examples::make_brachistochrone({.constrained = constrained, .knots = 21}),
         tomp::examples::brachistochrone_options()});
  }
  std::vector<fs::path> files;
  if (!smoke && fs::is_directory(directory)) {
    for (const auto& item : fs::directory_iterator(directory)) {
      if (item.is_regular_file() && item.path().extension() == ".toml") files.push_back(item);
    }
  }
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
    return std::atoi(a.filename().c_str() + 1) < std::atoi(b.filename().c_str() + 1);
  });
  for (const auto& path : files) {
    auto file = tomp::loader::load_problem_file(path);
    if (!file.is_ocp()) continue;
    auto& ocp = std::get<tomp::loader::OcpFile>(file.content);
    entries.push_back({path.stem().string(), std::move(ocp.problem), ocp.options});
  }
  for (auto& entry : entries) entry.options.threads = threads;

  fmt::print("repetitions {}, threads {}\n", repetitions, threads);
  fmt::print("{:<40} {:>9} {:>16} {:>14} {:>6} {:>6} {:>10} {:>10}\n",
             "problem",
             "shooting",
             "status",
             "objective",
             "iter",
             "n",
             "median s",
             "s/iter");
  for (const auto& entry : entries) {
    const Measured single = measure(entry, TranscriptionMethod::kSingle, 0, repetitions);
    const Measured multiple = measure(entry, TranscriptionMethod::kMultiple, 0, repetitions);
    print(entry.name, "single", single);
    print(entry.name, "multiple", multiple);
    fmt::print("{:<40} {:>9} time ratio multiple/single {:.2f}\n",
               entry.name,
               "",
               multiple.median_seconds / single.median_seconds);
  }
  // Scaling with the number of segments (the constrained brachistochrone, 21 knots).
  const Entry& brachistochrone = entries.front();
  for (const int segments : smoke ? std::vector<int>{10} : std::vector<int>{25, 50, 100}) {
    const Measured m =
        measure(brachistochrone, TranscriptionMethod::kMultiple, segments, repetitions);
    print(fmt::format("{} N={}", brachistochrone.name, segments), "multiple", m);
  }
  return 0;
}
