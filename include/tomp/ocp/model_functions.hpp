// SPDX-License-Identifier: Apache-2.0
// The type-erased user functions of an optimal-control problem. The user writes each
// model function once, generic over the scalar (a generic lambda or a functor with a
// templated call operator); registering it instantiates it for double (values) and for
// the gradient dual number (exact derivatives) and stores both behind std::function, so
// the simulator is compiled once, in src/. A function that only accepts double (a
// black-box simulator) is stored for double only; its problem then uses finite
// differences.
#pragma once

#include <Eigen/Core>
#include <concepts>
#include <functional>
#include <span>
#include <string>

#include "tomp/ad.hpp"

namespace tomp::ocp {

/// Number of derivative directions carried by one gradient pass: exact gradients of an
/// NLP with n variables take ceil(n / kGradientDirections) dual integrations.
inline constexpr int kGradientDirections = 16;

/// The dual number type the exact-gradient simulator runs on.
using GradientDual = ad::Dual<kGradientDirections>;

/// A column vector of scalars T (double or GradientDual).
template <class T>
using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;

namespace detail {

/// Throws InvalidArgument "<name>[<index>] is out of range: <name> has <size> entries".
[[noreturn]] void throw_out_of_range(const char* name, Eigen::Index index, Eigen::Index size);
/// Throws InvalidArgument for an Endpoints accessor, e.g. "end.final(3): state 3 does not
/// exist (the problem has 1 state(s))".
[[noreturn]] void throw_endpoint_access(const std::string& call,
                                        const char* what,
                                        Eigen::Index index,
                                        Eigen::Index size);

}  // namespace detail

/// The vectors a model function receives (z, u, p, dz, and the vectors of Endpoints): an
/// Eigen column vector whose element access v[i] and v(i) is bounds-checked, so that a model
/// that reads or writes past the end throws InvalidArgument naming the vector and the index
/// (the simulator adds the function's name) instead of corrupting memory. It is a Vector<T>:
/// a model function may take `const Vector<T>&` (or `Eigen::VectorXd&`) and use every Eigen
/// operation; element access through the base type is then unchecked.
template <class T>
class ModelVector : public Vector<T> {
 public:
  using Base = Vector<T>;

  /// An empty vector called "vector" in messages.
  ModelVector() = default;
  /// A vector of the given size, called name in messages (name must outlive the vector).
  explicit ModelVector(const char* name, Eigen::Index size = 0) : Base(size), name_(name) {}
  ModelVector(const ModelVector&) = default;
  ModelVector(ModelVector&&) noexcept = default;
  ModelVector& operator=(const ModelVector&) = default;
  ModelVector& operator=(ModelVector&&) noexcept = default;
  ~ModelVector() = default;
  /// Assigns any Eigen expression (the name is kept).
  template <class Derived>
  ModelVector& operator=(const Eigen::MatrixBase<Derived>& other) {
    Base::operator=(other);
    return *this;
  }

  /// Element i; throws InvalidArgument unless 0 <= i < size().
  T& operator[](Eigen::Index i) {
    check(i);
    return Base::coeffRef(i);
  }
  /// Element i; throws InvalidArgument unless 0 <= i < size().
  const T& operator[](Eigen::Index i) const {
    check(i);
    return Base::coeffRef(i);
  }
  /// Element i; throws InvalidArgument unless 0 <= i < size().
  T& operator()(Eigen::Index i) { return (*this)[i]; }
  /// Element i; throws InvalidArgument unless 0 <= i < size().
  const T& operator()(Eigen::Index i) const { return (*this)[i]; }

  /// The name used in messages ("z", "u", "p", "dz", ...).
  const char* name() const { return name_; }

 private:
  void check(Eigen::Index i) const {
    if (i < 0 || i >= this->size()) detail::throw_out_of_range(name_, i, this->size());
  }

  const char* name_ = "vector";
};

/// The values a boundary, interior-point or Mayer-cost function may use: the initial and
/// final times and states, the design parameters, and the states at the problem's event
/// (interior) times, all of scalar type T. The accessors check their indices and throw
/// InvalidArgument naming the access, e.g. "event(0, 0): the problem has 0 event(s)".
template <class T>
struct Endpoints {
  T initial_time;                                ///< a
  T final_time;                                  ///< b
  const ModelVector<T>& initial_states;          ///< z(a)
  const ModelVector<T>& final_states;            ///< z(b)
  const ModelVector<T>& parameters;              ///< π
  std::span<const T> event_times;                ///< τ_k, in the order the events were added
  std::span<const ModelVector<T>> event_states;  ///< z(τ_k)

