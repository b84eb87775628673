// SPDX-License-Identifier: Apache-2.0
// The description of an optimal-control problem (OCP) for direct shooting:
//
//   minimize    ∫_a^b φ0(t, z, u, π) dt + ψ0(a, z(a), b, z(b), z(τ), π)
//   subject to  z' = φ(t, z, u, π),  boundary and interior conditions on the end points,
//               path constraints ξ(t, z, u, π) within bounds on [a, b],
//               bounds on the control knot values, the parameters and free initial states.
//
// Worked example — the brachistochrone of Kraft (1994), Section 4.1:
//
//     tomp::ocp::Problem problem;
//     problem.add_state("x", {.initial = 0.0, .final = 1.0});
//     problem.add_state("y", {.initial = 0.0});
//     problem.add_state("v", {.initial = 0.0});
//     problem.add_control("theta", {.lower = -2 * pi, .upper = 2 * pi, .knots = 21,
//                                   .order = tomp::control::Interpolation::kLinear});
//     auto tb = problem.add_parameter("tb", {.guess = 2.0, .lower = 0.0, .upper = 10.0});
//     problem.set_final_time(tb);
//     problem.set_dynamics([](const auto& t, const auto& z, const auto& u, const auto& p,
//                             auto& dz) {
//       using std::cos, std::sin;
//       dz[0] = z[2] * cos(u[0]); dz[1] = z[2] * sin(u[0]); dz[2] = sin(u[0]);
//     });
//     problem.set_mayer_cost([](const auto& end) { return end.parameter(0); });
//     auto solution = tomp::ocp::solve(problem, {});
//
// The model functions are written once, generic over the scalar; see model_functions.hpp.
// A Problem is a value: copy it to make variants (another grid, another start).
#pragma once

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "tomp/control.hpp"
#include "tomp/ocp/model_functions.hpp"

