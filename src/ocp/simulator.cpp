// SPDX-License-Identifier: Apache-2.0
// The simulator of the direct-shooting method (see simulator.hpp), instantiated for
// double and for the gradient dual number.
#include "simulator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "tomp/ad/scalar.hpp"
#include "tomp/assert.hpp"

namespace tomp::ocp::detail {

using ad::value_of;

namespace {

ode::IntegratorOptions integrator_options(const SolveOptions& options, double tolerance) {
  ode::IntegratorOptions result;
  result.rtol = tolerance;
  result.atol = tolerance;
  result.max_steps = options.max_ode_steps;
  if (options.integrator == ode::Method::kRk4) {
    result.fixed_step = options.rk4_step;
  }
  return result;
}

// The marked NaN that fills dz before every call of the dynamics: an entry that still holds
// exactly these bits afterwards was not written (or only read: NaN payloads propagate through
// arithmetic). The model's own NaN (how it signals failure) has other bits.
constexpr std::uint64_t kUnwrittenBits = 0x7ff8'0000'dead'0001;

// Runs a user model function. An InvalidArgument from it (a bounds-checked access of
// model_functions.hpp, or the user's own) is thrown again with the function's name in front;
// other exceptions pass unchanged. The name is formatted only on that error path.
template <class F>
auto call_model(const char* kind, const std::string* name, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(fmt::format("model function {}{}: {}",
                                      kind,
                                      name != nullptr ? " '" + *name + "'" : std::string(),
                                      e.what()));
  }
}

template <class T>
T time_of(const TimeDefinition& time, const ModelVector<T>& parameters, const char* kind) {
  if (!time.is_free()) {
    return T(time.value);
  }
  return call_model(kind, nullptr, [&] { return time.function.get<T>()(parameters); });
}

template <class T>
bool finite(const T& v) {
  return std::isfinite(value_of(v));
}

}  // namespace

template <class T>
Simulator<T>::Simulator(const Transcription& transcription,
                        const SolveOptions& options,
                        double ode_tolerance)
    : transcription_(&transcription),
      problem_(&transcription.problem()),
      integrator_(options.integrator,
                  integrator_options(options, ode_tolerance),
                  transcription.num_augmented_states()),
      num_states_(static_cast<int>(transcription.problem().states().size())),
      num_augmented_(transcription.num_augmented_states()) {
  const auto& problem = *problem_;
  parameters_.resize(static_cast<Eigen::Index>(problem.parameters().size()));
  for (std::size_t k = 0; k < problem.events().size(); ++k) {
    event_states_.emplace_back("event_states", num_states_);
  }
  y0_.resize(num_augmented_);
  z_work_.resize(num_states_);
  dz_work_.resize(num_states_);
  u_work_.resize(static_cast<Eigen::Index>(problem.controls().size()));
  raw_.resize(static_cast<Eigen::Index>(transcription.raw_constraints().size()));
  event_s_.resize(problem.events().size());
  event_times_.resize(problem.events().size());
  integrator_.set_recording(true);
}

template <class T>
void Simulator<T>::unpack(const Vector<T>& x) {
  const auto& tr = *transcription_;
  const auto& problem = *problem_;
  const auto& controls = problem.controls();
  for (std::size_t c = 0; c < controls.size(); ++c) {
    const int offset = tr.control_offset(static_cast<int>(c));
    const std::span<const T> values(
        x.data() + offset, static_cast<std::size_t>(tr.control_count(static_cast<int>(c))));
    if (controls_.size() < controls.size()) {
      controls_.emplace_back(controls[c].grid, controls[c].options.order, values);
    } else {
      controls_[c].set_values(values);  // reuses the coefficient storage
    }
  }
  parameters_ = x.segment(tr.parameter_offset(), parameters_.size());
  a_ = time_of(problem.initial_time(), parameters_, "initial time");
  h_ = time_of(problem.final_time(), parameters_, "final time") - a_;
  const auto& states = problem.states();
  y0_.setZero();
  for (int i = 0; i < num_states_; ++i) {
    const int variable = tr.initial_state_variable(i);
    y0_[i] = variable >= 0 ? x[variable] : T(*states[static_cast<std::size_t>(i)].options.initial);
  }
  node_states_.resize(num_states_, tr.num_nodes());
  node_states_.col(0) = y0_.head(num_states_);
  for (int q = 1; q < tr.num_nodes(); ++q) {
    for (int i = 0; i < num_states_; ++i) {
      node_states_(i, q) = x[tr.node_variable(q, i)];
    }
  }
  for (std::size_t k = 0; k < problem.events().size(); ++k) {
    event_times_[k] = time_of(problem.events()[k], parameters_, "event time");
    event_s_[k] = (event_times_[k] - a_) / h_;
  }
}

