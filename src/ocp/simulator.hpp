// SPDX-License-Identifier: Apache-2.0
// The simulator (Kraft's d_TOMP): for an NLP vector x it builds the piecewise-polynomial
// controls, integrates the augmented state equations over normalized time s ∈ [0, 1]
// segment by segment (the control knots are breakpoints), samples the communication
// grids and event times by dense output, and evaluates the objective and the raw
// constraint values. It runs on double (values; adaptive steps, recorded) and on the
// gradient dual number (exact derivatives; replaying the nominal step sequence so the
// derivatives are those of the discrete trajectory that produced the values).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "tomp/control.hpp"
#include "tomp/ode.hpp"
#include "transcription.hpp"

namespace tomp::ocp::detail {

/// Outcome of one simulation.
struct SimulationStatus {
  bool ok = true;          ///< false: the integration or the model failed
  std::string message;     ///< why it failed
  double t_reached = 0.0;  ///< normalized time reached
};

/// Which parts of a derivative run are integrated; the rest is taken from the nominal run.
struct RunPlan {
  /// Single shooting: the trajectory before this breakpoint is the nominal one.
  int first_breakpoint = 0;
  /// Multiple shooting: segment q is integrated when segments[q] is nonzero (empty: all).
  std::vector<char> segments{};
  /// True when segment q is integrated.
  bool integrates(int q) const {
    return segments.empty() || segments[static_cast<std::size_t>(q)] != 0;
  }
};

/// Simulates the problem of a Transcription for scalar T (double or GradientDual).
template <class T>
class Simulator;

template <class T>
class Simulator {
  template <class>
  friend class Simulator;

 public:
  Simulator(const Transcription& transcription, const SolveOptions& options, double ode_tolerance);

  /// Simulates at the physical NLP vector x. With replay, takes exactly those step end
  /// times (normalized); otherwise adaptive steps, recorded (see recorded_steps()).
  /// extra_samples (normalized, ascending) are sampled too: see extra_state().
  SimulationStatus run(const Vector<T>& x,
                       const std::vector<double>* replay = nullptr,
                       const std::vector<double>& extra_samples = {});

  /// A derivative run: replays the nominal run's steps at x, which differs from the
  /// nominal point only in variables that do not influence the trajectory before
  /// breakpoint plan.first_breakpoint nor outside the segments the plan integrates. There
  /// the nominal trajectory is taken as it is (its values, zero derivatives), which is
  /// exact and saves the integration.
  SimulationStatus run_from(const Vector<T>& x,
                            const std::vector<double>& replay,
                            const RunPlan& plan,
                            const Simulator<double>& nominal);

  /// Integrates at x from the initial state through every node as single shooting does
  /// (the node states of x are not used): the default guess of multiple shooting's node
  /// states. Fills breakpoint_states() up to breakpoints_reached().
  SimulationStatus propagate(const Vector<T>& x);
  /// Breakpoints whose states the last run computed (all, after a successful run).
  int breakpoints_reached() const { return breakpoints_reached_; }

  /// Augmented states of the last run at its breakpoints (column k: breakpoint k) and at
  /// its merged sample times (for run_from).
  const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>& breakpoint_states() const {
    return breakpoint_states_;
  }
  const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>& sample_states() const {
    return unique_states_;
  }

  /// The NLP objective (minimized: the negative for maximize problems).
  const T& objective() const { return objective_; }
  /// Augmented state i at the end of segment q (multiple shooting: an integral's
  /// accumulator holds segment q's part; the integrals are their sums).
  const T& segment_end(int i, int q) const { return segment_ends_(i, q); }
  /// The raw constraint values, in Transcription::raw_constraints() order.
  const Vector<T>& raw() const { return raw_; }
  /// The NLP constraint vector c (equalities first, then inequalities >= 0).
  void constraints(Vector<T>& c) const;
  /// Accepted step end times of the last adaptive run.
  const std::vector<double>& recorded_steps() const { return recorded_; }
  /// Right-hand-side evaluations of all runs so far.
  long rhs_evaluations() const { return rhs_evaluations_; }

  /// Augmented state at extra sample j of the last run.
  Vector<T> extra_state(int j) const { return extra_states_.col(j); }
  /// Control c of the last run at normalized time s.
  T control_value(int c, double s) const { return controls_[static_cast<std::size_t>(c)](s); }
  /// Absolute time of normalized time s in the last run.
  T time_at(double s) const { return a_ + h_ * s; }
  /// Path constraint p's function at normalized time s and augmented state y (last run).
  T path_value(int p, double s, const Eigen::Ref<const Vector<T>>& y);
  /// The initial and final time of the last run.
  const T& initial_time() const { return a_; }
  T final_time() const { return a_ + h_; }

 private:
  struct Request {
    double s;  // normalized sample time
    int slot;  // >= 0: fixed sample; -1-k: event k; kExtraBase + j: extra sample j
  };
  static constexpr int kExtraBase = 1 << 28;

  void unpack(const Vector<T>& x);
  void plan_samples(const std::vector<double>& extra_samples);
  SimulationStatus integrate(const std::vector<double>* replay,
                             const RunPlan& plan,
                             const Simulator<double>* nominal,
                             int num_segments);
  void take_nominal_segment(int q, const Simulator<double>& nominal, std::size_t& next_sample);
  SimulationStatus finish(const std::vector<double>& extra_samples);
  SimulationStatus check_events() const;
  // Throws the InvalidArgument for a resized dz or an entry the dynamics did not write.
  [[noreturn, gnu::cold, gnu::noinline]] void report_dynamics_output() const;
  void rhs(int segment, double s, const Vector<T>& y, Vector<T>& dy);
  void evaluate_outputs();

  const Transcription* transcription_;
  const Problem* problem_;
  ode::Integrator<T> integrator_;
  int num_states_;
  int num_augmented_;

  // The current run.
  std::vector<control::ControlFunction<T>> controls_;
  ModelVector<T> parameters_{"p"};
  T a_{0.0};
  T h_{1.0};
  Vector<T> y0_;
  Vector<T> y_;
  Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> node_states_;   // z at node q (column q)
  Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> segment_ends_;  // augmented, per segment
  std::vector<double> recorded_;  // accepted step ends of the last run, all segments
  int breakpoints_reached_ = 0;
  std::vector<T> event_s_;      // normalized event times
  std::vector<T> event_times_;  // absolute event times
  std::vector<ModelVector<T>> event_states_;
  Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> fixed_states_;  // per fixed sample
  Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> extra_states_;  // per extra sample
  std::vector<Request> requests_;
  std::vector<double> unique_s_;
  std::vector<int> request_unique_;  // unique sample index of each request
  Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> unique_states_;
  Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> breakpoint_states_;
  T objective_{0.0};
  Vector<T> raw_;
  long rhs_evaluations_ = 0;

  // Work vectors of the right-hand side (no allocation per call); bounds-checked, and dz is
  // filled with a marked NaN before each call so that an entry the model forgets is caught.
  T t_work_{0.0};
  ModelVector<T> z_work_{"z"}, u_work_{"u"}, dz_work_{"dz"};
};

extern template class Simulator<double>;
extern template class Simulator<GradientDual>;

}  // namespace tomp::ocp::detail
