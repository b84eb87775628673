// SPDX-License-Identifier: Apache-2.0
// The cost of problem files: the right-hand sides of the brachistochrone
// (examples/brachistochrone.toml) and of the Manutec r3 robot (examples/manutec-r3.toml,
// written with [definitions]), compiled to expression tapes, against the same models in C++
// (examples/brachistochrone.hpp, examples/manutec_r3.hpp), both called through the registered
// ocp::ModelFunction the solver uses, on double and on the gradient dual number (16 directions);
// then the whole constrained brachistochrone solve from the file against the one from C++. Medians
// and minima of alternating repetitions (on a loaded machine the minima are the stable figure).
// Goals: tape within 3x of C++ on double and 2x on duals; the file-based solve within 1.5x.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <tomp/loader/problem_file.hpp>
#include <vector>

#include "examples/brachistochrone.hpp"
#include "examples/manutec_r3.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using tomp::ocp::GradientDual;
using tomp::ocp::ModelVector;

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

// On a shared machine other work only adds time: the fastest repetition is the least
// disturbed, so the tables give the minimum beside the median.
double minimum(const std::vector<double>& values) {
  return *std::min_element(values.begin(), values.end());
}

tomp::loader::OcpFile load(const char* name) {
  const auto path = std::filesystem::path(TOMP_SOURCE_DIR) / "examples" / name;
  auto file = tomp::loader::load_problem_file(path);
  return std::get<tomp::loader::OcpFile>(std::move(file.content));
}