namespace tomp::ocp {

/// +∞, the absent bound.
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Scale value meaning "scale by the bound range" (ControlOptions::scale, ParameterOptions::scale).
inline constexpr double kAutoScale = 0.0;

/// Handle of a state (its index in z).
struct State {
  int index = -1;
};
/// Handle of a control (its index in u).
struct Control {
  int index = -1;
};
/// Handle of a design parameter (its index in π).
struct Parameter {
  int index = -1;
};
/// Handle of an interior event time τ (its index in Endpoints::event_times).
struct Event {
  int index = -1;
};

/// How a state is declared.
struct StateOptions {
  /// Fixed initial value z(a); when empty the initial value is free: an NLP variable
  /// with the guess and bounds below.
  std::optional<double> initial = std::nullopt;
  /// Guess of a free initial value.
  double initial_guess = 0.0;
  /// Bounds of a free initial value.
  double initial_lower = -kInfinity;
  double initial_upper = kInfinity;
  /// Fixed final value z(b): an equality condition. Empty: free at b.
  std::optional<double> final = std::nullopt;
  /// Path bounds lower <= z(t) <= upper, imposed on the communication grid.
  double lower = -kInfinity;
  double upper = kInfinity;
};

/// How a control is declared.
struct ControlOptions {
  /// Bounds on the knot values (for cubic splines the curve between knots may exceed
  /// them; see control/interpolation.hpp).
  double lower = -kInfinity;
  double upper = kInfinity;
  /// Guess: one value for every knot, unless guess_values is given.
  double guess = 0.0;
  /// Guess per NLP value (size num_values(grid, order)); empty: use guess.
  std::vector<double> guess_values = {};
  /// Number of equally spaced knots on [a, b] (>= 2); ignored when grid is given.
  int knots = 21;
  /// Knots in normalized time s = (t - a)/(b - a): strictly increasing from 0 to 1.
  std::vector<double> grid = {};
  /// Interpolation between knots.
  control::Interpolation order = control::Interpolation::kLinear;
  /// Scale of the knot values in the NLP: the optimizer sees value / scale. 1 (the
  /// default) leaves them as they are; kAutoScale uses the bound range when both bounds
  /// are finite. Scale variables of very different magnitudes (torques ~1e3 beside a
  /// final time ~1) to help SLSQP.
  double scale = 1.0;
};

/// How a design parameter is declared.
struct ParameterOptions {
  double guess = 0.0;         ///< starting value
  double lower = -kInfinity;  ///< lower bound
  double upper = kInfinity;   ///< upper bound
  /// Scale in the NLP (the optimizer sees value / scale); see ControlOptions::scale.
  double scale = 1.0;
};

/// Bounds of a constraint function g: g = equals, or lower <= g <= upper.
struct ConstraintBounds {
  std::optional<double> equals = std::nullopt;  ///< equality target
  double lower = -kInfinity;                    ///< lower bound (inequality)
  double upper = kInfinity;                     ///< upper bound (inequality)
  /// The NLP sees (g - bound) / scale; use it to balance constraints of different units.
  double scale = 1.0;
};

/// How a path constraint is imposed.
enum class PathMethod {
  /// At the points of its communication grid (Kraft 1994, the default).
  kPointwise,
  /// By the quadrature of its squared violation: an auxiliary state
  /// w' = max(0, lower - ξ)² + max(0, ξ - upper)², w(a) = 0, and the end condition
  /// w(b) <= SolveOptions::integral_tolerance (Kraft 1994, eqs. 2.16–2.18).
  kIntegral,
};

/// How a path constraint is declared.
struct PathOptions {
  double lower = -kInfinity;  ///< lower bound of ξ(t)
  double upper = kInfinity;   ///< upper bound of ξ(t)
  /// Communication grid size (equally spaced points on [a, b]); 0: the solve option.
  int points = 0;
  PathMethod method = PathMethod::kPointwise;  ///< pointwise or integral
  double scale = 1.0;                          ///< as ConstraintBounds::scale
};

/// A time of the problem: a fixed number, or a function of the parameters.
struct TimeDefinition {
  double value = 0.0;                           ///< the fixed time when function is empty
  ModelFunction<ParameterFunction> function{};  ///< the time as a function of π
  /// True when the time depends on the parameters.
  bool is_free() const { return static_cast<bool>(function); }
};

/// Description of a state (kept by Problem).
struct StateDefinition {
  std::string name;
  StateOptions options;
  /// Multiple shooting's guess of the state as a function of time t (Problem::set_state_guess);
  /// empty: a simulation of the control guess, else the line between the known initial and
  /// final values. Single shooting does not use it.
  std::function<double(double)> guess{};
  /// Multiple shooting's guess as values at equally spaced normalized times s = 0 … 1
  /// (linearly interpolated; at least 2), when `guess` is empty.
  std::vector<double> guess_values{};
};
/// Description of a control (kept by Problem).
struct ControlDefinition {
  std::string name;
  ControlOptions options;
  control::KnotGrid grid;  ///< the knot grid built from the options
};
/// Description of a parameter (kept by Problem).
struct ParameterDefinition {
  std::string name;
  ParameterOptions options;
};
/// A boundary, interior-point or final condition.
struct BoundaryDefinition {
  std::string name;
  ModelFunction<EndpointFunction> function;
  ConstraintBounds bounds;
};
/// A path constraint.
struct PathDefinition {
  std::string name;
  ModelFunction<PointFunction> function;
  PathOptions options;
};

/// An optimal-control problem, built by the add_* and set_* calls and checked by
/// validate(). Names must be unique among states, controls and parameters.
class Problem {
 public:
  /// Adds a state; states form z in the order they are added.
  State add_state(std::string name, StateOptions options = {});
  /// Adds a control with its own knot grid. Throws InvalidArgument for a bad grid.
  Control add_control(std::string name, ControlOptions options = {});
  /// Adds a design parameter; parameters form π in the order they are added.
  Parameter add_parameter(std::string name, ParameterOptions options = {});
  /// Adds an interior event time τ, fixed (in absolute time, inside [a, b]).
  Event add_event(double time);
  /// Adds an interior event time τ(π), given as a function of the parameters.
  template <ParameterCallable F>
  Event add_event(F time) {
    events_.push_back(
        {.value = 0.0, .function = detail::erase<ParameterFunction>(std::move(time))});
    return Event{static_cast<int>(events_.size()) - 1};
  }

  /// Sets a fixed initial time a (default 0).
  void set_initial_time(double a) { initial_time_ = {.value = a}; }
  /// Makes the initial time a parameter.
  void set_initial_time(Parameter p);
  /// Sets the initial time as a function of the parameters.
  template <ParameterCallable F>
  void set_initial_time(F a) {
    initial_time_ = {.value = 0.0, .function = detail::erase<ParameterFunction>(std::move(a))};
  }
  /// Sets a fixed final time b (default 1).
  void set_final_time(double b) { final_time_ = {.value = b}; }
  /// Makes the final time a parameter (free final time).
  void set_final_time(Parameter p);
  /// Sets the final time as a function of the parameters.
  template <ParameterCallable F>
  void set_final_time(F b) {
    final_time_ = {.value = 0.0, .function = detail::erase<ParameterFunction>(std::move(b))};
  }

