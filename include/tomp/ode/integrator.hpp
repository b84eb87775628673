// SPDX-License-Identifier: Apache-2.0
// The Runge-Kutta engine: one stateful integrator that runs any tableau of methods.hpp, with
// adaptive steps (embedded error estimate, PI step-size control, Hairer's initial step),
// fixed steps, exact stepping onto breakpoints, dense output at prescribed times, and the
// record/replay of step sequences needed for consistent derivatives.
//
// Worked example (y' = -y on [0, 2] with a breakpoint at 1 and outputs at 0.5 and 1.5):
//
//   tomp::ode::Integrator<double, 1> integrator(tomp::ode::Method::kDopri5, {.rtol = 1e-10});
//   integrator.reset(0.0, Eigen::Matrix<double, 1, 1>(1.0));
//   auto rhs = [](double, const auto& y, auto& dy) { dy[0] = -y[0]; };
//   const double out[] = {0.5, 1.5};
//   auto print = [](double t, const auto& y) { fmt::print("{} {}\n", t, y[0]); };
//   integrator.advance_to(rhs, 1.0, out, print);   // the last step ends exactly at t = 1
//   integrator.advance_to(rhs, 2.0, out, print);   // outputs already passed are skipped
//
// Generic over the scalar (double or forward-mode dual numbers): every decision (step size,
// acceptance, output interval) uses value_of(x) only, so a dual run takes the steps of the
// double run and yields the exact derivatives of the discrete solution.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "tomp/ad/scalar.hpp"
#include "tomp/error.hpp"
#include "tomp/ode/integrator_options.hpp"
#include "tomp/ode/methods.hpp"

namespace tomp::ode {

/// An observer that ignores every output.
struct NoObserver {
  /// Does nothing.
  template <class State>
  void operator()(double /*t*/, const State& /*y*/) const noexcept {}
};

/// A stateful explicit Runge-Kutta integrator for y' = f(t, y) with t increasing.
///
/// Scalar: double, or any type with + - * / among itself and with double, construction from
/// double and value_of(x) found after `using tomp::ad::value_of;`. Size: the state size as a
/// compile-time constant, or Eigen::Dynamic. The workspace (all stage vectors) is allocated in
/// the constructor; reset(), advance_to() and replay_to() do not allocate (except that the
/// recorded step list grows while recording, amortized and kept across resets).
///
/// The right-hand side is any callable rhs(double t, const State& y, State& dy) that writes
/// f(t, y) into every entry of dy (size n; dy holds NaN on entry, so an entry left unwritten
/// ends the integration with kNonFiniteDerivative; resizing dy throws InvalidArgument). It
/// signals failure by producing NaN or Inf. It is called only with t in [t(), t_end] of the
/// current advance_to / replay_to call.
template <class Scalar, int Size = Eigen::Dynamic>
class Integrator {
 public:
  /// The state vector type.
  using State = Eigen::Matrix<Scalar, Size, 1>;

  /// An integrator of the given method. size: the state size n >= 1 (must equal Size when
  /// Size is fixed). Throws InvalidArgument for a method outside the Method enum, invalid
  /// options (see IntegratorOptions::validate) or Method::kRk4 without
  /// options.fixed_step > 0.
  Integrator(Method method, const IntegratorOptions& options, int size = Size)
      : method_(method), options_(options), n_(size) {
    if (order_of(method) == 0) {
      // Every dispatch below switches over the enum; an unnamed value would integrate nothing.
      throw InvalidArgument("Integrator: method = " + std::to_string(static_cast<int>(method)) +
                            " is not a Method (rk4, rkf45, dopri5, dop853)");
    }
    if (size < 1 || (Size != Eigen::Dynamic && size != Size)) {
      throw InvalidArgument("Integrator: size " + std::to_string(size) +
                            (Size == Eigen::Dynamic ? std::string(", expected >= 1")
                                                    : ", expected " + std::to_string(Size)));
    }
    options_.validate(size);
    if (method == Method::kRk4 && !(options_.fixed_step > 0.0)) {
      throw InvalidArgument(
          "IntegratorOptions: fixed_step = 0: Method::kRk4 has no error estimate, set "
          "fixed_step > 0");
    }
    const bool dop853 = method == Method::kDop853;
    safety_ = options_.safety;
    min_factor_ = std::isnan(options_.min_factor) ? (dop853 ? 0.333 : 0.2) : options_.min_factor;
    max_factor_ = std::isnan(options_.max_factor) ? (dop853 ? 6.0 : 10.0) : options_.max_factor;
    inv_n_ = 1.0 / static_cast<double>(size);
    beta_ = std::isnan(options_.beta) ? (dop853 ? 0.0 : 0.04) : options_.beta;
    rtol_ = options_.rtol_per_component.size() > 0 ? options_.rtol_per_component
                                                   : Eigen::VectorXd::Constant(n_, options_.rtol);
    atol_ = options_.atol_per_component.size() > 0 ? options_.atol_per_component
                                                   : Eigen::VectorXd::Constant(n_, options_.atol);
    for (int i = 0; i < n_; ++i) {
      if (rtol_[i] == 0.0 && atol_[i] == 0.0) {
        throw InvalidArgument("IntegratorOptions: component " + std::to_string(i) +
                              ": rtol and atol are both 0");
      }
    }
    k_.assign(kMaxStages, zero_state(n_));
    y_ = zero_state(n_);
    y_new_ = zero_state(n_);
    y_stage_ = zero_state(n_);
    y_out_ = zero_state(n_);
  }