// Nanoseconds per call of the dynamics on scalar T, over `calls` calls with varying inputs.
// Sizes from the problem: the brachistochrone (3 states, 1 control, 1 parameter) and the
// Manutec r3 (6 states, 3 controls, 1 parameter); Dual<16> directions cycle over the inputs.
template <class T>
double ns_per_call(const tomp::ocp::Problem& problem, int calls, double& sink) {
  const auto& f = problem.dynamics().get<T>();
  const auto nz = static_cast<Eigen::Index>(problem.states().size());
  const auto nu = static_cast<Eigen::Index>(problem.controls().size());
  const auto np = static_cast<Eigen::Index>(problem.parameters().size());
  ModelVector<T> z("z", nz), u("u", nu), p("p", np), dz("dz", nz);
  int direction = 0;
  auto value = [&](double x) {
    if constexpr (std::is_same_v<T, double>) {
      return x;
    } else {
      return T::variable(x, direction++ % 16);
    }
  };
  for (Eigen::Index i = 0; i < nz; ++i) z[i] = value(0.1 * static_cast<double>(i + 1));
  for (Eigen::Index i = 0; i < nu; ++i) u[i] = value(0.4 - 0.1 * static_cast<double>(i));
  for (Eigen::Index i = 0; i < np; ++i) p[i] = value(1.8);
  const auto start = Clock::now();
  for (int k = 0; k < calls; ++k) {
    u[0] += 1e-7;  // inputs change every call: nothing can be hoisted out of the loop
    f(T(0.5), z, u, p, dz);
    z[nz - 1] += 1e-9 * tomp::ad::value_of(dz[1]);
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  sink += tomp::ad::value_of(z[nz - 1]);
  return 1e9 * seconds / calls;
}

struct Ratio {
  double file = 0.0;
  double cpp = 0.0;
  double ratio = 0.0;      // median of the per-repetition ratios
  double min_ratio = 0.0;  // ratio of the fastest repetitions
};

template <class T>
Ratio compare_rhs(const tomp::ocp::Problem& file,
                  const tomp::ocp::Problem& cpp,
                  int calls,
                  int repetitions,
                  double& sink) {
  std::vector<double> a, b, r;
  for (int i = 0; i < repetitions; ++i) {
    a.push_back(ns_per_call<T>(file, calls, sink));
    b.push_back(ns_per_call<T>(cpp, calls, sink));
    r.push_back(a.back() / b.back());
  }
  return {median(a), median(b), median(r), minimum(a) / minimum(b)};
}

double timed_solve(const tomp::ocp::Problem& problem,
                   const tomp::ocp::SolveOptions& options,
                   tomp::ocp::Solution& solution) {
  const auto start = Clock::now();
  solution = tomp::ocp::solve(problem, options);
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// `model_tape --count file|cpp double|dual CALLS`: only CALLS calls of the Manutec r3
// right-hand side from one source on one scalar, for counting machine instructions per call
// (valgrind --tool=callgrind; the difference of two CALLS values divided by their
// difference is the cost of one call, without the loading and the setup).
int count_calls(const char* source, const char* scalar, int calls) {
  const bool from_file = std::strcmp(source, "file") == 0;
  const auto manutec = load("manutec-r3.toml");
  const auto cpp_manutec = tomp::examples::make_manutec_r3();
  const tomp::ocp::Problem& problem = from_file ? manutec.problem : cpp_manutec;
  double sink = 0.0;
  const double ns = std::strcmp(scalar, "dual") == 0
                        ? ns_per_call<GradientDual>(problem, calls, sink)
                        : ns_per_call<double>(problem, calls, sink);
  fmt::print("{} {} {} calls: {:.1f} ns/call (sink {:.3g})\n", source, scalar, calls, ns, sink);
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc == 5 && std::strcmp(argv[1], "--count") == 0) {
    return count_calls(argv[2], argv[3], std::atoi(argv[4]));
  }
  const bool smoke = argc > 1 && std::strcmp(argv[1], "--smoke") == 0;
  const int calls = smoke ? 20000 : 2000000;
  const int repetitions = smoke ? 3 : 11;
  double sink = 0.0;

  const auto unconstrained = load("brachistochrone.toml");
  const auto cpp_unconstrained = tomp::examples::make_brachistochrone({.constrained = false});
  fmt::print(
      "Brachistochrone right-hand side through the registered model function ({} calls, "
      "median of {} alternating repetitions)\n",
      calls,
      repetitions);
  fmt::print("{:>22} {:>12} {:>12} {:>8} {:>10} {:>6}\n",
             "scalar",
             "tape ns",
             "C++ ns",
             "ratio",
             "min ratio",
             "goal");
  const Ratio on_double =
      compare_rhs<double>(unconstrained.problem, cpp_unconstrained, calls, repetitions, sink);
  fmt::print("{:>22} {:>12.1f} {:>12.1f} {:>8.2f} {:>10.2f} {:>6}\n",
             "double",
             on_double.file,
             on_double.cpp,
             on_double.ratio,
             on_double.min_ratio,
             "3");
  const Ratio on_dual = compare_rhs<GradientDual>(
      unconstrained.problem, cpp_unconstrained, calls / 4, repetitions, sink);
  fmt::print("{:>22} {:>12.1f} {:>12.1f} {:>8.2f} {:>10.2f} {:>6}\n",
             "Dual<16>",
             on_dual.file,
             on_dual.cpp,
             on_dual.ratio,
             on_dual.min_ratio,
             "2");

  {
    // The Manutec r3 robot: examples/manutec-r3.toml ([definitions]) vs the C++ functor.
    const auto manutec = load("manutec-r3.toml");
    const auto cpp_manutec = tomp::examples::make_manutec_r3();
    const int manutec_calls = calls / 8;
    fmt::print("\nManutec r3 right-hand side ({} calls on double, {} on Dual<16>)\n",
               manutec_calls,
               manutec_calls / 4);
    const Ratio m_double =
        compare_rhs<double>(manutec.problem, cpp_manutec, manutec_calls, repetitions, sink);
    fmt::print("{:>22} {:>12.1f} {:>12.1f} {:>8.2f} {:>10.2f} {:>6}\n",
               "double",
               m_double.file,
               m_double.cpp,
               m_double.ratio,
               m_double.min_ratio,
               "3");
    const Ratio m_dual = compare_rhs<GradientDual>(
        manutec.problem, cpp_manutec, manutec_calls / 4, repetitions, sink);
    fmt::print("{:>22} {:>12.1f} {:>12.1f} {:>8.2f} {:>10.2f} {:>6}\n",
               "Dual<16>",
               m_dual.file,
               m_dual.cpp,
               m_dual.ratio,
               m_dual.min_ratio,
               "2");
  }

  const auto constrained = load("brachistochrone-constrained.toml");
  const auto cpp_constrained = tomp::examples::make_brachistochrone({.constrained = true});
  const auto cpp_options = tomp::examples::brachistochrone_options();
  std::vector<double> file_seconds, cpp_seconds, ratios;
  tomp::ocp::Solution from_file, from_cpp;
  const int solves = smoke ? 1 : 31;
  for (int i = 0; i < solves; ++i) {
    file_seconds.push_back(timed_solve(constrained.problem, constrained.options, from_file));
    cpp_seconds.push_back(timed_solve(cpp_constrained, cpp_options, from_cpp));
    ratios.push_back(file_seconds.back() / cpp_seconds.back());
  }
  fmt::print(
      "\nConstrained brachistochrone solve (exact gradients, ODE tol 1e-8, NLP tol 1e-6), "
      "median of {} alternating solves\n",
      solves);
  fmt::print("{:>10} {:>10} {:>12} {:>6} {:>10} {:>10} {:>10}\n",
             "source",
             "status",
             "tB",
             "iter",
             "rhs",
             "ms/solve",
             "min ms");
  for (const auto& [name, s, seconds] : {std::tuple{"file", &from_file, &file_seconds},
                                         std::tuple{"C++", &from_cpp, &cpp_seconds}}) {
    fmt::print("{:>10} {:>10} {:>12.8f} {:>6} {:>10} {:>10.3f} {:>10.3f}\n",
               name,
               tomp::ocp::to_string(s->status),
               s->objective,
               s->iterations,
               s->rhs_evaluations,
               1e3 * median(*seconds),
               1e3 * minimum(*seconds));
  }
  const double solve_ratio = median(ratios);
  fmt::print("file / C++ solve time: {:.2f} median of ratios, {:.2f} fastest solves (goal 1.5)\n",
             solve_ratio,
             minimum(file_seconds) / minimum(cpp_seconds));
  fmt::print("(sink {:.3g})\n", sink);
  const bool same = from_file.converged() && from_cpp.converged() &&
                    std::abs(from_file.objective - from_cpp.objective) < 1e-8;
  if (!same) {
    fmt::print("ERROR: the file and the C++ model do not give the same solution\n");
    return 1;
  }
  return 0;
}