  /// Sets the state equations z' = φ(t, z, u, π).
  template <DynamicsCallable F>
  void set_dynamics(F dynamics) {
    dynamics_ = detail::erase<DynamicsFunction>(std::move(dynamics));
  }
  /// Sets the Lagrange integrand φ0 of the cost ∫ φ0 dt.
  template <PointCallable F>
  void set_lagrange_cost(F integrand) {
    lagrange_ = detail::erase<PointFunction>(std::move(integrand));
  }
  /// Sets the Mayer cost ψ0 of the end points.
  template <EndpointCallable F>
  void set_mayer_cost(F cost) {
    mayer_ = detail::erase<EndpointFunction>(std::move(cost));
  }
  /// Maximize instead of minimize (the reported objective keeps the stated sign).
  void set_maximize(bool maximize) { maximize_ = maximize; }

  /// Adds a boundary, interior-point or final condition g(end points) within bounds.
  template <EndpointCallable F>
  void add_boundary_constraint(std::string name, F g, ConstraintBounds bounds) {
    boundary_.push_back({std::move(name), detail::erase<EndpointFunction>(std::move(g)), bounds});
  }
  /// Adds a path constraint lower <= ξ(t, z, u, π) <= upper.
  template <PointCallable F>
  void add_path_constraint(std::string name, F xi, PathOptions options) {
    path_.push_back({std::move(name), detail::erase<PointFunction>(std::move(xi)), options});
  }

  /// Checks the problem; throws InvalidArgument listing every problem found.
  void validate() const;

  /// True when every model function accepts dual numbers (exact gradients possible).
  bool differentiable() const;

  const std::vector<StateDefinition>& states() const { return states_; }
  const std::vector<ControlDefinition>& controls() const { return controls_; }
  const std::vector<ParameterDefinition>& parameters() const { return parameters_; }
  const std::vector<TimeDefinition>& events() const { return events_; }
  const std::vector<BoundaryDefinition>& boundary_constraints() const { return boundary_; }
  const std::vector<PathDefinition>& path_constraints() const { return path_; }
  const TimeDefinition& initial_time() const { return initial_time_; }
  const TimeDefinition& final_time() const { return final_time_; }
  const ModelFunction<DynamicsFunction>& dynamics() const { return dynamics_; }
  const ModelFunction<PointFunction>& lagrange_cost() const { return lagrange_; }
  const ModelFunction<EndpointFunction>& mayer_cost() const { return mayer_; }
  bool maximize() const { return maximize_; }

  /// Replaces the guess of control c (size num_values of its grid and order).
  void set_control_guess(Control c, std::vector<double> values);
  /// Replaces the guess of parameter p.
  void set_parameter_guess(Parameter p, double value);
  /// Replaces the guess of a free initial state.
  void set_initial_guess(State s, double value);
  /// Guesses state s as `value` at every node of multiple shooting.
  void set_state_guess(State s, double value);
  /// Guesses state s as guess(t) at the nodes of multiple shooting, t the node's time under
  /// the guessed initial and final times.
  void set_state_guess(State s, std::function<double(double)> guess);
  /// Guesses state s by values at equally spaced normalized times s = 0 … 1 (at least 2),
  /// linearly interpolated at the nodes of multiple shooting.
  void set_state_guess(State s, std::vector<double> values);
  /// Replaces the knot grid of control c (keeping its options otherwise); the guess is
  /// reset to the options' scalar guess unless guess_values fit the new grid.
  void set_control_grid(Control c, control::KnotGrid grid);

 private:
  void check_new_name(const std::string& name) const;

  std::vector<StateDefinition> states_;
  std::vector<ControlDefinition> controls_;
  std::vector<ParameterDefinition> parameters_;
  std::vector<TimeDefinition> events_;
  std::vector<BoundaryDefinition> boundary_;
  std::vector<PathDefinition> path_;
  TimeDefinition initial_time_{.value = 0.0};
  TimeDefinition final_time_{.value = 1.0};
  ModelFunction<DynamicsFunction> dynamics_;
  ModelFunction<PointFunction> lagrange_;
  ModelFunction<EndpointFunction> mayer_;
  bool maximize_ = false;
};

}  // namespace tomp::ocp
