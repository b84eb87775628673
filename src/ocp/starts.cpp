// SPDX-License-Identifier: Apache-2.0
// Start points and multistart (see starts.hpp).
#include "starts.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <numeric>
#include <optional>
#include <ostream>
#include <random>
#include <tuple>

#include "parallel.hpp"
#include "state_guess.hpp"
#include "tomp/error.hpp"

namespace tomp::ocp::detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Fixed, so that a multistart is reproducible; std::mt19937_64's sequence is specified by
// the standard, and the two draws below use no implementation-defined distribution.
constexpr std::uint64_t kSeed = 20261219;

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

void shuffle(std::vector<int>& values, std::mt19937_64& rng) {
  for (std::size_t i = values.size(); i > 1; --i) {
    std::swap(values[i - 1], values[static_cast<std::size_t>(rng() % i)]);
  }
}

/// The range variable j's start values are spread over (see SolveOptions::starts).
std::pair<double, double> spread_range(double lower, double upper, double guess) {
  if (std::isfinite(lower) && std::isfinite(upper)) {
    return {lower, upper};
  }
  const double g = std::clamp(guess, lower, upper);
  const double width = std::max(1.0, std::abs(g));
  return {std::max(lower, g - width), std::min(upper, g + width)};
}

/// Orders end points: converged before feasible before the rest; then the better objective
/// (converged or feasible) or the smaller violation.
std::tuple<int, double> rank(const Solution& s, double sign, double feasibility_tolerance) {
  const double violation =
      std::isnan(s.max_constraint_violation) ? kInf : s.max_constraint_violation;
  const int tier = s.converged() ? 0 : violation <= feasibility_tolerance ? 1 : 2;
  const double objective = std::isfinite(s.objective) ? sign * s.objective : kInf;
  return {tier, tier < 2 ? objective : violation};
}

StartResult start_result(int start, const Solution& s) {
  return StartResult{.start = start,
                     .status = s.status,
                     .objective = s.objective,
                     .max_constraint_violation = s.max_constraint_violation,
                     .kkt = s.kkt,
                     .iterations = s.iterations,
                     .solve_seconds = s.solve_seconds};
}

}  // namespace

Eigen::VectorXd start_point(const Transcription& tr, const SolveOptions& options) {
  if (options.start.size() == 0) {
    return tr.guess();
  }
  if (!options.start.allFinite()) {
    throw InvalidArgument("start: contains NaN or Inf");
  }
  const Eigen::Index n = tr.num_variables(), shared = tr.num_shared_variables();
  const auto num_states = static_cast<Eigen::Index>(tr.problem().states().size());
  const Eigen::Index size = options.start.size();
  if (size == n) return tr.to_scaled(options.start);
  // The other transcription's layout: the shared variables lead both (transcription.hpp).
  if (size == shared && n > shared) {
    // Single shooting's vector for multiple shooting: the nodes from its simulation.
    Eigen::VectorXd x = tr.to_physical(tr.guess());
    x.head(shared) = options.start;
    const Eigen::MatrixXd nodes = simulated_node_states(tr, options, x);
    Eigen::VectorXd scaled = tr.to_scaled(x);
    for (int q = 1; q < tr.num_nodes(); ++q) {
      for (int i = 0; i < static_cast<int>(num_states); ++i) {
        // Inside the state bounds, as the guesses are (a simulation may leave them).
        const int j = tr.node_variable(q, i);
        scaled[j] = std::clamp(nodes(i, q) / tr.scale()[j], tr.lower()[j], tr.upper()[j]);
      }
    }
    return scaled;
  }
  if (n == shared && size > n && num_states > 0 && (size - n) % num_states == 0) {
    // Multiple shooting's vector for single shooting: its node states are not needed.
    return tr.to_scaled(options.start.head(n));
  }
  throw InvalidArgument(fmt::format(
      "start: {} values, but the problem has {} NLP variables ({} controls, parameters and free "
      "initial states; multiple shooting adds {} per node): a start vector of another problem "
      "or grid?",
      size,
      n,
      shared,
      num_states));
}

