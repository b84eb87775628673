// SPDX-License-Identifier: Apache-2.0
// The NLP evaluation by simulation (see evaluator.hpp).
#include "evaluator.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <system_error>
#include <thread>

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
  if (method_ == GradientMethod::kExact) {
    dual_ =
        std::make_unique<Simulator<GradientDual>>(transcription, options, options.ode_tolerance);
  }
  // More threads than variables would idle: each thread differentiates whole variables.
  const int threads = std::clamp(options.threads, 1, std::max(1, transcription.num_variables()));
  for (int i = 0; i < threads; ++i) {
    perturbed_.push_back(
        std::make_unique<Simulator<double>>(transcription, options, options.ode_tolerance));
  }
}

Evaluator::~Evaluator() = default;

long Evaluator::rhs_evaluations() const {
  long total = nominal_.rhs_evaluations();
  if (dual_) {
    total += dual_->rhs_evaluations();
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
      return exact_gradients(g, jacobian);
    case GradientMethod::kCentral:
      return difference_gradients(true, false, g, jacobian);
    default:
      return difference_gradients(false, false, g, jacobian);
  }
}

bool Evaluator::central_gradients(const Eigen::VectorXd& x,
                                  Eigen::VectorXd& g,
                                  Eigen::MatrixXd& jacobian) {
  return ensure_nominal(x) && difference_gradients(true, true, g, jacobian);
}

bool Evaluator::exact_gradients(Eigen::VectorXd& g, Eigen::MatrixXd& jacobian) {
  const auto& tr = *transcription_;
  const int n = tr.num_variables();
  const int m = tr.num_equalities() + tr.num_inequalities();
  g.resize(n);
  jacobian.resize(m, n);
  const Eigen::VectorXd physical = tr.to_physical(nominal_x_);
  // Directions are grouped by the breakpoint where their influence starts, so that a
  // chunk of late knot values starts its integration late (see Simulator::run_from).
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) order[static_cast<std::size_t>(j)] = j;
  std::stable_sort(order.begin(), order.end(), [&](int l, int r) {
    return tr.first_influence(l) < tr.first_influence(r);
  });
  Vector<GradientDual> x(n);
  Vector<GradientDual> c;
  for (int first = 0; first < n; first += kGradientDirections) {
    const int count = std::min(kGradientDirections, n - first);
    for (int j = 0; j < n; ++j) {
      x[j] = GradientDual(physical[j]);
    }
    for (int d = 0; d < count; ++d) {
      // Seed d/dx_scaled: x_physical = scale * x_scaled.
      const int j = order[static_cast<std::size_t>(first + d)];
      x[j].derivatives()[static_cast<std::size_t>(d)] = tr.scale()[j];
    }
    const int first_breakpoint = tr.first_influence(order[static_cast<std::size_t>(first)]);
    const auto status = dual_->run_from(x, steps_, first_breakpoint, nominal_);
    if (!status.ok) {
      message_ = "exact gradients: " + status.message;
      return false;
    }
    dual_->constraints(c);
    for (int d = 0; d < count; ++d) {
      const int j = order[static_cast<std::size_t>(first + d)];
      g[j] = dual_->objective().derivative(d);
      for (int i = 0; i < m; ++i) {
        jacobian(i, j) = c[i].derivative(d);
      }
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
  // An exception of a model function (a bounds-checked access, or the user's own) must not
  // escape a std::thread (std::terminate): each share catches it with the variable it was
  // differentiating; the others stop early, and after the join the caller rethrows the one
  // of the lowest variable.
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
  std::vector<int> error_variable(static_cast<std::size_t>(threads), n);
  std::atomic<bool> stop{false};
  auto work = [&](int thread) {
    Simulator<double>& simulator = *perturbed_[static_cast<std::size_t>(thread)];
    Eigen::VectorXd c_plus, c_minus;
    for (int j = thread; j < n && !stop.load(std::memory_order_relaxed); j += threads) {
      try {
        const double h = std::max(delta, std::abs(nominal_x_[j]) * delta);
        const bool up_ok = nominal_x_[j] + h <= tr.upper()[j];
        const bool down_ok = nominal_x_[j] - h >= tr.lower()[j];
        auto evaluate = [&](double step, double& f, Eigen::VectorXd& c) {
          Eigen::VectorXd x = nominal_x_;
          x[j] += step;
          const auto status =
              complete_runs
                  ? simulator.run(tr.to_physical(x), &steps_)
                  : simulator.run_from(tr.to_physical(x), steps_, tr.first_influence(j), nominal_);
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
          if (!evaluate(h, f_plus, c_plus) || !evaluate(-h, f_minus, c_minus)) return;
          g[j] = (f_plus - f_minus) / (2.0 * h);
          jacobian.col(j) = (c_plus - c_minus) / (2.0 * h);
        } else {
          // One-sided, away from a bound the perturbation would cross.
          const double step = up_ok ? h : -h;
          if (!evaluate(step, f_plus, c_plus)) return;
          g[j] = (f_plus - f_) / step;
          jacobian.col(j) = (c_plus - c_) / step;
        }
      } catch (...) {
        errors[static_cast<std::size_t>(thread)] = std::current_exception();
        error_variable[static_cast<std::size_t>(thread)] = j;
        stop = true;
        return;
      }
    }
  };
  // Share 0 runs on the caller's thread. When the system refuses a thread, the shares
  // without one run there too: the results are the same, only later.
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads - 1));  // only the thread constructor may throw
  int started = 1;
  try {
    for (; started < threads; ++started) {
      pool.emplace_back(work, started);
    }
  } catch (const std::system_error&) {
  }
  work(0);
  for (int thread = started; thread < threads; ++thread) {
    work(thread);
  }
  for (auto& t : pool) {
    t.join();
  }
  const auto first_error = std::min_element(error_variable.begin(), error_variable.end());
  if (*first_error < n) {
    std::rethrow_exception(errors[static_cast<std::size_t>(first_error - error_variable.begin())]);
  }
  for (const auto& failure : failures) {
    if (!failure.empty()) {
      message_ = "finite differences: " + failure;
      return false;
    }
  }
  return true;
}

}  // namespace tomp::ocp::detail
