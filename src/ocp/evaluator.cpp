// SPDX-License-Identifier: Apache-2.0
// The NLP evaluation by simulation (see evaluator.hpp).
#include "evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "parallel.hpp"
#include "tomp/assert.hpp"

namespace tomp::ocp::detail {

namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

}  // namespace

Evaluator::Evaluator(const Transcription& transcription,
                     const SolveOptions& options,
                     GradientMethod method)
    : transcription_(&transcription),
      options_(options),
      method_(method),
      nominal_(transcription, options, options.ode_tolerance) {
  // More threads than variables (or chunks of directions) would idle: each thread
  // differentiates whole variables (chunks).
  const int n = std::max(1, transcription.num_variables());
  const int threads = std::clamp(options.threads, 1, n);
  if (method_ == GradientMethod::kExact) {
    const int chunks = (n + kGradientDirections - 1) / kGradientDirections;
    for (int i = 0; i < std::min(threads, chunks); ++i) {
      duals_.push_back(
          std::make_unique<Simulator<GradientDual>>(transcription, options, options.ode_tolerance));
    }
  }
  for (int i = 0; i < threads; ++i) {
    perturbed_.push_back(
        std::make_unique<Simulator<double>>(transcription, options, options.ode_tolerance));
  }
}

Evaluator::~Evaluator() = default;

long Evaluator::rhs_evaluations() const {
  long total = nominal_.rhs_evaluations();
  for (const auto& simulator : duals_) {
    total += simulator->rhs_evaluations();
  }
  for (const auto& simulator : perturbed_) {
    total += simulator->rhs_evaluations();
  }
  return total;
}

bool Evaluator::functions(const Eigen::VectorXd& x, double& f, Eigen::VectorXd& c) {
  ++num_functions_;
  if (!run_nominal(x)) {
    return false;
  }
  f = f_;
  c = c_;
  return true;
}

bool Evaluator::run_nominal(const Eigen::VectorXd& x) {
  nominal_valid_ = false;
  const auto status = nominal_.run(transcription_->to_physical(x));
  if (!status.ok) {
    message_ = status.message;
    return false;
  }
  nominal_x_ = x;
  nominal_valid_ = true;
  steps_ = nominal_.recorded_steps();
  f_ = nominal_.objective();
  nominal_.constraints(c_);
  return true;
}

bool Evaluator::ensure_nominal(const Eigen::VectorXd& x) {
  // A re-run for the gradients is not a function evaluation of SLSQP.
  return (nominal_valid_ && nominal_x_ == x) || run_nominal(x);
}

bool Evaluator::gradients(const Eigen::VectorXd& x, Eigen::VectorXd& g, Eigen::MatrixXd& jacobian) {
  ++num_gradients_;
  if (!ensure_nominal(x)) {
    return false;
  }
  switch (method_) {
    case GradientMethod::kExact:
      return exact_gradients(g, &jacobian, nullptr, nullptr);
    case GradientMethod::kCentral:
      return difference_gradients(true, false, g, jacobian);
    default:
      return difference_gradients(false, false, g, jacobian);
  }
}

bool Evaluator::sparse_gradients(const Eigen::VectorXd& x,
                                 const JacobianColumns& pattern,
                                 Eigen::VectorXd& g,
                                 Eigen::VectorXd& values) {
  if (method_ != GradientMethod::kExact) {
    if (!gradients(x, g, dense_work_)) return false;
    values.resize(static_cast<Eigen::Index>(pattern.rows.size()));
    for (int j = 0; j + 1 < static_cast<int>(pattern.starts.size()); ++j) {
      for (int k = pattern.starts[static_cast<std::size_t>(j)];
           k < pattern.starts[static_cast<std::size_t>(j) + 1];
           ++k) {
        values[k] = dense_work_(pattern.rows[static_cast<std::size_t>(k)], j);
      }
    }
    return true;
  }
  ++num_gradients_;
  values.resize(static_cast<Eigen::Index>(pattern.rows.size()));
  sparse_pattern_ = nullptr;
  if (!ensure_nominal(x) || !exact_gradients(g, nullptr, &pattern, &values)) return false;
  sparse_x_ = x;
  sparse_g_ = g;
  sparse_values_ = values;
  sparse_pattern_ = &pattern;
  return true;
}