  /// Starts a new solve at (t0, y0): clears the statistics, the recorded steps (keeping their
  /// capacity), the FSAL stage and the step-size proposal; keeps the workspace.
  /// Precondition: y0.size() == size().
  void reset(double t0, const State& y0) {
    if (y0.size() != n_) {
      throw InvalidArgument("Integrator::reset: y0 has size " + std::to_string(y0.size()) +
                            ", expected " + std::to_string(n_));
    }
    t_ = t0;
    y_ = y0;
    stats_ = {};
    recorded_.clear();
    fsal_valid_ = false;
    h_ = options_.initial_step;
    log_err_old_ = kLogMinErrOld;
    last_rejected_ = false;
    last_nonfinite_ = false;
  }

  /// Integrates from t() exactly onto t_end (a breakpoint: the last step ends at t_end; the
  /// derivative there is not reused by the next call, since f may jump at t_end). Adaptive
  /// steps, or fixed ones if options.fixed_step > 0. For every time in output_times that lies
  /// in (t(), t_end] the observer(double t, const State& y) is called in order, with the dense
  /// output (or the step's own end value when the time is a step end). output_times must be
  /// sorted ascending; times outside (t(), t_end] are skipped. When recording, the end time of
  /// every accepted step is appended to recorded_steps(). On failure t() and y() are the last
  /// accepted point. Precondition: t_end >= t(), t_end finite.
  template <class Rhs, class Observer>
  requires std::invocable<Rhs&, double, const State&, State&> IntegrationStatus
  advance_to(Rhs&& rhs, double t_end, std::span<const double> output_times, Observer&& observer) {
    check_end(t_end, "advance_to");
    check_outputs(output_times);
    switch (method_) {
      case Method::kRk4:
        return advance_impl<tableaus::kRk4>(rhs, t_end, output_times, observer);
      case Method::kRkf45:
        return advance_impl<tableaus::kRkf45>(rhs, t_end, output_times, observer);
      case Method::kDopri5:
        return advance_impl<tableaus::kDopri5>(rhs, t_end, output_times, observer);
      case Method::kDop853:
        return advance_impl<tableaus::kDop853>(rhs, t_end, output_times, observer);
    }
    return IntegrationStatus::kSuccess;
  }

  /// advance_to without output times.
  template <class Rhs>
  requires std::invocable<Rhs&, double, const State&, State&> IntegrationStatus
  advance_to(Rhs&& rhs, double t_end) {
    return advance_to(rhs, t_end, {}, NoObserver{});
  }

  /// Like advance_to, but takes exactly the steps ending at step_end_times (strictly
  /// ascending, the first > t(); t_end is the last one), without error control or rejections:
  /// given the recorded_steps() of an adaptive run from the same start (cut at the same
  /// breakpoints), it reproduces that run's arithmetic exactly, with another scalar type or
  /// perturbed data. Fails only with kNonFiniteDerivative. Recorded when recording is on.
  template <class Rhs, class Observer>
  requires std::invocable<Rhs&, double, const State&, State&> IntegrationStatus
  replay_to(Rhs&& rhs,
            std::span<const double> step_end_times,
            std::span<const double> output_times,
            Observer&& observer) {
    double previous = t_;
    for (const double te : step_end_times) {
      if (!(te > previous) || !std::isfinite(te)) {
        throw InvalidArgument(
            "Integrator::replay_to: step_end_times must be finite, strictly "
            "ascending and after t() = " +
            std::to_string(t_));
      }
      previous = te;
    }
    check_outputs(output_times);
    switch (method_) {
      case Method::kRk4:
        return replay_impl<tableaus::kRk4>(rhs, step_end_times, output_times, observer);
      case Method::kRkf45:
        return replay_impl<tableaus::kRkf45>(rhs, step_end_times, output_times, observer);
      case Method::kDopri5:
        return replay_impl<tableaus::kDopri5>(rhs, step_end_times, output_times, observer);
      case Method::kDop853:
        return replay_impl<tableaus::kDop853>(rhs, step_end_times, output_times, observer);
    }
    return IntegrationStatus::kSuccess;
  }