template <class T>
void Simulator<T>::rhs(int segment, double s, const Vector<T>& y, Vector<T>& dy) {
  const auto& tr = *transcription_;
  const auto& problem = *problem_;
  const auto& intervals = tr.segment_intervals(segment);
  t_work_ = a_ + h_ * s;
  for (std::size_t c = 0; c < controls_.size(); ++c) {
    u_work_[static_cast<Eigen::Index>(c)] = controls_[c].value_in_interval(intervals[c], s);
  }
  z_work_ = y.head(num_states_);
  // The marker in the values only: the check reads values, and a write replaces an entry.
  for (Eigen::Index i = 0; i < dz_work_.size(); ++i)
    ad::set_value_of(dz_work_.coeffRef(i), std::bit_cast<double>(kUnwrittenBits));
  call_model("dynamics", nullptr, [&] {
    problem.dynamics().template get<T>()(t_work_, z_work_, u_work_, parameters_, dz_work_);
  });
  // The check of dz rides on the copy into dy: one pass, the error reports out of line.
  if (dz_work_.size() != num_states_) [[unlikely]] {
    report_dynamics_output();
  }
  for (Eigen::Index i = 0; i < num_states_; ++i) {
    const T& value = dz_work_.coeff(i);
    if (std::bit_cast<std::uint64_t>(value_of(value)) == kUnwrittenBits) [[unlikely]] {
      report_dynamics_output();
    }
    dy.coeffRef(i) = h_ * value;
  }
  if (tr.lagrange_state() >= 0) {
    dy[tr.lagrange_state()] =
        h_ * call_model("Lagrange cost", nullptr, [&] {
          return problem.lagrange_cost().template get<T>()(t_work_, z_work_, u_work_, parameters_);
        });
  }
  const auto& paths = problem.path_constraints();
  for (std::size_t p = 0; p < paths.size(); ++p) {
    const int state = tr.integral_state(static_cast<int>(p));
    if (state < 0) {
      continue;
    }
    const T value = call_model("path constraint", &paths[p].name, [&] {
      return paths[p].function.template get<T>()(t_work_, z_work_, u_work_, parameters_);
    });
    T violation(0.0);
    const T below = paths[p].options.lower - value;
    const T above = value - paths[p].options.upper;
    if (value_of(below) > 0.0) violation += below * below;
    if (value_of(above) > 0.0) violation += above * above;
    dy[state] = h_ * violation;
  }
}

template <class T>
void Simulator<T>::report_dynamics_output() const {
  if (dz_work_.size() != num_states_) {
    throw InvalidArgument(fmt::format(
        "model function dynamics: dz was resized to size {}; it must keep its size {} (one "
        "entry per state)",
        dz_work_.size(),
        num_states_));
  }
  for (Eigen::Index i = 0; i < num_states_; ++i) {
    if (std::bit_cast<std::uint64_t>(value_of(dz_work_.coeff(i))) == kUnwrittenBits) {
      throw InvalidArgument(
          fmt::format("model function dynamics: dz[{}] (state '{}') was not written; set every "
                      "entry of dz on every call",
                      i,
                      problem_->states()[static_cast<std::size_t>(i)].name));
    }
  }
  throw InternalError("internal error: report_dynamics_output found nothing to report");
}