  /// Parameter i.
  const T& parameter(int i) const {
    if (i < 0 || i >= parameters.size()) {
      detail::throw_endpoint_access(
          "parameter(" + std::to_string(i) + ")", "parameter", i, parameters.size());
    }
    return parameters.coeffRef(i);
  }
  /// State i at the initial time.
  const T& initial(int i) const {
    if (i < 0 || i >= initial_states.size()) {
      detail::throw_endpoint_access(
          "initial(" + std::to_string(i) + ")", "state", i, initial_states.size());
    }
    return initial_states.coeffRef(i);
  }
  /// State i at the final time.
  const T& final(int i) const {
    if (i < 0 || i >= final_states.size()) {
      detail::throw_endpoint_access(
          "final(" + std::to_string(i) + ")", "state", i, final_states.size());
    }
    return final_states.coeffRef(i);
  }
  /// State i at event k.
  const T& event(int k, int i) const {
    const auto num_events = static_cast<Eigen::Index>(event_states.size());
    if (k < 0 || k >= num_events) {
      detail::throw_endpoint_access(
          "event(" + std::to_string(k) + ", " + std::to_string(i) + ")", "event", k, num_events);
    }
    const auto& states = event_states[static_cast<std::size_t>(k)];
    if (i < 0 || i >= states.size()) {
      detail::throw_endpoint_access(
          "event(" + std::to_string(k) + ", " + std::to_string(i) + ")", "state", i, states.size());
    }
    return states.coeffRef(i);
  }
  /// Time of event k.
  const T& event_time(int k) const {
    const auto num_events = static_cast<Eigen::Index>(event_times.size());
    if (k < 0 || k >= num_events) {
      detail::throw_endpoint_access(
          "event_time(" + std::to_string(k) + ")", "event", k, num_events);
    }
    return event_times[static_cast<std::size_t>(k)];
  }
};

/// Right-hand side z' = φ(t, z, u, π): writes every entry of dz (size = number of states) and
/// keeps its size; an entry left unwritten or a resized dz is an InvalidArgument naming it.
template <class T>
using DynamicsFunction = std::function<void(const T& t,
                                            const ModelVector<T>& z,
                                            const ModelVector<T>& u,
                                            const ModelVector<T>& p,
                                            ModelVector<T>& dz)>;

/// A scalar function of (t, z, u, π): a Lagrange integrand or a path constraint ξ.
template <class T>
using PointFunction = std::function<T(
    const T& t, const ModelVector<T>& z, const ModelVector<T>& u, const ModelVector<T>& p)>;

/// A scalar function of the end points: Mayer cost, boundary or interior condition.
template <class T>
using EndpointFunction = std::function<T(const Endpoints<T>& end)>;

/// A scalar function of the parameters: a free initial, final or event time.
template <class T>
using ParameterFunction = std::function<T(const ModelVector<T>& p)>;

/// A model function stored for double and, where the callable accepts it, for the
/// gradient dual number.
template <template <class> class Signature>
struct ModelFunction {
  Signature<double> real;        ///< evaluation on double
  Signature<GradientDual> dual;  ///< evaluation on dual numbers; empty for black boxes

  /// True when a function was set.
  explicit operator bool() const { return static_cast<bool>(real); }
  /// True when the function can be differentiated exactly.
  bool differentiable() const { return static_cast<bool>(dual); }

  /// The stored function for scalar T.
  template <class T>
  const Signature<T>& get() const {
    if constexpr (std::same_as<T, double>) {
      return real;
    } else {
      return dual;
    }
  }
};

namespace detail {

/// Stores callable f for double, and for GradientDual when f accepts dual arguments.
template <template <class> class Signature, class F>
ModelFunction<Signature> erase(F f) {
  ModelFunction<Signature> result;
  if constexpr (std::is_constructible_v<Signature<GradientDual>, F>) {
    result.dual = Signature<GradientDual>(f);
  }
  result.real = Signature<double>(std::move(f));
  return result;
}

}  // namespace detail

/// A callable usable as dynamics for doubles (and, if generic, for dual numbers).
template <class F>
concept DynamicsCallable = std::is_constructible_v<DynamicsFunction<double>, F>;
/// A callable usable as Lagrange integrand or path constraint.
template <class F>
concept PointCallable = std::is_constructible_v<PointFunction<double>, F>;
/// A callable usable as Mayer cost or boundary condition.
template <class F>
concept EndpointCallable = std::is_constructible_v<EndpointFunction<double>, F>;
/// A callable mapping parameters to a time.
template <class F>
concept ParameterCallable = std::is_constructible_v<ParameterFunction<double>, F>;

}  // namespace tomp::ocp