bool Evaluator::lagrangian_gradient(double sigma,
                                    const Eigen::VectorXd& weights,
                                    const JacobianColumns& jacobian,
                                    Eigen::VectorXd& gradient,
                                    std::span<const int> directions) {
  const bool cached = sparse_pattern_ == &jacobian && sparse_x_ == nominal_x_;
  if (!cached) {
    work_values_.resize(static_cast<Eigen::Index>(jacobian.rows.size()));
    if (!exact_gradients(work_g_, nullptr, &jacobian, &work_values_, directions)) return false;
  }
  const Eigen::VectorXd& g = cached ? sparse_g_ : work_g_;
  const Eigen::VectorXd& values = cached ? sparse_values_ : work_values_;
  gradient = sigma * g;
  for (int j = 0; j + 1 < static_cast<int>(jacobian.starts.size()); ++j) {
    for (int k = jacobian.starts[static_cast<std::size_t>(j)];
         k < jacobian.starts[static_cast<std::size_t>(j) + 1];
         ++k) {
      gradient[j] += values[k] * weights[jacobian.rows[static_cast<std::size_t>(k)]];
    }
  }
  return true;
}

bool Evaluator::lagrangian_hessian(const Eigen::VectorXd& x,
                                   double sigma,
                                   const Eigen::VectorXd& weights,
                                   const JacobianColumns& jacobian,
                                   const HessianColoring& coloring,
                                   Eigen::VectorXd& values) {
  TOMP_ASSERT(method_ == GradientMethod::kExact);
  const auto& tr = *transcription_;
  if (!ensure_nominal(x) || !lagrangian_gradient(sigma, weights, jacobian, base_gradient_)) {
    return false;
  }
  const std::vector<double> steps = steps_;  // x's steps, replayed by every perturbed run
  const int n = tr.num_variables();
  // Forward steps of about sqrt(eps) relative (the differences' error is O(step) times the
  // third derivatives, their rounding O(eps / step)), away from an upper bound.
  Eigen::VectorXd step = Eigen::VectorXd::Zero(n);
  for (int j = 0; j < n; ++j) {
    const double h = std::sqrt(kEpsilon) * std::max(1.0, std::abs(x[j]));
    step[j] = x[j] + h <= tr.upper()[j] ? h : -h;
  }
  // The entries each group's difference gives, and the gradient components they read (the
  // lower triangle's: about half of a column's, so about half of the dual directions).
  std::vector<std::vector<int>> entries(coloring.groups.size());
  std::vector<std::vector<int>> components(coloring.groups.size());
  for (std::size_t k = 0; k < coloring.entry_group.size(); ++k) {
    const auto group = static_cast<std::size_t>(coloring.entry_group[k]);
    entries[group].push_back(static_cast<int>(k));
    components[group].push_back(coloring.entry_component[k]);
  }
  for (auto& list : components) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  values.resize(static_cast<Eigen::Index>(coloring.rows.size()));
  bool ok = true;
  for (std::size_t group = 0; group < coloring.groups.size() && ok; ++group) {
    Eigen::VectorXd perturbed = x;
    for (const int j : coloring.groups[group]) perturbed[j] += step[j];
    const auto status = nominal_.run(tr.to_physical(perturbed), &steps);
    if (!status.ok) {
      message_ = "Hessian: " + status.message;
      ok = false;
      break;
    }
    // The perturbed run is the nominal one of its gradient (Simulator::run_from).
    nominal_x_ = perturbed;
    ok = lagrangian_gradient(sigma, weights, jacobian, perturbed_gradient_, components[group]);
    for (const int k : entries[group]) {
      const auto e = static_cast<std::size_t>(k);
      values[k] = (perturbed_gradient_[coloring.entry_component[e]] -
                   base_gradient_[coloring.entry_component[e]]) /
                  step[coloring.entry_step[e]];
    }
  }
  // The nominal simulator no longer holds x's run: the next evaluation repeats it.
  nominal_valid_ = false;
  sparse_pattern_ = nullptr;
  return ok;
}