template <class T>
SimulationStatus Simulator<T>::check_events() const {
  // An event outside [a, b] would be sampled at the clamped time while its first-order term
  // uses the true one: inconsistent values and gradients. A free event time that leaves the
  // horizon is a failed simulation (the line search backtracks); a fixed one is caught by
  // Problem::validate. The slack allows τ = b computed through a different expression.
  constexpr double kSlack = 1e-12;
  for (std::size_t k = 0; k < event_s_.size(); ++k) {
    const double s = value_of(event_s_[k]);
    if (!(s >= -kSlack && s <= 1.0 + kSlack)) {
      return {false,
              fmt::format("event {} at t = {} lies outside [a, b] = [{}, {}]",
                          k,
                          value_of(event_times_[k]),
                          value_of(a_),
                          value_of(a_ + h_)),
              0.0};
    }
  }
  return {};
}

template <class T>
SimulationStatus Simulator<T>::run(const Vector<T>& x,
                                   const std::vector<double>* replay,
                                   const std::vector<double>& extra_samples) {
  unpack(x);
  if (!(value_of(h_) > 0.0)) {
    return {false, fmt::format("the time horizon b - a = {} is not positive", value_of(h_)), 0.0};
  }
  if (auto status = check_events(); !status.ok) {
    return status;
  }
  plan_samples(extra_samples);
  const auto status = integrate(replay, {}, nullptr, transcription_->num_nodes());
  return status.ok ? finish(extra_samples) : status;
}

template <class T>
SimulationStatus Simulator<T>::propagate(const Vector<T>& x) {
  unpack(x);
  breakpoints_reached_ = 0;
  if (!(value_of(h_) > 0.0)) {
    return {false, fmt::format("the time horizon b - a = {} is not positive", value_of(h_)), 0.0};
  }
  if (auto status = check_events(); !status.ok) {
    return status;
  }
  plan_samples({});
  return integrate(nullptr, {}, nullptr, 1);
}

template <class T>
SimulationStatus Simulator<T>::run_from(const Vector<T>& x,
                                        const std::vector<double>& replay,
                                        const RunPlan& plan,
                                        const Simulator<double>& nominal) {
  unpack(x);
  if (auto status = check_events(); !status.ok) {
    return status;
  }
  plan_samples({});
  // From the start of every segment nothing is taken from the nominal run (the seeded
  // variables may move the initial state or the event times). A later start, or segments
  // left out, mean control knot values and node states only, which leave the sample times
  // as they are.
  const int segments = transcription_->num_nodes();
  bool partial = plan.first_breakpoint > 0;
  for (int q = 0; q < segments; ++q) {
    partial = partial || !plan.integrates(q);
  }
  const Simulator<double>* taken = partial ? &nominal : nullptr;
  TOMP_ASSERT(taken == nullptr || nominal.unique_s_ == unique_s_);
  const auto status = integrate(&replay, plan, taken, segments);
  return status.ok ? finish({}) : status;
}

template <class T>
void Simulator<T>::plan_samples(const std::vector<double>& extra_samples) {
  // The sample requests of this run: fixed samples, events, extra samples.
  requests_.clear();
  const auto& samples = transcription_->samples();
  for (std::size_t j = 0; j < samples.size(); ++j) {
    requests_.push_back({samples[j], static_cast<int>(j)});
  }
  for (std::size_t k = 0; k < event_s_.size(); ++k) {
    requests_.push_back({std::clamp(value_of(event_s_[k]), 0.0, 1.0), -1 - static_cast<int>(k)});
  }
  for (std::size_t j = 0; j < extra_samples.size(); ++j) {
    requests_.push_back({extra_samples[j], kExtraBase + static_cast<int>(j)});
  }
  std::stable_sort(requests_.begin(), requests_.end(), [](const Request& l, const Request& r) {
    return l.s < r.s;
  });
  unique_s_.clear();
  request_unique_.clear();
  for (const auto& request : requests_) {
    if (unique_s_.empty() || unique_s_.back() != request.s) {
      unique_s_.push_back(request.s);
    }
    request_unique_.push_back(static_cast<int>(unique_s_.size()) - 1);
  }
  unique_states_.resize(num_augmented_, static_cast<Eigen::Index>(unique_s_.size()));
}

