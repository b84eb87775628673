// SPDX-License-Identifier: Apache-2.0
// Builds the NLP layout of a Problem (see transcription.hpp).
#include "transcription.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "validation.hpp"

namespace tomp::ocp::detail {

std::vector<double> uniform_points(int count) {
  std::vector<double> points(static_cast<std::size_t>(count));
  for (int j = 0; j < count; ++j) {
    // j / (count - 1) is correctly rounded, so equal fractions of different grids coincide.
    points[static_cast<std::size_t>(j)] =
        count == 1 ? 0.0 : static_cast<double>(j) / static_cast<double>(count - 1);
  }
  return points;
}

namespace {

double variable_scale(double requested, double lower, double upper) {
  if (requested != kAutoScale) {
    return requested;
  }
  if (std::isfinite(lower) && std::isfinite(upper) && upper > lower) {
    return upper - lower;
  }
  return 1.0;
}

int sample_index(const std::vector<double>& samples, double s) {
  const auto it = std::lower_bound(samples.begin(), samples.end(), s);
  return static_cast<int>(it - samples.begin());
}

/// Throws InvalidArgument for extra communication points of an unknown constraint or
/// outside [0, 1].
void check_extra_points(const Problem& problem, const SolveOptions& options) {
  std::vector<std::string> errors;
  for (const auto& extra : options.extra_communication_points) {
    bool known = false;
    for (const auto& path : problem.path_constraints()) {
      known =
          known || (path.name == extra.constraint && path.options.method == PathMethod::kPointwise);
    }
    for (const auto& state : problem.states()) {
      known = known || (state.name + " bounds" == extra.constraint &&
                        (std::isfinite(state.options.lower) || std::isfinite(state.options.upper)));
    }
    if (!known) {
      errors.push_back(fmt::format(
          "extra_communication_points: '{}' is neither a pointwise path constraint nor the bounds "
          "of a bounded state",
          extra.constraint));
    }
    for (const double s : extra.points) {
      if (!(s >= 0.0 && s <= 1.0)) {
        errors.push_back(fmt::format(
            "extra_communication_points: point {} of '{}' is outside [0, 1]", s, extra.constraint));
      }
    }
  }
  throw_if_any("invalid solve options", errors);
}

}  // namespace

Transcription::Transcription(const Problem& problem, const SolveOptions& options)
    : problem_(&problem) {
  problem.validate();

  // NLP variables: control values, parameters, free initial states.
  const auto& controls = problem.controls();
  for (const auto& control : controls) {
    const auto& opt = control.options;
    const int count = control::num_values(control.grid, opt.order);
    control_offsets_.push_back(static_cast<int>(scale_list_.size()));
    control_counts_.push_back(count);
    const double scale = variable_scale(opt.scale, opt.lower, opt.upper);
    for (int k = 0; k < count; ++k) {
      const double guess =
          opt.guess_values.empty() ? opt.guess : opt.guess_values[static_cast<std::size_t>(k)];
      add_variable(fmt::format("{}[{}]", control.name, k),
                   fmt::format("control '{}': guess value {}", control.name, k),
                   opt.lower,
                   opt.upper,
                   guess,
                   scale);
    }
  }
  parameter_offset_ = static_cast<int>(scale_list_.size());
  for (const auto& parameter : problem.parameters()) {
    const auto& opt = parameter.options;
    add_variable(parameter.name,
                 fmt::format("parameter '{}': guess", parameter.name),
                 opt.lower,
                 opt.upper,
                 opt.guess,
                 variable_scale(opt.scale, opt.lower, opt.upper));
  }
  for (const auto& state : problem.states()) {
    const auto& opt = state.options;
    if (opt.initial) {
      initial_variable_.push_back(-1);
      continue;
    }
    initial_variable_.push_back(static_cast<int>(scale_list_.size()));
    add_variable(state.name + "(a)",
                 fmt::format("state '{}': initial guess", state.name),
                 opt.initial_lower,
                 opt.initial_upper,
                 opt.initial_guess,
                 1.0);
  }
  const auto n = static_cast<Eigen::Index>(scale_list_.size());
  scale_ = Eigen::Map<const Eigen::VectorXd>(scale_list_.data(), n);
  lower_ = Eigen::Map<const Eigen::VectorXd>(lower_list_.data(), n).cwiseQuotient(scale_);
  upper_ = Eigen::Map<const Eigen::VectorXd>(upper_list_.data(), n).cwiseQuotient(scale_);
  guess_ = Eigen::Map<const Eigen::VectorXd>(guess_list_.data(), n).cwiseQuotient(scale_);

  // Breakpoints: the union of all control knots; each segment lies in one interval of
  // every control.
  breakpoints_ = {0.0, 1.0};
  for (const auto& control : controls) {
    const auto knots = control.grid.knots();
    breakpoints_.insert(breakpoints_.end(), knots.begin(), knots.end());
  }
  std::sort(breakpoints_.begin(), breakpoints_.end());
  breakpoints_.erase(std::unique(breakpoints_.begin(), breakpoints_.end()), breakpoints_.end());
  first_influence_.assign(static_cast<std::size_t>(n), 0);
  for (std::size_t c = 0; c < controls.size(); ++c) {
    const auto order = controls[c].options.order;
    if (order == control::Interpolation::kCubic) {
      continue;  // a spline knot value moves the whole spline
    }
    for (int k = 0; k < control_counts_[c]; ++k) {
      const int knot = order == control::Interpolation::kConstant ? k : std::max(k - 1, 0);
      const double s = controls[c].grid.knot(knot);
      first_influence_[static_cast<std::size_t>(control_offsets_[c] + k)] = static_cast<int>(
          std::lower_bound(breakpoints_.begin(), breakpoints_.end(), s) - breakpoints_.begin());
    }
  }
  for (std::size_t k = 0; k + 1 < breakpoints_.size(); ++k) {
    const double middle = 0.5 * (breakpoints_[k] + breakpoints_[k + 1]);
    std::vector<int> intervals;
    for (const auto& control : controls) {
      intervals.push_back(control.grid.interval(middle));
    }
    segment_intervals_.push_back(std::move(intervals));
  }

  // Augmented states: Lagrange accumulator, integral path constraint accumulators.
  const auto& paths = problem.path_constraints();
  num_augmented_ = static_cast<int>(problem.states().size());
  if (problem.lagrange_cost()) {
    lagrange_state_ = num_augmented_++;
  }
  for (const auto& path : paths) {
    integral_state_.push_back(path.options.method == PathMethod::kIntegral ? num_augmented_++ : -1);
  }

  // Fixed sample times: the communication grids of the pointwise path constraints and of
  // the bounded states, each with its extra points.
  const auto& states = problem.states();
  auto extra_points = [&](const std::string& name) {
    std::vector<double> points;
    for (const auto& extra : options.extra_communication_points) {
      if (extra.constraint == name) {
        points.insert(points.end(), extra.points.begin(), extra.points.end());
      }
    }
    return points;
  };
  auto grid_of = [&](int points, const std::string& name) {
    auto grid = uniform_points(points > 0 ? points : options.communication_points);
    const auto extra = extra_points(name);
    grid.insert(grid.end(), extra.begin(), extra.end());
    std::sort(grid.begin(), grid.end());
    // An extra point within rounding of a grid point (e.g. computed back from a time) would
    // add a second, almost identical row: a degenerate constraint for the NLP.
    grid.erase(
        std::unique(grid.begin(), grid.end(), [](double l, double r) { return r - l <= 1e-12; }),
        grid.end());
    return grid;
  };
  check_extra_points(problem, options);
  std::vector<std::vector<double>> path_grids, state_grids;
  for (const auto& path : paths) {
    path_grids.push_back(path.options.method == PathMethod::kPointwise
                             ? grid_of(path.options.points, path.name)
                             : std::vector<double>{});
    samples_.insert(samples_.end(), path_grids.back().begin(), path_grids.back().end());
  }
  for (const auto& state : states) {
    const bool bounded = std::isfinite(state.options.lower) || std::isfinite(state.options.upper);
    state_grids.push_back(bounded ? grid_of(0, state.name + " bounds") : std::vector<double>{});
    samples_.insert(samples_.end(), state_grids.back().begin(), state_grids.back().end());
  }
  std::sort(samples_.begin(), samples_.end());
  samples_.erase(std::unique(samples_.begin(), samples_.end()), samples_.end());

  // Raw constraints and rows, in a fixed order.
  const auto& boundary = problem.boundary_constraints();
  for (std::size_t b = 0; b < boundary.size(); ++b) {
    raw_.push_back({RawKind::kBoundary, static_cast<int>(b), -1, boundary[b].name});
    add_rows(static_cast<int>(raw_.size()) - 1, boundary[b].bounds);
  }
  for (std::size_t i = 0; i < states.size(); ++i) {
    if (states[i].options.final) {
      raw_.push_back({RawKind::kFinalState, static_cast<int>(i), -1, states[i].name + "(b)"});
      add_rows(static_cast<int>(raw_.size()) - 1, {.equals = *states[i].options.final});
    }
  }
  for (std::size_t p = 0; p < paths.size(); ++p) {
    const auto& path = paths[p];
    const ConstraintBounds bounds{
        .lower = path.options.lower, .upper = path.options.upper, .scale = path.options.scale};
    if (path.options.method == PathMethod::kIntegral) {
      raw_.push_back({RawKind::kIntegral, static_cast<int>(p), -1, path.name + " (integral)"});
      add_rows(static_cast<int>(raw_.size()) - 1,
               {.upper = options.integral_tolerance, .scale = path.options.scale});
      continue;
    }
    for (const double s : path_grids[p]) {
      raw_.push_back({RawKind::kPathPoint,
                      static_cast<int>(p),
                      sample_index(samples_, s),
                      fmt::format("{} at s={:.4g}", path.name, s)});
      add_rows(static_cast<int>(raw_.size()) - 1, bounds);
    }
  }
  for (std::size_t i = 0; i < states.size(); ++i) {
    const auto& opt = states[i].options;
    if (!std::isfinite(opt.lower) && !std::isfinite(opt.upper)) {
      continue;
    }
    for (const double s : state_grids[i]) {
      raw_.push_back({RawKind::kStateBound,
                      static_cast<int>(i),
                      sample_index(samples_, s),
                      fmt::format("{} bound at s={:.4g}", states[i].name, s)});
      add_rows(static_cast<int>(raw_.size()) - 1, {.lower = opt.lower, .upper = opt.upper});
    }
  }
  // Row names follow the NLP order: equalities first.
  std::vector<int> equality_raw, inequality_raw;
  for (const auto& row : equality_rows_) equality_raw.push_back(row.raw);
  for (const auto& row : inequality_rows_) inequality_raw.push_back(row.raw);
  row_raw_ = equality_raw;
  row_raw_.insert(row_raw_.end(), inequality_raw.begin(), inequality_raw.end());
  // Before any workspace of the NLP's size exists (issue 12: 5000 knots silently took 3 GB).
  check_size(estimate_size(*this), options.max_memory_mb);
}

void Transcription::add_variable(std::string name,
                                 const std::string& guess_label,
                                 double lower,
                                 double upper,
                                 double guess,
                                 double scale) {
  names_.push_back(std::move(name));
  lower_list_.push_back(lower);
  upper_list_.push_back(upper);
  const double start = std::clamp(guess, lower, upper);
  if (start != guess) {
    // SLSQP starts inside the bounds; the user hears of the move (Solution::warnings).
    warnings_.push_back(
        fmt::format("{} = {} lies outside its bounds [{}, {}]; the solve starts "
                    "from {}",
                    guess_label,
                    guess,
                    lower,
                    upper,
                    start));
  }
  guess_list_.push_back(start);
  scale_list_.push_back(scale);
}

void Transcription::add_rows(int raw, const ConstraintBounds& bounds) {
  if (bounds.equals) {
    equality_rows_.push_back({raw, *bounds.equals, 1.0, bounds.scale});
    return;
  }
  if (std::isfinite(bounds.lower)) {
    inequality_rows_.push_back({raw, bounds.lower, 1.0, bounds.scale});
  }
  if (std::isfinite(bounds.upper)) {
    inequality_rows_.push_back({raw, bounds.upper, -1.0, bounds.scale});
  }
}

std::string Transcription::row_name(int r) const {
  return raw_[static_cast<std::size_t>(row_raw_[static_cast<std::size_t>(r)])].name;
}

}  // namespace tomp::ocp::detail
