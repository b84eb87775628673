// SPDX-License-Identifier: Apache-2.0
// Single against multiple shooting, each with SLSQP (dense) and IPOPT (multiple shooting:
// the block-sparse Jacobian), on the constrained brachistochrone of Kraft (1994) (21 knots:
// 20 segments), the Manutec r3 robot (21 knots), a planar quadrotor (6 states, 2 thrusts,
// 100 segments; written here) and optionally every problem file of tests/data; then the
// time against the number of segments (50/100/200/400) on the quadrotor. One line per
// problem, transcription and backend: status, objective, iterations, NLP variables, median
// seconds of the repetitions and seconds per iteration; a configuration whose first run
// exceeds --budget seconds is run once and not tried on larger grids.
// Usage: ocp_transcriptions [--smoke] [--files] [--repetitions R] [--threads T]
//                           [--budget S] [--ipopt-history H] [--ipopt-integer NAME=V]...
//                           [--ipopt-hessian exact|limited_memory]
//                           [--segments N (the sweep only, at N)] [--only CONFIG]
//                           [--problem NAME (that entry only, no sweep)] [directory]
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "examples/brachistochrone.hpp"
#include "examples/manutec_r3.hpp"
#include "tomp/loader/problem_file.hpp"

namespace {

namespace fs = std::filesystem;
using tomp::nlp::NlpSolver;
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

/// A planar quadrotor (mass 1, arm 0.2, inertia 0.1, g = 9.81): states x, z, theta and their
/// rates, thrusts u1, u2 in [0, 20], from rest at the origin to rest at (2, 1) in 3 s with
/// the least integral of u1^2 + u2^2; `segments` control intervals (linear), hover guess.
tomp::ocp::Problem make_quadrotor(int segments) {
  constexpr double kGravity = 9.81, kArm = 0.2, kInertia = 0.1;
  tomp::ocp::Problem problem;
  const double finals[6] = {2.0, 1.0, 0.0, 0.0, 0.0, 0.0};
  const char* names[6] = {"x", "z", "theta", "vx", "vz", "omega"};
  for (int i = 0; i < 6; ++i) {
    problem.add_state(names[i], {.initial = 0.0, .final = finals[i]});
  }
  for (const char* name : {"u1", "u2"}) {
    problem.add_control(
        name, {.lower = 0.0, .upper = 20.0, .guess = kGravity / 2, .knots = segments + 1});
  }
  problem.set_final_time(3.0);
  problem.set_dynamics([](const auto&, const auto& z, const auto& u, const auto&, auto& dz) {
    using std::cos, std::sin;
    const auto thrust = u[0] + u[1];
    dz[0] = z[3];
    dz[1] = z[4];
    dz[2] = z[5];
    dz[3] = -thrust * sin(z[2]);
    dz[4] = thrust * cos(z[2]) - kGravity;
    dz[5] = kArm * (u[1] - u[0]) / kInertia;
  });
  problem.set_lagrange_cost([](const auto&, const auto&, const auto& u, const auto&) {
    return u[0] * u[0] + u[1] * u[1];
  });
  return problem;
}

tomp::ocp::SolveOptions quadrotor_options() { return {.tolerance = 1e-6, .ode_tolerance = 1e-8}; }

Measured measure(const Entry& entry,
                 TranscriptionMethod method,
                 NlpSolver solver,
                 int segments,
                 int repetitions,
                 double budget) {
  tomp::ocp::SolveOptions options = entry.options;
  options.transcription = method;
  options.shooting_segments = segments;
  options.nlp_solver = solver;
  options.check_solution = false;
  Measured result;
  std::vector<double> seconds;
  for (int r = 0; r < repetitions; ++r) {
    const auto start = std::chrono::steady_clock::now();
    result.solution = tomp::ocp::solve(entry.problem, options);
    seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (seconds.front() > budget) break;  // too slow to repeat
  }
  std::sort(seconds.begin(), seconds.end());
  result.median_seconds = seconds[seconds.size() / 2];
  return result;
}

std::string label(TranscriptionMethod method, NlpSolver solver) {
  return fmt::format("{}/{}", tomp::ocp::to_string(method), tomp::nlp::to_string(solver));
}

void print(const std::string& name, const std::string& config, const Measured& m) {
  const auto& s = m.solution;
  fmt::print("{:<34} {:>15} {:>18} {:>14.9g} {:>5} {:>5} {:>10.4f} {:>10.5f}\n",
             name,
             config,
             tomp::ocp::to_string(s.status),
             s.objective,
             s.iterations,
             s.x.size(),
             m.median_seconds,
             m.median_seconds / std::max(1, s.iterations));
  if (!s.converged()) fmt::print("{:<34}   {}\n", "", s.message);  // why it stopped
  std::fflush(stdout);                                             // progress of a long run
}

void print_header() {
  fmt::print("{:<34} {:>15} {:>18} {:>14} {:>5} {:>5} {:>10} {:>10}\n",
             "problem",
             "shooting/nlp",
             "status",
             "objective",
             "iter",
             "n",
             "median s",
             "s/iter");
}

constexpr TranscriptionMethod kMethods[] = {TranscriptionMethod::kSingle,
                                            TranscriptionMethod::kMultiple};

}  // namespace

