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
  in_mayer_.assign(static_cast<std::size_t>(transcription.num_variables()), 0);
  for (const int j : transcription.mayer_variables()) {
    in_mayer_[static_cast<std::size_t>(j)] = 1;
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
                                    std::span<const int> directions,
                                    const Base* base) {
  const bool cached = base == nullptr && sparse_pattern_ == &jacobian && sparse_x_ == nominal_x_;
  if (!cached) {
    work_values_.resize(static_cast<Eigen::Index>(jacobian.rows.size()));
    if (!exact_gradients(work_g_, nullptr, &jacobian, &work_values_, directions, base))
      return false;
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
  // The perturbed points' runs replay x's steps; where the group's variables do not act the
  // trajectory is x's nominal run, which stays as it is (the next evaluation at x needs no
  // new simulation).
  Eigen::VectorXd perturbed = x;
  RunPlan moved;
  const Base base{&perturbed, &moved, perturbed_.front().get()};
  for (std::size_t group = 0; group < coloring.groups.size(); ++group) {
    const auto& members = coloring.groups[group];
    perturbed = x;
    for (const int j : members) perturbed[j] += step[j];
    moved = plan_for(members);
    if (!lagrangian_gradient(
            sigma, weights, jacobian, perturbed_gradient_, components[group], &base)) {
      return false;
    }
    for (const int k : entries[group]) {
      const auto e = static_cast<std::size_t>(k);
      values[k] = (perturbed_gradient_[coloring.entry_component[e]] -
                   base_gradient_[coloring.entry_component[e]]) /
                  step[coloring.entry_step[e]];
    }
  }
  return true;
}

bool Evaluator::central_gradients(const Eigen::VectorXd& x,
                                  Eigen::VectorXd& g,
                                  Eigen::MatrixXd& jacobian) {
  return ensure_nominal(x) && difference_gradients(true, true, g, jacobian);
}

bool Evaluator::covers(const RunPlan& a, const RunPlan& b) {
  if (a.first_breakpoint > b.first_breakpoint) return false;
  if (a.segments.empty()) return true;
  if (b.segments.empty()) return false;
  for (std::size_t q = 0; q < b.segments.size(); ++q) {
    if (b.segments[q] != 0 && a.segments[q] == 0) return false;
  }
  return true;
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

const Evaluator::Lanes& Evaluator::lanes_for(const std::vector<int>& order,
                                             const JacobianColumns& pattern) {
  for (const auto& cached : lane_cache_) {
    if (cached.pattern == &pattern && cached.order == order) return cached.lanes;
  }
  const auto& tr = *transcription_;
  std::vector<std::vector<int>> lane_variables;
  if (tr.num_nodes() == 1) {
    // Single shooting: every row may depend on every variable before it.
    for (const int j : order) lane_variables.push_back({j});
  } else {
    // Rows m + q: segment q's part of the Lagrange term.
    const int m = tr.num_equalities() + tr.num_inequalities();
    const bool lagrange = tr.lagrange_state() >= 0;
    std::vector<std::vector<int>> used_by(static_cast<std::size_t>(m + tr.num_nodes()));
    std::vector<char> has_mayer, exclusive;
    int without_mayer = 0;  // lanes none of whose variables the Mayer term sees
    std::vector<int> forbidden_by;
    std::vector<int> rows;
    for (const int j : order) {
      const bool mayer = in_mayer_[static_cast<std::size_t>(j)] != 0;
      rows.assign(pattern.rows.begin() + pattern.starts[static_cast<std::size_t>(j)],
                  pattern.rows.begin() + pattern.starts[static_cast<std::size_t>(j) + 1]);
      if (lagrange) {
        for (int q = tr.influence(j).first; q <= tr.influence(j).last; ++q) rows.push_back(m + q);
      }
      for (const int r : rows) {
        for (const int l : used_by[static_cast<std::size_t>(r)]) {
          forbidden_by[static_cast<std::size_t>(l)] = j;
        }
      }
      int lane = -1;
      // With a Lagrange term a variable of the Mayer term's has a lane of its own.
      if (!(mayer && (lagrange || without_mayer == 0))) {
        for (int l = 0; l < static_cast<int>(lane_variables.size()); ++l) {
          if (forbidden_by[static_cast<std::size_t>(l)] != j &&
              exclusive[static_cast<std::size_t>(l)] == 0 &&
              !(mayer && has_mayer[static_cast<std::size_t>(l)] != 0)) {
            lane = l;
            break;
          }
        }
      }
      if (lane < 0) {
        lane = static_cast<int>(lane_variables.size());
        lane_variables.emplace_back();
        has_mayer.push_back(0);
        exclusive.push_back(mayer && lagrange ? 1 : 0);
        forbidden_by.push_back(-1);
        ++without_mayer;
      }
      lane_variables[static_cast<std::size_t>(lane)].push_back(j);
      if (mayer && has_mayer[static_cast<std::size_t>(lane)] == 0) {
        has_mayer[static_cast<std::size_t>(lane)] = 1;
        --without_mayer;
      }
      for (const int r : rows) {
        auto& lanes = used_by[static_cast<std::size_t>(r)];
        if (lanes.empty() || lanes.back() != lane) lanes.push_back(lane);
      }
    }
  }
  Lanes lanes;
  lanes.starts.push_back(0);
  for (const auto& variables : lane_variables) {
    lanes.variables.insert(lanes.variables.end(), variables.begin(), variables.end());
    lanes.starts.push_back(static_cast<int>(lanes.variables.size()));
  }
  lane_cache_.push_back({&pattern, order, std::move(lanes)});
  return lane_cache_.back().lanes;
}

bool Evaluator::exact_gradients(Eigen::VectorXd& g,
                                Eigen::MatrixXd* jacobian,
                                const JacobianColumns* pattern,
                                Eigen::VectorXd* values,
                                std::span<const int> subset,
                                const Base* base) {
  const auto& tr = *transcription_;
  const int n = tr.num_variables();
  const int m = tr.num_equalities() + tr.num_inequalities();
  g.resize(n);
  if (jacobian != nullptr) jacobian->resize(m, n);
  const Eigen::VectorXd physical = tr.to_physical(base != nullptr ? *base->x : nominal_x_);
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
  // The dense path reads every row: one variable per direction. The sparse path may seed
  // several variables in one direction (lanes_for).
  Lanes single;
  if (pattern == nullptr) {
    single.variables = order;
    single.starts.resize(order.size() + 1);
    for (std::size_t l = 0; l <= order.size(); ++l) single.starts[l] = static_cast<int>(l);
  }
  const Lanes& lanes = pattern == nullptr ? single : lanes_for(order, *pattern);
  const int num_lanes = static_cast<int>(lanes.starts.size()) - 1;
  const int chunks = (num_lanes + kGradientDirections - 1) / kGradientDirections;
  // Chunk k: the variables lanes.variables[lane_start(k, 0) .. lane_start(k, count(k))).
  auto lane_start = [&](int chunk, int d) {
    return lanes.starts[static_cast<std::size_t>(chunk * kGradientDirections + d)];
  };
  auto chunk_count = [&](int chunk) {
    return std::min(kGradientDirections, num_lanes - chunk * kGradientDirections);
  };
  std::vector<RunPlan> plans(static_cast<std::size_t>(chunks));
  bool covered = true;  // every chunk integrates the parts a base point moves
  for (int chunk = 0; chunk < chunks; ++chunk) {
    const int begin = lane_start(chunk, 0), end = lane_start(chunk, chunk_count(chunk));
    plans[static_cast<std::size_t>(chunk)] = plan_for(std::span<const int>(
        lanes.variables.data() + begin, static_cast<std::size_t>(end - begin)));
    if (base != nullptr)
      covered = covered && covers(plans[static_cast<std::size_t>(chunk)], *base->moved);
  }
  const Simulator<double>* reference = &nominal_;
  if (base != nullptr && !covered) {
    const auto status = base->simulator->run_from(physical, steps_, *base->moved, nominal_);
    if (!status.ok) {
      message_ = "Hessian: " + status.message;
      return false;
    }
    reference = base->simulator;
  }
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
  // Variable j's objective derivative from direction d of a shared lane (lanes_for): with
  // a Lagrange term, the sum of its segments' integrals (in the order of Simulator::finish,
  // without the others' exact zeros: the same value); else the objective's derivative for
  // the lane's variable of the Mayer term, exactly zero for the others.
  const int lagrange = tr.lagrange_state();
  const bool maximize = tr.problem().maximize();
  auto shared_objective_derivative = [&](const Simulator<GradientDual>& dual, int j, int d) {
    if (lagrange < 0) {
      return in_mayer_[static_cast<std::size_t>(j)] != 0 ? dual.objective().derivative(d) : 0.0;
    }
    const SegmentRange& acts = tr.influence(j);
    double total = dual.segment_end(lagrange, acts.first).derivative(d);
    for (int q = acts.first + 1; q <= acts.last; ++q) {
      total += dual.segment_end(lagrange, q).derivative(d);
    }
    return maximize ? -total : total;
  };
  for_each_item(threads, chunks, [&](int thread, int chunk) {
    Simulator<GradientDual>& dual = *duals_[static_cast<std::size_t>(thread)];
    auto& x = xs[static_cast<std::size_t>(thread)];
    auto& c = cs[static_cast<std::size_t>(thread)];
    const int count = chunk_count(chunk);
    // The point without seeds, once per thread: each chunk clears its own seeds after its
    // run (a full reset per chunk would cost O(n) per chunk, O(n^2) per gradient).
    if (x.size() != n) {
      x.resize(n);
      for (int j = 0; j < n; ++j) {
        x[j] = GradientDual(physical[j]);
      }
    }
    // Lane d's variables: lanes.variables[lane_start(chunk, d) .. lane_start(chunk, d + 1)).
    const std::span<const int> variables(
        lanes.variables.data() + lane_start(chunk, 0),
        static_cast<std::size_t>(lane_start(chunk, count) - lane_start(chunk, 0)));
    for (int d = 0; d < count; ++d) {
      for (int v = lane_start(chunk, d); v < lane_start(chunk, d + 1); ++v) {
        // Seed d/dx_scaled: x_physical = scale * x_scaled.
        const int j = lanes.variables[static_cast<std::size_t>(v)];
        x[j].derivatives()[static_cast<std::size_t>(d)] = tr.scale()[j];
      }
    }
    const auto status =
        dual.run_from(x, steps_, plans[static_cast<std::size_t>(chunk)], *reference);
    for (const int j : variables) {
      x[j] = GradientDual(physical[j]);
    }
    if (!status.ok) {
      failures[static_cast<std::size_t>(thread)] = "exact gradients: " + status.message;
      return false;
    }
    if (pattern == nullptr) dual.constraints(c);
    for (int d = 0; d < count; ++d) {
      const bool shared = lane_start(chunk, d + 1) - lane_start(chunk, d) > 1;
      for (int v = lane_start(chunk, d); v < lane_start(chunk, d + 1); ++v) {
        const int j = lanes.variables[static_cast<std::size_t>(v)];
        g[j] = shared ? shared_objective_derivative(dual, j, d) : dual.objective().derivative(d);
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