  /// replay_to without output times.
  template <class Rhs>
  requires std::invocable<Rhs&, double, const State&, State&> IntegrationStatus
  replay_to(Rhs&& rhs, std::span<const double> step_end_times) {
    return replay_to(rhs, step_end_times, {}, NoObserver{});
  }

  /// The current time (the last accepted step end).
  double t() const noexcept { return t_; }
  /// The state at t().
  const State& y() const noexcept { return y_; }
  /// Counters since the last reset().
  const IntegrationStats& stats() const noexcept { return stats_; }
  /// The method.
  Method method() const noexcept { return method_; }
  /// The options as given.
  const IntegratorOptions& options() const noexcept { return options_; }
  /// The state size n.
  int size() const noexcept { return n_; }

  /// Turns recording of accepted step end times on or off (off initially; kept by reset()).
  void set_recording(bool on) noexcept { recording_ = on; }
  /// Whether accepted steps are recorded.
  bool recording() const noexcept { return recording_; }
  /// End times of the accepted steps since reset(), ascending; includes every t_end reached.
  const std::vector<double>& recorded_steps() const noexcept { return recorded_; }

  /// The controller's proposal for the next step (carried across advance_to calls); 0 before
  /// the first adaptive step of a solve when the initial step is automatic.
  double next_step_size() const noexcept { return h_; }
  /// Overrides the proposal for the next adaptive step (> 0), e.g. from a previous solve.
  void set_next_step_size(double h) {
    if (!(h > 0.0) || !std::isfinite(h)) {
      throw InvalidArgument("Integrator::set_next_step_size: h = " + std::to_string(h) +
                            ", expected finite and > 0");
    }
    h_ = h;
  }

 private:
  static constexpr int kMaxStages = 16;
  static constexpr double kEps = std::numeric_limits<double>::epsilon();
  static constexpr double kLogMinErrOld = -9.210340371976184;  // log(1e-4), Hairer's floor

  void check_end(double t_end, const char* where) const {
    if (!(t_end >= t_) || !std::isfinite(t_end)) {
      throw InvalidArgument(std::string("Integrator::") + where +
                            ": t_end = " + std::to_string(t_end) +
                            " must be finite and >= t() = " + std::to_string(t_));
    }
  }

  // The state size, a compile-time constant for fixed-size states (unrolled loops).
  Eigen::Index dim() const noexcept {
    if constexpr (Size != Eigen::Dynamic) {
      return Size;
    } else {
      return n_;
    }
  }

  static State zero_state(int n) {
    State state;
    if constexpr (Size == Eigen::Dynamic) state.resize(n);
    state.setConstant(Scalar(0.0));
    return state;
  }

  static void check_outputs(std::span<const double> times) {
    for (std::size_t i = 0; i < times.size(); ++i) {
      if (std::isnan(times[i]) || (i > 0 && times[i] < times[i - 1])) {
        throw InvalidArgument("Integrator: output_times must be sorted ascending (entry " +
                              std::to_string(i) + ")");
      }
    }
  }

  // Which coefficient vector of a tableau a combination uses. (Passed as integers, not as
  // std::array template arguments: GCC 12 conflates some array-valued template arguments.)
  enum Weights : int { kRowOfA, kWeightsB, kWeightsE, kWeightsELow };

  template <const auto& kTab, int kWhich, int kRow>
  static constexpr double coefficient(std::size_t j) {
    if constexpr (kWhich == kRowOfA) {
      return kTab.a[kRow][j];
    } else if constexpr (kWhich == kWeightsB) {
      return kTab.b[j];
    } else if constexpr (kWhich == kWeightsE) {
      return kTab.e[j];
    } else {
      return kTab.e_low[j];
    }
  }

  // The stages j < kCount whose coefficient is non-zero, in order.
  template <const auto& kTab, int kWhich, int kRow, int kCount>
  static constexpr auto nonzero_stages() {
    struct Stages {
      std::array<int, kMaxStages> index{};
      int count = 0;
    } stages;
    for (int j = 0; j < kCount; ++j) {
      if (coefficient<kTab, kWhich, kRow>(static_cast<std::size_t>(j)) != 0.0) {
        stages.index[static_cast<std::size_t>(stages.count++)] = j;
      }
    }
    return stages;
  }