template <class T>
void Simulator<T>::take_nominal_segment(int q,
                                        const Simulator<double>& nominal,
                                        std::size_t& next_sample) {
  const auto& tr = *transcription_;
  const int first = tr.node_breakpoint(q);
  const int end = tr.node_end_breakpoint(q);
  for (int k = first; k <= end; ++k) {
    breakpoint_states_.col(k) = nominal.breakpoint_states_.col(k).template cast<T>();
  }
  const double end_s = tr.breakpoints()[static_cast<std::size_t>(end)];
  while (next_sample < unique_s_.size() && unique_s_[next_sample] <= end_s) {
    unique_states_.col(static_cast<Eigen::Index>(next_sample)) =
        nominal.unique_states_.col(static_cast<Eigen::Index>(next_sample)).template cast<T>();
    ++next_sample;
  }
  segment_ends_.col(q) = nominal.segment_ends_.col(q).template cast<T>();
}

template <class T>
SimulationStatus Simulator<T>::integrate(const std::vector<double>* replay,
                                         const RunPlan& plan,
                                         const Simulator<double>* nominal,
                                         int num_segments) {
  const auto& tr = *transcription_;
  const auto& breakpoints = tr.breakpoints();
  const int last_breakpoint = static_cast<int>(breakpoints.size()) - 1;
  breakpoint_states_.resize(num_augmented_, static_cast<Eigen::Index>(breakpoints.size()));
  segment_ends_.resize(num_augmented_, num_segments);
  recorded_.clear();
  breakpoints_reached_ = 0;
  std::size_t next_sample = 0;
  std::size_t replay_index = 0;
  SimulationStatus status;
  for (int q = 0; q < num_segments && status.ok; ++q) {
    const int segment_start = tr.node_breakpoint(q);
    const int segment_end = q + 1 < num_segments ? tr.node_breakpoint(q + 1) : last_breakpoint;
    if (nominal != nullptr && !plan.integrates(q)) {
      take_nominal_segment(q, *nominal, next_sample);
      breakpoints_reached_ = segment_end + 1;
      continue;
    }
    int first_breakpoint = segment_start;
    if (q == 0 && nominal != nullptr && plan.first_breakpoint > 0) {
      // Before the start the trajectory is the nominal one: its values, zero derivatives.
      first_breakpoint = plan.first_breakpoint;
      const double start = breakpoints[static_cast<std::size_t>(first_breakpoint)];
      for (int k = 0; k <= first_breakpoint; ++k) {
        breakpoint_states_.col(k) = nominal->breakpoint_states_.col(k).template cast<T>();
      }
      while (next_sample < unique_s_.size() && unique_s_[next_sample] <= start) {
        unique_states_.col(static_cast<Eigen::Index>(next_sample)) =
            nominal->unique_states_.col(static_cast<Eigen::Index>(next_sample)).template cast<T>();
        ++next_sample;
      }
    } else {
      // Segment 0 starts from the initial state, a later one from its node state (with the
      // accumulators at zero: the segments' integrals are summed in finish()).
      if (q == 0) {
        breakpoint_states_.col(0) = y0_;
      } else {
        breakpoint_states_.col(segment_start).setZero();
        breakpoint_states_.col(segment_start).head(num_states_) = node_states_.col(q);
      }
      const double start = breakpoints[static_cast<std::size_t>(segment_start)];
      while (next_sample < unique_s_.size() && unique_s_[next_sample] <= start) {
        unique_states_.col(static_cast<Eigen::Index>(next_sample++)) =
            breakpoint_states_.col(segment_start);
      }
    }
    const double start = breakpoints[static_cast<std::size_t>(first_breakpoint)];
    integrator_.reset(start, breakpoint_states_.col(first_breakpoint));
    breakpoints_reached_ = first_breakpoint + 1;
    if (replay != nullptr) {
      while (replay_index < replay->size() && (*replay)[replay_index] <= start) {
        ++replay_index;
      }
    }
    for (auto k = static_cast<std::size_t>(first_breakpoint);
         k < static_cast<std::size_t>(segment_end);
         ++k) {
      const double end = breakpoints[k + 1];
      std::size_t last_sample = next_sample;
      while (last_sample < unique_s_.size() && unique_s_[last_sample] <= end) {
        ++last_sample;
      }
      const std::span<const double> outputs(unique_s_.data() + next_sample,
                                            last_sample - next_sample);
      std::size_t cursor = next_sample;
      auto observer = [&](double, const Vector<T>& y) {
        unique_states_.col(static_cast<Eigen::Index>(cursor++)) = y;
      };
      auto segment_rhs = [this, k](double s, const Vector<T>& y, Vector<T>& dy) {
        rhs(static_cast<int>(k), s, y, dy);
      };
      ode::IntegrationStatus result;
      if (replay != nullptr) {
        std::size_t replay_end = replay_index;
        while (replay_end < replay->size() && (*replay)[replay_end] < end) {
          ++replay_end;
        }
        // Always checked: reading past the replay would be undefined behaviour.
        if (!(replay_end < replay->size() && (*replay)[replay_end] == end)) {
          throw InternalError(
              fmt::format("internal error: the replayed step sequence does not end on breakpoint "
                          "{} (s = {})",
                          k + 1,
                          end));
        }
        const std::span<const double> steps(replay->data() + replay_index,
                                            replay_end + 1 - replay_index);
        replay_index = replay_end + 1;
        result = integrator_.replay_to(segment_rhs, steps, outputs, observer);
      } else {
        result = integrator_.advance_to(segment_rhs, end, outputs, observer);
      }
      next_sample = last_sample;
      if (result != ode::IntegrationStatus::kSuccess) {
        status = {
            false,
            fmt::format(
                "integration failed at s = {:.6g}: {}", integrator_.t(), ode::to_string(result)),
            integrator_.t()};
        break;
      }
      breakpoint_states_.col(static_cast<Eigen::Index>(k + 1)) = integrator_.y();
      breakpoints_reached_ = static_cast<int>(k) + 2;
    }
    segment_ends_.col(q) = integrator_.y();
    recorded_.insert(
        recorded_.end(), integrator_.recorded_steps().begin(), integrator_.recorded_steps().end());
    rhs_evaluations_ += integrator_.stats().num_rhs_evaluations;
  }
  return status;
}