int main(int argc, char** argv) {
  bool smoke = false;
  bool files = false;
  int repetitions = 5;
  int threads = 1;
  double budget = 30.0;
  std::string only;
  std::string problem_name;
  std::vector<int> sweep = {50, 100, 200, 400};
  bool sweep_only = false;
  int ipopt_history = tomp::nlp::IpoptOptions{}.limited_memory_history;
  std::vector<std::pair<std::string, int>> ipopt_integers;
  auto ipopt_hessian = tomp::nlp::IpoptOptions{}.hessian;
  fs::path directory = fs::path(TOMP_SOURCE_DIR) / "tests" / "data";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--smoke") == 0) {
      smoke = true;
    } else if (std::strcmp(argv[i], "--files") == 0) {
      files = true;
    } else if (std::strcmp(argv[i], "--repetitions") == 0 && i + 1 < argc) {
      repetitions = std::max(1, std::atoi(argv[++i]));
    } else if (std::strcmp(argv[i], "--threads") == 0 && i + 1 < argc) {
      threads = std::max(1, std::atoi(argv[++i]));
    } else if (std::strcmp(argv[i], "--ipopt-history") == 0 && i + 1 < argc) {
      ipopt_history = std::max(1, std::atoi(argv[++i]));
    } else if (std::strcmp(argv[i], "--ipopt-hessian") == 0 && i + 1 < argc) {
      ipopt_hessian = tomp::nlp::parse_ipopt_hessian(argv[++i]);
    } else if (std::strcmp(argv[i], "--ipopt-integer") == 0 && i + 1 < argc) {
      // NAME=VALUE, an integer option of IPOPT (e.g. mumps_mem_percent=100)
      const std::string text = argv[++i];
      const auto equals = text.find('=');
      if (equals == std::string::npos) continue;
      ipopt_integers.emplace_back(text.substr(0, equals), std::atoi(text.c_str() + equals + 1));
    } else if (std::strcmp(argv[i], "--only") == 0 && i + 1 < argc) {
      only = argv[++i];  // one configuration, e.g. multiple/ipopt
    } else if (std::strcmp(argv[i], "--problem") == 0 && i + 1 < argc) {
      problem_name = argv[++i];  // one entry by name, e.g. brachistochrone-constrained-21
    } else if (std::strcmp(argv[i], "--segments") == 0 && i + 1 < argc) {
      sweep = {std::max(1, std::atoi(argv[++i]))};  // only the sweep, at these segments
      sweep_only = true;
    } else if (std::strcmp(argv[i], "--budget") == 0 && i + 1 < argc) {
      budget = std::atof(argv[++i]);
    } else {
      directory = argv[i];
    }
  }
  if (smoke) {
    repetitions = 1;
    sweep = {10};
  }
  std::vector<NlpSolver> solvers = {NlpSolver::kSlsqp};
  if (tomp::nlp::is_available(NlpSolver::kIpopt)) solvers.push_back(NlpSolver::kIpopt);

  std::vector<Entry> entries;
  entries.push_back({"brachistochrone-constrained-21",
                     tomp::examples::make_brachistochrone({.constrained = true, .knots = 21}),
                     tomp::examples::brachistochrone_options()});
  if (!smoke) {
    for (const bool constrained : {false, true}) {
      entries.push_back({constrained ? "manutec-r3-constrained-21" : "manutec-r3-21",
                         tomp::examples::make_manutec_r3({.constrained = constrained, .knots = 21}),
                         tomp::examples::manutec_r3_options()});
    }
    entries.push_back({"quadrotor-100", make_quadrotor(100), quadrotor_options()});
  }
  std::vector<fs::path> paths;
  if (files && !smoke && fs::is_directory(directory)) {
    for (const auto& item : fs::directory_iterator(directory)) {
      if (item.is_regular_file() && item.path().extension() == ".toml") paths.push_back(item);
    }
  }
  std::sort(paths.begin(), paths.end(), [](const fs::path& a, const fs::path& b) {
    return std::atoi(a.filename().c_str() + 1) < std::atoi(b.filename().c_str() + 1);
  });
  for (const auto& path : paths) {
    auto file = tomp::loader::load_problem_file(path);
    if (!file.is_ocp()) continue;
    auto& ocp = std::get<tomp::loader::OcpFile>(file.content);
    entries.push_back({path.stem().string(), std::move(ocp.problem), ocp.options});
  }
  for (auto& entry : entries) {
    entry.options.threads = threads;
    entry.options.ipopt.limited_memory_history = ipopt_history;
    entry.options.ipopt.integer_options = ipopt_integers;
    entry.options.ipopt.hessian = ipopt_hessian;
  }

  fmt::print(
      "repetitions {}, threads {}, budget {} s, IPOPT Hessian {}, limited-memory history {}\n",
      repetitions,
      threads,
      budget,
      tomp::nlp::to_string(ipopt_hessian),
      ipopt_history);
  print_header();
  if (sweep_only) entries.clear();
  for (const auto& entry : entries) {
    if (!problem_name.empty() && entry.name != problem_name) continue;
    std::map<std::string, double> seconds;
    for (const auto method : kMethods) {
      for (const auto solver : solvers) {
        if (!only.empty() && label(method, solver) != only) continue;
        const Measured m = measure(entry, method, solver, 0, repetitions, budget);
        print(entry.name, label(method, solver), m);
        seconds[label(method, solver)] = m.median_seconds;
      }
    }
    if (!only.empty()) continue;
    const double base = seconds[label(TranscriptionMethod::kSingle, NlpSolver::kSlsqp)];
    std::string ratios;
    for (const auto& [config, s] : seconds) ratios += fmt::format(" {} {:.2f}", config, s / base);
    fmt::print("{:<34} time / single-slsqp:{}\n", entry.name, ratios);
  }

  if (!problem_name.empty()) return 0;
  // Time against segments: the quadrotor with N control intervals (N segments).
  fmt::print("\nquadrotor: time against segments\n");
  print_header();
  std::map<std::string, bool> too_slow;
  for (const int segments : sweep) {
    Entry entry{
        fmt::format("quadrotor N={}", segments), make_quadrotor(segments), quadrotor_options()};
    entry.options.threads = threads;
    entry.options.ipopt.limited_memory_history = ipopt_history;
    entry.options.ipopt.integer_options = ipopt_integers;
    entry.options.ipopt.hessian = ipopt_hessian;
    for (const auto method : kMethods) {
      for (const auto solver : solvers) {
        const std::string config = label(method, solver);
        if (!only.empty() && config != only) continue;
        if (too_slow[config]) {
          fmt::print(
              "{:<34} {:>15} skipped (over {} s on a smaller grid)\n", entry.name, config, budget);
          continue;
        }
        const Measured m = measure(entry, method, solver, 0, repetitions, budget);
        print(entry.name, config, m);
        too_slow[config] = m.median_seconds > budget;
      }
    }
  }
  return 0;
}