std::vector<Eigen::VectorXd> spread_start_points(const Transcription& tr,
                                                 const Eigen::VectorXd& first,
                                                 int count) {
  std::vector<Eigen::VectorXd> points(static_cast<std::size_t>(std::max(count, 1)), first);
  const int spread = count - 1;
  if (spread <= 0) {
    return points;
  }
  // One draw per group: a control's knot values share theirs (a start is a constant control,
  // as the paper's Table I starts are; independent knots would start from noise), and so
  // do a state's multiple-shooting nodes; every other variable is a group of its own.
  const int n = tr.num_variables();
  std::vector<int> group(static_cast<std::size_t>(n), -1);
  int groups = 0;
  const auto& problem = tr.problem();
  for (int c = 0; c < static_cast<int>(problem.controls().size()); ++c, ++groups) {
    for (int k = 0; k < tr.control_count(c); ++k) {
      group[static_cast<std::size_t>(tr.control_offset(c) + k)] = groups;
    }
  }
  for (int i = 0; i < static_cast<int>(problem.states().size()); ++i, ++groups) {
    for (int q = 1; q < tr.num_nodes(); ++q) {
      group[static_cast<std::size_t>(tr.node_variable(q, i))] = groups;
    }
  }
  for (auto& g : group) {
    g = g < 0 ? groups++ : g;
  }
  // Latin hypercube over the groups: each group's N - 1 draws lie in distinct strata.
  std::mt19937_64 rng(kSeed);
  std::vector<double> draws(static_cast<std::size_t>(groups) * static_cast<std::size_t>(spread));
  std::vector<int> strata(static_cast<std::size_t>(spread));
  for (int g = 0; g < groups; ++g) {
    std::iota(strata.begin(), strata.end(), 0);
    shuffle(strata, rng);
    for (int k = 0; k < spread; ++k) {
      draws[static_cast<std::size_t>(g * spread + k)] =
          (strata[static_cast<std::size_t>(k)] + uniform01(rng)) / spread;
    }
  }
  for (int j = 0; j < n; ++j) {
    const double lower = tr.lower()[j];
    const double upper = tr.upper()[j];
    if (!(upper > lower)) {
      continue;  // fixed
    }
    const auto [a, b] = spread_range(lower, upper, first[j]);
    for (int k = 0; k < spread; ++k) {
      const double u =
          draws[static_cast<std::size_t>(group[static_cast<std::size_t>(j)] * spread + k)];
      points[static_cast<std::size_t>(k + 1)][j] = a + u * (b - a);
    }
  }
  return points;
}

Solution solve_multistart(const Problem& problem,
                          const SolveOptions& options,
                          const SingleSolve& solve_one) {
  const auto start_time = std::chrono::steady_clock::now();
  const Transcription tr(problem, options);
  const int count = options.starts;
  const auto points = spread_start_points(tr, start_point(tr, options), count);
  const int parallel = std::clamp(options.threads, 1, count);

  std::vector<std::optional<Solution>> results(static_cast<std::size_t>(count));
  std::mutex mutex;  // serializes the user's callback and the log lines
  std::atomic<bool> stop{false};
  for_each_item(parallel, count, [&](int, int k) {
    if (stop.load()) {
      return false;
    }
    SolveOptions one = options;
    one.starts = 1;
    one.start = tr.to_physical(points[static_cast<std::size_t>(k)]);
    one.check_derivatives = options.check_derivatives && k == 0;  // the same model at every start
    if (parallel > 1) {
      one.threads = 1;
      one.log = nullptr;  // interleaved iteration logs would be unreadable: one line per start
    } else if (options.log != nullptr) {
      *options.log << fmt::format("start {} of {}\n", k + 1, count);
    }
    one.callback = [&](const IterationProgress& progress) {
      if (stop.load()) {
        return nlp::CallbackAction::kStop;
      }
      if (!options.callback) {
        return nlp::CallbackAction::kContinue;
      }
      auto tagged = progress;
      tagged.start = k + 1;
      const std::lock_guard lock(mutex);
      if (options.callback(tagged) == nlp::CallbackAction::kStop) {
        stop = true;
        return nlp::CallbackAction::kStop;
      }
      return nlp::CallbackAction::kContinue;
    };
    auto solution = solve_one(problem, one);
    if (options.log != nullptr) {
      const std::lock_guard lock(mutex);
      *options.log << fmt::format("start {} of {}: {}\n", k + 1, count, solution.brief_report());
    }
    results[static_cast<std::size_t>(k)] = std::move(solution);
    return true;
  });

  const double sign = problem.maximize() ? -1.0 : 1.0;
  std::vector<StartResult> ends;
  int best = -1;
  int converged = 0;
  for (int k = 0; k < count; ++k) {
    const auto& result = results[static_cast<std::size_t>(k)];
    if (!result) {
      continue;  // not started: a stop was requested
    }
    converged += result->converged() ? 1 : 0;
    ends.push_back(start_result(k + 1, *result));
    if (best < 0 ||
        rank(*result, sign, options.feasibility_tolerance) <
            rank(*results[static_cast<std::size_t>(best)], sign, options.feasibility_tolerance)) {
      best = k;
    }
  }
  // Some start ran: the one whose callback asked to stop ended and kept its result.
  Solution solution = std::move(*results[static_cast<std::size_t>(best)]);
  if (best != 0 && results.front()) {
    solution.derivative_check = results.front()->derivative_check;  // checked at start 1 only
  }
  solution.best_start = static_cast<int>(
      std::find_if(ends.begin(), ends.end(), [&](const auto& e) { return e.start == best + 1; }) -
      ends.begin());
  solution.starts = std::move(ends);
  solution.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  const auto ran = solution.starts.size();
  if (stop.load()) {
    solution.message =
        fmt::format("interrupted: {} of {} starts ran; best end point: start {} ({}): {}",
                    ran,
                    count,
                    best + 1,
                    to_string(solution.status),
                    solution.message);
    solution.status = SolveStatus::kInterrupted;
  } else {
    solution.message = fmt::format("best of {} starts ({} converged): start {}: {}",
                                   count,
                                   converged,
                                   best + 1,
                                   solution.message);
  }
  return solution;
}

}  // namespace tomp::ocp::detail