  // The coefficients h coef_j of the non-zero terms of sum_j coef_j k_j (j < kCount), in
  // stage order: one multiply per term and step, not per component.
  template <const auto& kTab, int kWhich, int kRow, int kCount>
  static auto scaled_coefficients(double h) {
    constexpr auto kNz = nonzero_stages<kTab, kWhich, kRow, kCount>();
    std::array<double, static_cast<std::size_t>(kNz.count)> c{};
    for (std::size_t m = 0; m < c.size(); ++m) {
      c[m] = coefficient<kTab, kWhich, kRow>(static_cast<std::size_t>(kNz.index[m])) * h;
    }
    return c;
  }

  // Whether the newest stage is read one component at a time. The RHS has just written it
  // component by component; a vector load spanning two of those stores cannot be forwarded
  // from the store buffer and waits for them to reach the cache (about a dozen cycles), once
  // per stage, on the step's critical path. Small fixed-size double states, where a step is
  // latency-bound, are read as scalars; larger or dynamic ones keep vectorized loads, which
  // pay off there (ode_work_precision: n <= 4 gains ~20 %, n = 28 loses).
  static constexpr bool kScalarFreshLoads =
      std::is_same_v<Scalar, double> && Size != Eigen::Dynamic && Size <= 8;

  // Stage j's component i, or its value part. kFresh: stage j was computed last.
  template <bool kValue, bool kFresh = false>
  auto stage_value(std::size_t j, Eigen::Index i) const {
    if constexpr (kFresh && kScalarFreshLoads) {
      // A volatile read is one scalar load the vectorizer may not merge with its neighbours.
      return *static_cast<const volatile double*>(&k_[j][i]);
    } else if constexpr (kValue) {
      using tomp::ad::value_of;
      return value_of(k_[j][i]);
    } else {
      return k_[j][i];
    }
  }

  // sum_j c_j k_j[i] over the non-zero terms (value parts only if kValue), summed in stage
  // order. The newest stage comes last, so once it is known a single multiply-add remains:
  // the stages of a step form a chain, and this keeps the integrator's share of it short.
  // (The sum of the increments is added to y only at the end: adding the terms to y one by
  // one would round each of them at the scale of y.)
  template <const auto& kTab, int kWhich, int kRow, int kCount, bool kValue, std::size_t kM>
  auto increment(const std::array<double, kM>& c, Eigen::Index i) const {
    constexpr auto kNz = nonzero_stages<kTab, kWhich, kRow, kCount>();
    static_assert(kM >= 1 && kM == static_cast<std::size_t>(kNz.count));
    auto sum = stage_value<kValue>(static_cast<std::size_t>(kNz.index[0]), i) * c[0];
    [&]<std::size_t... kT>(std::index_sequence<kT...>) {
      ((sum = sum +
              stage_value<kValue, kT + 2 == kM>(static_cast<std::size_t>(kNz.index[kT + 1]), i) *
                  c[kT + 1]),
       ...);
    }
    (std::make_index_sequence<kM - 1>{});
    return sum;
  }

  // Scalars whose derivatives are a fixed-size array (tomp's Dual<N>): the stage sums run
  // lane by lane over plain arrays, see form.
  static constexpr bool kFixedLanes = requires(Scalar & s) {
    { s.derivatives() } -> std::same_as<std::span<double, Scalar::kMaxDirections>>;
  };

  // out = y + h sum_{j < kCount} coef_j k_j.
  template <const auto& kTab, int kWhich, int kRow, int kCount>
  void form(State& out, double h) const {
    const auto c = scaled_coefficients<kTab, kWhich, kRow, kCount>(h);
    if constexpr (kFixedLanes) {
      for (Eigen::Index i = 0; i < dim(); ++i) form_lanes<kTab, kWhich, kRow, kCount>(c, out, i);
    } else {
      for (Eigen::Index i = 0; i < dim(); ++i) {
        out[i] = y_[i] + increment<kTab, kWhich, kRow, kCount, false>(c, i);
      }
    }
  }

