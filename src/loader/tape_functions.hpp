// SPDX-License-Identifier: Apache-2.0
// Compiled tapes as the model functions of an ocp::Problem: functors generic over the
// scalar, so that registering them (Problem::set_dynamics, ...) instantiates them for double
// and for the gradient dual number exactly like a user's C++ lambda. They share the
// immutable tape; evaluation works in the tape's per-thread registers.
#pragma once

#include <memory>

#include "file_scope.hpp"
#include "tomp/model/tape.hpp"
#include "tomp/ocp/model_functions.hpp"

namespace tomp::loader::detail {

/// The inputs (t, z, u, π) of a point tape, in that order: the loader of Tape::evaluate.
template <class T>
auto point_inputs(const T& t,
                  const ocp::Vector<T>& z,
                  const ocp::Vector<T>& u,
                  const ocp::Vector<T>& p,
                  int num_states,
                  int num_controls) {
  return [&t, &z, &u, &p, nz = num_states, nu = num_controls](int i) -> const T& {
    if (i == 0) return t;
    if (i <= nz) return z[i - 1];
    if (i <= nz + nu) return u[i - 1 - nz];
    return p[i - 1 - nz - nu];
  };
}

/// z' = φ(t, z, u, π) from a tape with inputs (t, z, u, π) and one output per state.
struct DynamicsTape {
  std::shared_ptr<const model::Tape> tape;
  int num_states = 0;
  int num_controls = 0;

  template <class T>
  void operator()(const T& t,
                  const ocp::Vector<T>& z,
                  const ocp::Vector<T>& u,
                  const ocp::Vector<T>& p,
                  ocp::Vector<T>& dz) const {
    tape->evaluate<T>(point_inputs(t, z, u, p, num_states, num_controls), dz.data());
  }
};

/// A scalar ξ(t, z, u, π) (Lagrange integrand, path constraint) from a one-output tape.
struct PointTape {
  std::shared_ptr<const model::Tape> tape;
  int num_states = 0;
  int num_controls = 0;

  template <class T>
  T operator()(const T& t,
               const ocp::Vector<T>& z,
               const ocp::Vector<T>& u,
               const ocp::Vector<T>& p) const {
    T result;
    tape->evaluate<T>(point_inputs(t, z, u, p, num_states, num_controls), &result);
    return result;
  }
};

/// A scalar of the end points (Mayer term, boundary condition); inputs as EndpointLayout.
struct EndpointTape {
  std::shared_ptr<const model::Tape> tape;
  EndpointLayout layout;

  template <class T>
  T operator()(const ocp::Endpoints<T>& end) const {
    const int nz = layout.num_states;
    const int base = layout.event_base();
    T result;
    tape->evaluate<T>(
        [&](int i) -> const T& {
          if (i == 0) return end.initial_time;
          if (i == 1) return end.final_time;
          if (i < 2 + nz) return end.initial_states[i - 2];
          if (i < 2 + 2 * nz) return end.final_states[i - 2 - nz];
          if (i < base) return end.parameters[i - 2 - 2 * nz];
          const int k = (i - base) / (1 + nz);
          const int r = (i - base) % (1 + nz);
          if (r == 0) return end.event_times[static_cast<std::size_t>(k)];
          return end.event_states[static_cast<std::size_t>(k)][r - 1];
        },
        &result);
    return result;
  }
};

/// A time as a function of the parameters, from a one-output tape with inputs π.
struct ParameterTape {
  std::shared_ptr<const model::Tape> tape;

  template <class T>
  T operator()(const ocp::Vector<T>& p) const {
    T result;
    tape->evaluate<T>([&](int i) -> const T& { return p[i]; }, &result);
    return result;
  }
};

}  // namespace tomp::loader::detail