template <class T>
SimulationStatus Simulator<T>::finish(const std::vector<double>& extra_samples) {
  const auto& tr = *transcription_;
  // The final state is the last segment's end; the integrals add up over the segments.
  y_ = segment_ends_.col(segment_ends_.cols() - 1);
  for (Eigen::Index i = num_states_; i < num_augmented_ && segment_ends_.cols() > 1; ++i) {
    T total = segment_ends_(i, 0);
    for (Eigen::Index q = 1; q < segment_ends_.cols(); ++q) {
      total += segment_ends_(i, q);
    }
    y_[i] = total;
  }
  evaluate_outputs();
  if (!finite(objective_)) {
    return {false, "the objective is not finite", 1.0};
  }
  for (Eigen::Index i = 0; i < raw_.size(); ++i) {
    if (!finite(raw_[i])) {
      return {false,
              fmt::format("constraint '{}' is not finite",
                          tr.raw_constraints()[static_cast<std::size_t>(i)].name),
              1.0};
    }
  }
  // Extra samples for the caller.
  extra_states_.resize(num_augmented_, static_cast<Eigen::Index>(extra_samples.size()));
  for (std::size_t r = 0; r < requests_.size(); ++r) {
    if (requests_[r].slot >= kExtraBase) {
      extra_states_.col(requests_[r].slot - kExtraBase) = unique_states_.col(request_unique_[r]);
    }
  }
  return {true, {}, 1.0};
}