  // Component i of form for fixed-lane scalars: the same operations in the same order as the
  // scalar expression (so bit-identical), but on restrict-qualified arrays. Through the
  // scalar's operators the compiler must assume that out may alias y or the stages and
  // guards every vector loop with overlap checks and a scalar fallback; this was a third of
  // the instructions of an exact-gradient run.
  template <const auto& kTab, int kWhich, int kRow, int kCount, std::size_t kM>
  void form_lanes(const std::array<double, kM>& c, State& out, Eigen::Index i) const {
    constexpr auto kNz = nonzero_stages<kTab, kWhich, kRow, kCount>();
    constexpr std::size_t kLanes = static_cast<std::size_t>(Scalar::kMaxDirections);
    std::array<const double*, kM> stage{};
    for (std::size_t t = 0; t < kM; ++t) {
      stage[t] = k_[static_cast<std::size_t>(kNz.index[t])][i].derivatives().data();
    }
    const double* __restrict y = y_[i].derivatives().data();
    double* __restrict o = out[i].derivatives().data();
    for (std::size_t l = 0; l < kLanes; ++l) {
      double sum = stage[0][l] * c[0];
      for (std::size_t t = 1; t < kM; ++t) sum = sum + stage[t][l] * c[t];
      o[l] = y[l] + sum;
    }
    out[i].set_value(y_[i].value() + increment<kTab, kWhich, kRow, kCount, true>(c, i));
  }

  // One call of the user's right-hand side. dy's values are set to NaN first: an entry the
  // rhs forgets to write is then a non-finite derivative (a status), never the stale value of
  // an earlier stage that would integrate silently wrong. The derivatives of a scalar with
  // set_value (tomp's duals) are left: every check reads values, and a write replaces the
  // whole entry.
  template <class Rhs>
  void evaluate(Rhs& rhs, double t, const State& y, State& dy) {
    using tomp::ad::set_value_of;
    for (Eigen::Index i = 0; i < dy.size(); ++i)
      set_value_of(dy[i], std::numeric_limits<double>::quiet_NaN());
    rhs(t, y, dy);
    if (dy.size() != n_) {
      throw InvalidArgument("Integrator: the right-hand side resized dy to " +
                            std::to_string(dy.size()) + " entries; it must keep its size " +
                            std::to_string(n_));
    }
  }

  // Evaluates stage kS of a step from (t_, y_) of size h ending at t_new.
  template <const auto& kTab, int kS, class Rhs>
  void stage(Rhs& rhs, double h, double t_new) {
    if constexpr (kS == kTab.fsal_stage) {
      // y_new_ is the input of the FSAL stage; trial_step forms it when the stage is extra.
      if constexpr (kS < kTab.kStages) form<kTab, kWeightsB, 0, kTab.kStages>(y_new_, h);
      evaluate(rhs, t_new, y_new_, k_[kS]);
    } else {
      form<kTab, kRowOfA, kS, kS>(y_stage_, h);
      const double ts = kTab.c[kS] == 1.0 ? t_new : t_ + kTab.c[kS] * h;
      evaluate(rhs, ts, y_stage_, k_[kS]);
    }
  }

  // Stages kFirst .. kLast-1.
  template <const auto& kTab, int kFirst, class Rhs, std::size_t... kI>
  void stages([[maybe_unused]] Rhs& rhs,
              [[maybe_unused]] double h,
              [[maybe_unused]] double t_new,
              std::index_sequence<kI...> /*offsets*/) {
    (stage<kTab, kFirst + static_cast<int>(kI)>(rhs, h, t_new), ...);
  }

  // Evaluates k_0 = f(t, y) unless the FSAL stage holds it. False if it is not finite.
  template <class Rhs>
  bool ensure_first_stage(Rhs& rhs) {
    using tomp::ad::value_of;
    if (fsal_valid_) return true;
    evaluate(rhs, t_, y_, k_[0]);
    ++stats_.num_rhs_evaluations;
    for (Eigen::Index i = 0; i < dim(); ++i) {
      if (!std::isfinite(value_of(k_[0][i])) || !std::isfinite(value_of(y_[i]))) return false;
    }
    fsal_valid_ = true;
    return true;
  }