bool Evaluator::central_gradients(const Eigen::VectorXd& x,
                                  Eigen::VectorXd& g,
                                  Eigen::MatrixXd& jacobian) {
  return ensure_nominal(x) && difference_gradients(true, true, g, jacobian);
}

RunPlan Evaluator::plan_for(std::span<const int> variables) const {
  const auto& tr = *transcription_;
  RunPlan plan;
  if (tr.num_nodes() == 1) {
    plan.first_breakpoint = std::numeric_limits<int>::max();
    for (const int j : variables) {
      plan.first_breakpoint = std::min(plan.first_breakpoint, tr.first_influence(j));
    }
    return plan;
  }
  plan.segments.assign(static_cast<std::size_t>(tr.num_nodes()), 0);
  for (const int j : variables) {
    const auto& range = tr.influence(j);
    for (int q = range.first; q <= range.last; ++q) {
      plan.segments[static_cast<std::size_t>(q)] = 1;
    }
  }
  return plan;
}

bool Evaluator::exact_gradients(Eigen::VectorXd& g,
                                Eigen::MatrixXd* jacobian,
                                const JacobianColumns* pattern,
                                Eigen::VectorXd* values,
                                std::span<const int> subset) {
  const auto& tr = *transcription_;
  const int n = tr.num_variables();
  const int m = tr.num_equalities() + tr.num_inequalities();
  g.resize(n);
  if (jacobian != nullptr) jacobian->resize(m, n);
  const Eigen::VectorXd physical = tr.to_physical(nominal_x_);
  // Directions are grouped by the breakpoint where their influence starts, so that a
  // chunk of late knot values (or of late node states) integrates a late part only (see
  // Simulator::run_from).
  TOMP_ASSERT(subset.empty() || pattern != nullptr);
  std::vector<int> order(subset.begin(), subset.end());
  if (subset.empty()) {
    order.resize(static_cast<std::size_t>(n));
    for (int j = 0; j < n; ++j) order[static_cast<std::size_t>(j)] = j;
  }
  std::stable_sort(order.begin(), order.end(), [&](int l, int r) {
    return tr.first_influence(l) < tr.first_influence(r);
  });
  const int num_directions = static_cast<int>(order.size());
  const int chunks = (num_directions + kGradientDirections - 1) / kGradientDirections;
  const int threads = static_cast<int>(duals_.size());
  std::vector<std::string> failures(static_cast<std::size_t>(threads));
  std::vector<Vector<GradientDual>> xs(static_cast<std::size_t>(threads));
  std::vector<Vector<GradientDual>> cs(static_cast<std::size_t>(threads));
  // One row of c from the dual run's raw values: the expression of Simulator::constraints,
  // for the sparse path, which needs only the rows of its columns' entries.
  const int num_equalities = tr.num_equalities();
  auto row_value = [&](const Simulator<GradientDual>& dual, int r) {
    const ConstraintRow& row =
        r < num_equalities ? tr.equality_rows()[static_cast<std::size_t>(r)]
                           : tr.inequality_rows()[static_cast<std::size_t>(r - num_equalities)];
    return (dual.raw()[row.raw] - row.bound) * (row.sign / row.scale);
  };
  for_each_item(threads, chunks, [&](int thread, int chunk) {
    Simulator<GradientDual>& dual = *duals_[static_cast<std::size_t>(thread)];
    auto& x = xs[static_cast<std::size_t>(thread)];
    auto& c = cs[static_cast<std::size_t>(thread)];
    const int first = chunk * kGradientDirections;
    const int count = std::min(kGradientDirections, num_directions - first);
    // The point without seeds, once per thread: each chunk clears its own seeds after its
    // run (a full reset per chunk would cost O(n) per chunk, O(n^2) per gradient).
    if (x.size() != n) {
      x.resize(n);
      for (int j = 0; j < n; ++j) {
        x[j] = GradientDual(physical[j]);
      }
    }
    const std::span<const int> directions(order.data() + first, static_cast<std::size_t>(count));
    for (int d = 0; d < count; ++d) {
      // Seed d/dx_scaled: x_physical = scale * x_scaled.
      const int j = directions[static_cast<std::size_t>(d)];
      x[j].derivatives()[static_cast<std::size_t>(d)] = tr.scale()[j];
    }
    const auto status = dual.run_from(x, steps_, plan_for(directions), nominal_);
    for (const int j : directions) {
      x[j] = GradientDual(physical[j]);
    }
    if (!status.ok) {
      failures[static_cast<std::size_t>(thread)] = "exact gradients: " + status.message;
      return false;
    }
    if (pattern == nullptr) dual.constraints(c);
    for (int d = 0; d < count; ++d) {
      const int j = directions[static_cast<std::size_t>(d)];
      g[j] = dual.objective().derivative(d);
      if (pattern == nullptr) {
        for (int i = 0; i < m; ++i) {
          (*jacobian)(i, j) = c[i].derivative(d);
        }
        continue;
      }
      for (int k = pattern->starts[static_cast<std::size_t>(j)];
           k < pattern->starts[static_cast<std::size_t>(j) + 1];
           ++k) {
        (*values)[k] = row_value(dual, pattern->rows[static_cast<std::size_t>(k)]).derivative(d);
      }
    }
    return true;
  });
  for (const auto& failure : failures) {
    if (!failure.empty()) {
      message_ = failure;
      return false;
    }
  }
  return true;
}

