// SPDX-License-Identifier: Apache-2.0
// The scalar customization point shared by every generic numerical code in tomp.
// value_of(x) is the real (value) part of a scalar: x itself for double, the value of a
// dual number for tomp::ad::Dual. Generic code (the integrators' error control, the
// interpolation's interval search) decides with value_of(x) only, so that running it on
// dual numbers takes exactly the same decisions as running it on doubles.
// Call it unqualified after `using tomp::ad::value_of;` so argument-dependent lookup
// finds the overloads of other scalar types.
//
// This header also gives the elementary functions of the expression language for double
// under their names in namespace tomp (tomp::sin, tomp::sign, tomp::select, ...), so that
// model code written once, generic over the scalar, compiles for double and for the dual
// numbers of tomp/ad/dual.hpp with the same unqualified or tomp::-qualified calls.
#pragma once

#include <cmath>

namespace tomp::ad {

/// The value part of a plain floating-point number: the number itself.
constexpr double value_of(double x) noexcept { return x; }

/// Sets the value part of x to `value`: a dual number keeps its derivatives (set_value), any
/// other scalar becomes `value`. For markers that are checked by value_of only, where
/// rewriting a whole dual (17 doubles for a Dual<16>) would be wasted work.
template <class T>
constexpr void set_value_of(T& x, double value) noexcept {
  if constexpr (requires { x.set_value(value); }) {
    x.set_value(value);
  } else {
    x = T(value);
  }
}

}  // namespace tomp::ad

namespace tomp {

// The standard functions for double, under their names in namespace tomp. They are the
// same entities as std::sin etc., so `using namespace tomp;` never makes a call ambiguous
// with the C library's ::sin.
using std::abs;
using std::acos;
using std::asin;
using std::atan;
using std::atan2;
using std::cos;
using std::cosh;
using std::exp;
using std::hypot;
using std::isfinite;
using std::isinf;
using std::isnan;
using std::log;
using std::log10;
using std::pow;
using std::sin;
using std::sinh;
using std::sqrt;
using std::tan;
using std::tanh;

/// The sign of x: +1 for x > 0, -1 for x < 0, 0 for x == 0 (either zero); NaN for NaN.
constexpr double sign(double x) noexcept {
  if (x > 0.0) return 1.0;
  if (x < 0.0) return -1.0;
  return x == 0.0 ? 0.0 : x;
}

/// The smaller of a and b; a on a tie (a == b); NaN if either is NaN.
constexpr double min(double a, double b) noexcept { return (a <= b || a != a) ? a : b; }

/// The larger of a and b; a on a tie (a == b); NaN if either is NaN.
constexpr double max(double a, double b) noexcept { return (a >= b || a != a) ? a : b; }

/// The conditional of the expression language, if(c, a, b): a where c > 0, else b
/// (also when c is NaN).
constexpr double select(double c, double a, double b) noexcept { return c > 0.0 ? a : b; }

}  // namespace tomp