  // One trial step of size h = t_new - t_: stages 1 .. kStages-1 and y_new_. Returns false if
  // y_new_ is not finite. With kEstimate, err_sq receives the square of the scaled error
  // estimate (Hairer's ERR^2: the controller needs only its logarithm and the test err <= 1,
  // so no square root lies on the step's critical path); otherwise it is left alone.
  template <const auto& kTab, bool kEstimate, class Rhs>
  bool trial_step(Rhs& rhs, double t_new, double h, double& err_sq) {
    using tomp::ad::value_of;
    stages<kTab, 1>(rhs, h, t_new, std::make_index_sequence<kTab.kStages - 1>{});
    stats_.num_rhs_evaluations += kTab.kStages - 1;
    if constexpr (kTab.fsal_stage >= kTab.kStages)
      form<kTab, kWeightsB, 0, kTab.kStages>(y_new_, h);
    bool finite = true;
    if constexpr (!kEstimate || kTab.embedded_order == 0) {
      for (Eigen::Index i = 0; i < dim(); ++i)
        finite = finite && std::isfinite(value_of(y_new_[i]));
      return finite;
    } else {
      // est_i = (sum_j (h e_j) k_j[i]) * (1 / sc_i): 1 / sc_i depends on y_new_ only, so for
      // FSAL methods the division overlaps the last stage's RHS call instead of following it.
      const auto ce = scaled_coefficients<kTab, kWeightsE, 0, kTab.kStages>(h);
      [[maybe_unused]] const auto ce_low =
          scaled_coefficients<kTab, kWeightsELow, 0, kTab.kStages>(h);
      const bool rms = options_.error_norm == ErrorNorm::kRms;
      double sum = 0.0;
      double sum_low = 0.0;
      for (Eigen::Index i = 0; i < dim(); ++i) {
        const double y1 = value_of(y_new_[i]);
        finite = finite && std::isfinite(y1);
        const double w =
            1.0 / (atol_[i] + rtol_[i] * std::max(std::abs(value_of(y_[i])), std::abs(y1)));
        const double est = increment<kTab, kWeightsE, 0, kTab.kStages, true>(ce, i) * w;
        sum = rms ? sum + est * est : std::max(sum, std::abs(est));
        if constexpr (kTab.has_low_error) {
          const double low = increment<kTab, kWeightsELow, 0, kTab.kStages, true>(ce_low, i) * w;
          sum_low = rms ? sum_low + low * low : std::max(sum_low, std::abs(low));
        }
      }
      if (!rms) {  // max norm: the sums hold the largest |est|
        sum *= sum;
        sum_low *= sum_low;
      }
      if constexpr (kTab.has_low_error) {
        // Hairer's DOP853: err = err5^2 / sqrt(n (err5^2 + 0.01 err3^2)) (n = 1: max norm),
        // with err5^2, err3^2 the sums of squares.
        double denominator = sum + 0.01 * sum_low;
        if (denominator <= 0.0) denominator = 1.0;
        err_sq = sum * sum / ((rms ? static_cast<double>(n_) : 1.0) * denominator);
      } else {
        err_sq = rms ? sum * inv_n_ : sum;
      }
      return finite && std::isfinite(err_sq);
    }
  }

  // Accepts the trial step ending at t_new: dense outputs, FSAL, recording, counters.
  template <const auto& kTab, class Rhs, class Observer>
  void accept(Rhs& rhs,
              double t_new,
              double h,
              std::span<const double> outs,
              std::size_t& next_out,
              Observer& observer) {
    bool dense_ready = kTab.kTotalStages == kTab.kStages;
    while (next_out < outs.size() && outs[next_out] <= t_new) {
      const double to = outs[next_out++];
      if (to <= t_) continue;
      if (to == t_new) {
        observer(to, static_cast<const State&>(y_new_));
        continue;
      }
      if (!dense_ready) {
        stages<kTab, kTab.kStages>(
            rhs, h, t_new, std::make_index_sequence<kTab.kTotalStages - kTab.kStages>{});
        stats_.num_rhs_evaluations += kTab.kTotalStages - kTab.kStages;
        dense_ready = true;
      }
      dense<kTab>((to - t_) / h, h);
      observer(to, static_cast<const State&>(y_out_));
    }
    if (kTab.fsal_stage < kTab.kStages || dense_ready) {
      k_[0].swap(k_[kTab.fsal_stage]);
      fsal_valid_ = true;
    } else {
      fsal_valid_ = false;
    }
    y_.swap(y_new_);
    t_ = t_new;
    ++stats_.num_accepted_steps;
    if (recording_) recorded_.push_back(t_new);
  }

  // y_out_ = dense output at t_ + theta h (all stages of the step available).
  template <const auto& kTab>
  void dense(double theta, double h) {
    std::array<double, kTab.kDenseTerms> phi{};
    dense_basis(theta, phi);
    std::array<double, kTab.kTotalStages> w{};
    for (int s = 0; s < kTab.kTotalStages; ++s) {
      double ws = 0.0;
      for (int m = 0; m < kTab.kDenseTerms; ++m) ws += kTab.dense[m][s] * phi[m];
      w[s] = ws * h;
    }
    for (Eigen::Index i = 0; i < dim(); ++i) {
      Scalar sum(0.0);
      for (int s = 0; s < kTab.kTotalStages; ++s) {
        if (w[s] != 0.0) sum = sum + k_[s][i] * w[s];
      }
      y_out_[i] = y_[i] + sum;
    }
  }