bool Evaluator::difference_gradients(bool central,
                                     bool complete_runs,
                                     Eigen::VectorXd& g,
                                     Eigen::MatrixXd& jacobian) {
  const auto& tr = *transcription_;
  const int n = tr.num_variables();
  const int m = tr.num_equalities() + tr.num_inequalities();
  g.resize(n);
  jacobian.resize(m, n);
  // Kraft (1994), eq. (2.21): δ = max(√ε, acc/10); central differences use ε^(1/3).
  const double delta =
      central ? std::cbrt(kEpsilon) : std::max(std::sqrt(kEpsilon), options_.tolerance / 10.0);

  const int threads = static_cast<int>(perturbed_.size());
  std::vector<std::string> failures(static_cast<std::size_t>(threads));
  std::vector<Eigen::VectorXd> c_pluses(static_cast<std::size_t>(threads));
  std::vector<Eigen::VectorXd> c_minuses(static_cast<std::size_t>(threads));
  for_each_item(threads, n, [&](int thread, int j) {
    Simulator<double>& simulator = *perturbed_[static_cast<std::size_t>(thread)];
    auto& c_plus = c_pluses[static_cast<std::size_t>(thread)];
    auto& c_minus = c_minuses[static_cast<std::size_t>(thread)];
    const double h = std::max(delta, std::abs(nominal_x_[j]) * delta);
    const bool up_ok = nominal_x_[j] + h <= tr.upper()[j];
    const bool down_ok = nominal_x_[j] - h >= tr.lower()[j];
    const RunPlan plan = plan_for(std::span<const int>(&j, 1));
    auto evaluate = [&](double step, double& f, Eigen::VectorXd& c) {
      Eigen::VectorXd x = nominal_x_;
      x[j] += step;
      const auto status = complete_runs
                              ? simulator.run(tr.to_physical(x), &steps_)
                              : simulator.run_from(tr.to_physical(x), steps_, plan, nominal_);
      if (!status.ok) {
        failures[static_cast<std::size_t>(thread)] = status.message;
        return false;
      }
      f = simulator.objective();
      simulator.constraints(c);
      return true;
    };
    double f_plus = 0.0, f_minus = 0.0;
    if (central && up_ok && down_ok) {
      if (!evaluate(h, f_plus, c_plus) || !evaluate(-h, f_minus, c_minus)) return false;
      g[j] = (f_plus - f_minus) / (2.0 * h);
      jacobian.col(j) = (c_plus - c_minus) / (2.0 * h);
    } else {
      // One-sided, away from a bound the perturbation would cross.
      const double step = up_ok ? h : -h;
      if (!evaluate(step, f_plus, c_plus)) return false;
      g[j] = (f_plus - f_) / step;
      jacobian.col(j) = (c_plus - c_) / step;
    }
    return true;
  });
  for (const auto& failure : failures) {
    if (!failure.empty()) {
      message_ = "finite differences: " + failure;
      return false;
    }
  }
  return true;
}

}  // namespace tomp::ocp::detail