template <class T>
void Simulator<T>::evaluate_outputs() {
  const auto& tr = *transcription_;
  const auto& problem = *problem_;
  fixed_states_.resize(num_augmented_, static_cast<Eigen::Index>(tr.samples().size()));
  for (std::size_t r = 0; r < requests_.size(); ++r) {
    const int slot = requests_[r].slot;
    const auto column = unique_states_.col(request_unique_[r]);
    if (slot >= 0 && slot < kExtraBase) {
      fixed_states_.col(slot) = column;
    } else if (slot < 0) {
      // z(τ) at the sampled value part s̄ of the event time, plus the first-order term
      // z'(s̄)·(s_τ − s̄): exact first derivatives when τ depends on the parameters.
      const auto k = static_cast<std::size_t>(-1 - slot);
      ModelVector<T> state("event_states", num_states_);
      state = column.head(num_states_);
      if constexpr (!std::is_same_v<T, double>) {
        const double s = requests_[r].s;
        const auto& breakpoints = tr.breakpoints();
        auto segment =
            static_cast<int>(std::upper_bound(breakpoints.begin(), breakpoints.end(), s) -
                             breakpoints.begin()) -
            1;
        segment = std::clamp(segment, 0, static_cast<int>(breakpoints.size()) - 2);
        Vector<T> y = column;
        Vector<T> dy(num_augmented_);
        rhs(segment, s, y, dy);
        state += dy.head(num_states_) * (event_s_[k] - s);
      }
      event_states_[k] = state;
    }
  }

  ModelVector<T> initial("initial_states", num_states_);
  initial = y0_.head(num_states_);
  ModelVector<T> final_states("final_states", num_states_);
  final_states = y_.head(num_states_);
  const Endpoints<T> end{.initial_time = a_,
                         .final_time = a_ + h_,
                         .initial_states = initial,
                         .final_states = final_states,
                         .parameters = parameters_,
                         .event_times = event_times_,
                         .event_states = event_states_};
  objective_ = T(0.0);
  if (problem.mayer_cost()) {
    objective_ += call_model(
        "Mayer cost", nullptr, [&] { return problem.mayer_cost().template get<T>()(end); });
  }
  if (tr.lagrange_state() >= 0) {
    objective_ += y_[tr.lagrange_state()];
  }
  if (problem.maximize()) {
    objective_ = -objective_;
  }

  const auto& raws = tr.raw_constraints();
  for (std::size_t i = 0; i < raws.size(); ++i) {
    const auto& raw = raws[i];
    T& value = raw_[static_cast<Eigen::Index>(i)];
    switch (raw.kind) {
      case RawKind::kBoundary: {
        const auto& boundary = problem.boundary_constraints()[static_cast<std::size_t>(raw.source)];
        value = call_model("boundary constraint", &boundary.name, [&] {
          return boundary.function.template get<T>()(end);
        });
      } break;
      case RawKind::kFinalState:
        value = final_states[raw.source];
        break;
      case RawKind::kPathPoint:
        value = path_value(raw.source,
                           tr.samples()[static_cast<std::size_t>(raw.sample)],
                           fixed_states_.col(raw.sample));
        break;
      case RawKind::kStateBound:
        value = fixed_states_(raw.source, raw.sample);
        break;
      case RawKind::kIntegral:
        value = y_[tr.integral_state(raw.source)];
        break;
      case RawKind::kContinuity:
        value = segment_ends_(raw.source, raw.sample - 1) - node_states_(raw.source, raw.sample);
        break;
    }
  }
}

template <class T>
T Simulator<T>::path_value(int p, double s, const Eigen::Ref<const Vector<T>>& y) {
  for (std::size_t c = 0; c < controls_.size(); ++c) {
    u_work_[static_cast<Eigen::Index>(c)] = controls_[c](s);
  }
  z_work_ = y.head(num_states_);
  t_work_ = a_ + h_ * s;
  const auto& path = problem_->path_constraints()[static_cast<std::size_t>(p)];
  return call_model("path constraint", &path.name, [&] {
    return path.function.template get<T>()(t_work_, z_work_, u_work_, parameters_);
  });
}

template <class T>
void Simulator<T>::constraints(Vector<T>& c) const {
  const auto& tr = *transcription_;
  c.resize(tr.num_equalities() + tr.num_inequalities());
  Eigen::Index r = 0;
  for (const auto* rows : {&tr.equality_rows(), &tr.inequality_rows()}) {
    for (const auto& row : *rows) {
      c[r++] = (raw_[row.raw] - row.bound) * (row.sign / row.scale);
    }
  }
}

template class Simulator<double>;
template class Simulator<GradientDual>;

}  // namespace tomp::ocp::detail