  // Hairer's initial step selection (HINIT of DOPRI5/DOP853), from k_0 = f(t, y).
  template <const auto& kTab, class Rhs>
  double initial_step(Rhs& rhs, double t_end, double h_max) {
    using tomp::ad::value_of;
    double dnf = 0.0;
    double dny = 0.0;
    for (Eigen::Index i = 0; i < dim(); ++i) {
      const double sk = atol_[i] + rtol_[i] * std::abs(value_of(y_[i]));
      const double f = value_of(k_[0][i]) / sk;
      const double y = value_of(y_[i]) / sk;
      dnf += f * f;
      dny += y * y;
    }
    double h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6 : std::sqrt(dny / dnf) * 0.01;
    h = std::min({h, h_max, t_end - t_});
    for (Eigen::Index i = 0; i < dim(); ++i) y_stage_[i] = y_[i] + k_[0][i] * h;
    evaluate(rhs, t_ + h, y_stage_, k_[1]);
    ++stats_.num_rhs_evaluations;
    double der2 = 0.0;
    for (Eigen::Index i = 0; i < dim(); ++i) {
      const double sk = atol_[i] + rtol_[i] * std::abs(value_of(y_[i]));
      const double d = (value_of(k_[1][i]) - value_of(k_[0][i])) / sk;
      der2 += d * d;
    }
    der2 = std::sqrt(der2) / h;
    const double der12 = std::max(std::abs(der2), std::sqrt(dnf));
    const double h1 = (der12 <= 1e-15 || !std::isfinite(der12))
                          ? std::max(1e-6, h * 1e-3)
                          : std::pow(0.01 / der12, 1.0 / kTab.order);
    return std::min({100.0 * h, h1, h_max});
  }

  template <const auto& kTab, class Rhs, class Observer>
  IntegrationStatus advance_impl(Rhs& rhs,
                                 double t_end,
                                 std::span<const double> outs,
                                 Observer& observer) {
    std::size_t next_out = 0;
    IntegrationStatus status = IntegrationStatus::kSuccess;
    if (t_end > t_) {
      if (!ensure_first_stage(rhs)) {
        status = IntegrationStatus::kNonFiniteDerivative;
      } else if (options_.fixed_step > 0.0) {
        status = fixed_steps<kTab>(rhs, t_end, outs, next_out, observer);
      } else {
        status = adaptive_steps<kTab>(rhs, t_end, outs, next_out, observer);
      }
    }
    fsal_valid_ = false;  // t_end is a breakpoint: f may jump there
    return status;
  }

  template <const auto& kTab, class Rhs, class Observer>
  IntegrationStatus fixed_steps(Rhs& rhs,
                                double t_end,
                                std::span<const double> outs,
                                std::size_t& next_out,
                                Observer& observer) {
    const double h_fixed = std::min(options_.fixed_step, options_.max_step);
    const double t_start = t_;
    const double length = t_end - t_start;
    const double count = std::max(1.0, std::ceil(length / h_fixed * (1.0 - 1e-12)));
    // More steps than the budget allows fail at once; the test comes before the conversion
    // to long, which overflows (undefined) for counts like 1 / 1e-300.
    const long used = stats_.num_accepted_steps + stats_.num_rejected_steps;
    if (!(count <= static_cast<double>(options_.max_steps - used)) || !(count < 0x1p62)) {
      return IntegrationStatus::kTooManySteps;
    }
    const auto num_steps = static_cast<long>(count);
    for (long step = 1; step <= num_steps; ++step) {
      if (stats_.num_accepted_steps + stats_.num_rejected_steps >= options_.max_steps) {
        return IntegrationStatus::kTooManySteps;
      }
      if (!ensure_first_stage(rhs)) return IntegrationStatus::kNonFiniteDerivative;
      const double t_new =
          step == num_steps ? t_end : t_start + length * (static_cast<double>(step) / count);
      const double h = t_new - t_;
      double unused = 0.0;
      if (!trial_step<kTab, false>(rhs, t_new, h, unused)) {
        return IntegrationStatus::kNonFiniteDerivative;
      }
      accept<kTab>(rhs, t_new, h, outs, next_out, observer);
    }
    return IntegrationStatus::kSuccess;
  }

  template <const auto& kTab, class Rhs, class Observer>
  IntegrationStatus adaptive_steps(Rhs& rhs,
                                   double t_end,
                                   std::span<const double> outs,
                                   std::size_t& next_out,
                                   Observer& observer) {
    const double h_max = std::min(options_.max_step, std::abs(t_end - t_));
    if (!(h_ > 0.0)) h_ = initial_step<kTab>(rhs, t_end, h_max);
    const double expo = 1.0 / kTab.controller_order - 0.75 * beta_;
    while (t_ < t_end) {
      if (stats_.num_accepted_steps + stats_.num_rejected_steps >= options_.max_steps) {
        return IntegrationStatus::kTooManySteps;
      }
      if (!ensure_first_stage(rhs)) return IntegrationStatus::kNonFiniteDerivative;
      const double h_proposal = std::min(h_, options_.max_step);
      const double floor = std::max(options_.min_step, 10.0 * kEps * std::abs(t_));
      const bool last = t_ + 1.01 * h_proposal >= t_end;
      if (!last && h_proposal < floor) {
        return last_nonfinite_ ? IntegrationStatus::kNonFiniteDerivative
                               : IntegrationStatus::kStepSizeTooSmall;
      }
      const double t_new = last ? t_end : t_ + h_proposal;
      const double h = t_new - t_;
      double err_sq = 0.0;
      if (!trial_step<kTab, true>(rhs, t_new, h, err_sq)) {
        // A non-finite trial stage: shrink strongly and retry.
        h_ = h * min_factor_;
        ++stats_.num_rejected_steps;
        last_rejected_ = true;
        last_nonfinite_ = true;
        if (last && h_ < floor) return IntegrationStatus::kNonFiniteDerivative;
        continue;
      }
      last_nonfinite_ = false;
      // Hairer's PI law h_new = h / clamp(err^expo / err_old^beta / safety), evaluated as
      // one log and one exp: log(err^expo / err_old^beta) = expo log(err) - beta log(err_old),
      // with log(err) = log(err^2) / 2. Written as a growth factor h_new / h =
      // clamp(safety err^-expo err_old^beta, min, max) so that no division lies on the
      // step-to-step critical path.
      const double log_err = 0.5 * std::log(err_sq);
      if (err_sq <= 1.0) {
        const double growth = std::clamp(
            safety_ * std::exp(beta_ * log_err_old_ - expo * log_err), min_factor_, max_factor_);
        double h_new = h * growth;
        log_err_old_ = std::max(log_err, kLogMinErrOld);
        if (last_rejected_) h_new = std::min(h_new, h);
        last_rejected_ = false;
        accept<kTab>(rhs, t_new, h, outs, next_out, observer);
        // A step shortened to land on t_end says little about the next one.
        h_ = (last && h < h_proposal) ? std::max(h_new, h_proposal) : h_new;
      } else {
        h_ = h * std::max(min_factor_, safety_ * std::exp(-expo * log_err));
        ++stats_.num_rejected_steps;
        last_rejected_ = true;
        if (last && h_ < floor) return IntegrationStatus::kStepSizeTooSmall;
      }
    }
    return IntegrationStatus::kSuccess;
  }

  template <const auto& kTab, class Rhs, class Observer>
  IntegrationStatus replay_impl(Rhs& rhs,
                                std::span<const double> ends,
                                std::span<const double> outs,
                                Observer& observer) {
    std::size_t next_out = 0;
    IntegrationStatus status = IntegrationStatus::kSuccess;
    for (const double t_new : ends) {
      if (!ensure_first_stage(rhs)) {
        status = IntegrationStatus::kNonFiniteDerivative;
        break;
      }
      const double h = t_new - t_;
      double unused = 0.0;
      if (!trial_step<kTab, false>(rhs, t_new, h, unused)) {
        status = IntegrationStatus::kNonFiniteDerivative;
        break;
      }
      accept<kTab>(rhs, t_new, h, outs, next_out, observer);
    }
    fsal_valid_ = false;  // the last step end is a breakpoint
    return status;
  }

  Method method_;
  IntegratorOptions options_;
  int n_;
  double safety_ = 0.9;
  double min_factor_ = 0.2;
  double max_factor_ = 10.0;
  double beta_ = 0.04;
  double inv_n_ = 1.0;  // 1 / n for the RMS norm
  Eigen::VectorXd rtol_;
  Eigen::VectorXd atol_;
  std::vector<State> k_;  // stage derivatives k_0 .. k_15
  State y_;
  State y_new_;
  State y_stage_;
  State y_out_;
  double t_ = 0.0;
  double h_ = 0.0;
  double log_err_old_ = kLogMinErrOld;  // log of Hairer's FACOLD
  bool fsal_valid_ = false;
  bool last_rejected_ = false;
  bool last_nonfinite_ = false;
  bool recording_ = false;
  IntegrationStats stats_;
  std::vector<double> recorded_;
};

}  // namespace tomp::ode
