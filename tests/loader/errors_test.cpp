// SPDX-License-Identifier: Apache-2.0
// Golden tests of the loader's input errors: the exact message of every error a problem file
// can produce (file, key, and for expressions the column and the text), so that a change of
// wording is a deliberate change of this file.
#include <gtest/gtest.h>

#include <string>
#include <tomp/loader/problem_file.hpp>
#include <vector>

namespace {

std::string error_of(const std::string& text, std::vector<tomp::loader::Override> overrides = {}) {
  try {
    tomp::loader::parse_problem_file(text, "t.toml", overrides);
  } catch (const tomp::Error& error) {
    return error.what();
  }
  return "no error";
}

TEST(LoaderErrors, UnknownNameInDynamics) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "uu*2"
[objective]
lagrange = "u^2"
)toml"),
            R"msg(t.toml: dynamics.x: unknown name 'uu' at column 1 in "uu*2")msg");
}

TEST(LoaderErrors, UnknownFunction) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "sinn(u)"
[objective]
lagrange = "u^2"
)toml"),
            R"msg(t.toml: dynamics.x: unknown function 'sinn' at column 1 in "sinn(u)")msg");
}

TEST(LoaderErrors, WrongArity) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "atan2(u)"
[objective]
lagrange = "u^2"
)toml"),
      R"msg(t.toml: dynamics.x: 'atan2' takes 2 arguments, got 1 at column 1 in "atan2(u)")msg");
}

TEST(LoaderErrors, SyntaxError) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u +"
[objective]
lagrange = "u^2"
)toml"),
            R"msg(t.toml: dynamics.x: unexpected end of expression at column 4 in "u +")msg");
}

TEST(LoaderErrors, StateInConstant) {
  EXPECT_EQ(
      error_of(R"toml([constants]
c = "2*x"
[time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
      R"msg(t.toml: constants.c: state 'x' is not allowed in a constant expression at column 3 in "2*x")msg");
}

TEST(LoaderErrors, TInConstant) {
  EXPECT_EQ(
      error_of(R"toml([constants]
c = "2*t"
[time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
      R"msg(t.toml: constants.c: time 't' is not allowed in a constant expression at column 3 in "2*t")msg");
}

TEST(LoaderErrors, CyclicConstants) {
  EXPECT_EQ(
      error_of(R"toml([constants]
a = "b + 1"
b = "2*a"
[time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
      R"msg(t.toml: constants.b: cyclic definition: a -> b -> a (in 'b', used by constants.a) at column 3 in "2*a")msg");
}

TEST(LoaderErrors, TInMayer) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
mayer = "t"
)toml"),
      R"msg(t.toml: objective.mayer: time 't' is not allowed in the Mayer term at column 1 in "t")msg");
}

TEST(LoaderErrors, BareStateInMayer) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
mayer = "x"
)toml"),
      R"msg(t.toml: objective.mayer: state 'x' is not allowed bare in the Mayer term: write initial(x), final(x) or at(x, time) at column 1 in "x")msg");
}

TEST(LoaderErrors, ControlInMayer) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
mayer = "final(x) + u"
)toml"),
      R"msg(t.toml: objective.mayer: control 'u' is not allowed in the Mayer term at column 12 in "final(x) + u")msg");
}

TEST(LoaderErrors, ControlInBoundary) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[[boundary]]
at = "final"
expr = "x + u"
equals = 0
)toml"),
      R"msg(t.toml: boundary[1].expr: control 'u' is not allowed in a boundary condition at column 5 in "x + u")msg");
}

TEST(LoaderErrors, StateInTime) {
  EXPECT_EQ(error_of(R"toml([time]
final = "x"
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
            R"msg(t.toml: time.final: state 'x' is not allowed in a time at column 1 in "x")msg");
}

TEST(LoaderErrors, ControlInEventTime) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
mayer = "at(x, u)"
)toml"),
      R"msg(t.toml: objective.mayer: control 'u' is not allowed in an event time at column 7 in "at(x, u)")msg");
}

TEST(LoaderErrors, InitialInDynamics) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "initial(x)"
[objective]
lagrange = "u^2"
)toml"),
      R"msg(t.toml: dynamics.x: initial() is not allowed in the dynamics (only in the Mayer term and in boundary conditions) at column 1 in "initial(x)")msg");
}

TEST(LoaderErrors, InitialOfANonState) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
mayer = "initial(p)"
)toml"),
      R"msg(t.toml: objective.mayer: the first argument of initial() must be the name of a state: write initial(state) at column 9 in "initial(p)")msg");
}

TEST(LoaderErrors, AtArity) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
mayer = "at(x)"
)toml"),
      R"msg(t.toml: objective.mayer: 'at' takes 2 arguments, got 1: write at(state, time) at column 1 in "at(x)")msg");
}

TEST(LoaderErrors, CyclicDefinitions) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[definitions]
a = "b*2"
b = "a + x"
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
      R"msg(t.toml: definitions.b: cyclic definition: a -> b -> a (in 'b', used by definitions.a) at column 1 in "a + x")msg");
}

TEST(LoaderErrors, UnknownNameInUnusedDefinition) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[definitions]
a = "q*2"
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
            R"msg(t.toml: definitions.a: unknown name 'q' at column 1 in "q*2")msg");
}

TEST(LoaderErrors, DefinitionUsingControlInMayer) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[definitions]
d = "u*2"
[dynamics]
x = "u"
[objective]
mayer = "d"
)toml"),
      R"msg(t.toml: definitions.d: control 'u' is not allowed in the Mayer term (in 'd', used by objective.mayer) at column 1 in "u*2")msg");
}

TEST(LoaderErrors, StateWithoutDynamics) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
y = { initial = 1.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
            R"msg(t.toml: dynamics: no equation for state 'y')msg");
}

TEST(LoaderErrors, DynamicsForUnknownState) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
z = "1"
[objective]
lagrange = "u^2"
)toml"),
            R"msg(t.toml: dynamics.z: 'z' is not a state)msg");
}

TEST(LoaderErrors, DynamicsForAControl) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
u = "1"
[objective]
lagrange = "u^2"
)toml"),
            R"msg(t.toml: dynamics.u: 'u' is a control, not a state)msg");
}

TEST(LoaderErrors, UnknownTopLevelTable) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[extra]
a = 1
)toml"),
      R"msg(t.toml: extra: unknown table or key (expected one of: title, constants, options, reference, time, states, controls, parameters, definitions, dynamics, objective, boundary, path))msg");
}

TEST(LoaderErrors, UnknownKeyInAState) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0, fnal = 1.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
      R"msg(t.toml: states.x: unknown key 'fnal' (expected one of: initial, final, lower, upper, guess, initial_lower, initial_upper))msg");
}

TEST(LoaderErrors, WrongTypeOfABound) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0, lower = true }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
      R"msg(t.toml: states.x.lower: expected a number or an expression of constants, got a boolean)msg");
}

TEST(LoaderErrors, ExpressionOfABound) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0, lower = "2*q" }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
            R"msg(t.toml: states.x.lower: unknown name 'q' at column 3 in "2*q")msg");
}

TEST(LoaderErrors, MissingInitial) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { final = 1.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
      R"msg(t.toml: states.x: missing key 'initial' (a number, or "free" for an unknown initial value))msg");
}

TEST(LoaderErrors, GuessOfAFixedInitial) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0, guess = 1 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
      R"msg(t.toml: states.x.guess: only a free initial value (initial = "free") takes a guess or initial bounds)msg");
}

TEST(LoaderErrors, UnknownOrder) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { order = "quadratic" }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
      R"msg(t.toml: controls.u.order: unknown order "quadratic" (expected "constant", "linear" or "cubic"))msg");
}

TEST(LoaderErrors, KnotsAndGrid) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { knots = 5, grid = [0, 1] }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
            R"msg(t.toml: controls.u.grid: give either knots or grid, not both)msg");
}

TEST(LoaderErrors, TooFewKnots) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { knots = 1 }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
            R"msg(t.toml: controls.u.knots: must be at least 2, got 1)msg");
}

TEST(LoaderErrors, BadGrid) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { grid = [0, 0.7, 0.5, 1] }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
      R"msg(t.toml: controls.u: control 'u': control grid: point 2 (0.5) is not greater than point 1 (0.7); points must be strictly increasing)msg");
}

TEST(LoaderErrors, GuessListSize) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { knots = 3, guess = [1, 2] }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
      R"msg(t.toml: controls.u.guess: 2 values, expected 3 (3 knots, linear: one per knot))msg");
}

TEST(LoaderErrors, DuplicateName) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
x = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
            R"msg(t.toml: parameters.x: 'x' is already declared as a state)msg");
}

TEST(LoaderErrors, ReservedName) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
sin = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
            R"msg(t.toml: parameters.sin: 'sin' is a reserved name)msg");
}

TEST(LoaderErrors, TAsAName) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
t = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
            R"msg(t.toml: parameters.t: 't' is a reserved name)msg");
}

TEST(LoaderErrors, MissingTime) {
  EXPECT_EQ(error_of(R"toml([states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
            R"msg(t.toml: time: missing table [time] (initial and final time))msg");
}

TEST(LoaderErrors, MissingFinalTime) {
  EXPECT_EQ(error_of(R"toml([time]
initial = 0.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
            R"msg(t.toml: time: missing key 'final' (the final time))msg");
}

TEST(LoaderErrors, NoObjective) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
sense = "maximize"
)toml"),
            R"msg(t.toml: objective: needs 'mayer' or 'lagrange' (or both))msg");
}

TEST(LoaderErrors, UnknownSense) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
sense = "max"
)toml"),
      R"msg(t.toml: objective.sense: unknown sense "max" (expected "minimize" or "maximize"))msg");
}

TEST(LoaderErrors, BoundaryWithoutBound) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[[boundary]]
at = "final"
expr = "x"
)toml"),
            R"msg(t.toml: boundary[1]: needs equals, lower or upper)msg");
}

TEST(LoaderErrors, BoundaryWithEqualsAndLower) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[[boundary]]
at = "final"
expr = "x"
equals = 1
lower = 0
)toml"),
            R"msg(t.toml: boundary[1]: give either equals or lower/upper, not both)msg");
}

TEST(LoaderErrors, BoundaryWithoutAt) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[[boundary]]
expr = "x"
equals = 1
)toml"),
            R"msg(t.toml: boundary[1]: missing key 'at' ("initial", "final" or a time))msg");
}

TEST(LoaderErrors, PathWithEquals) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[[path]]
expr = "x"
equals = 1
)toml"),
      R"msg(t.toml: path[1]: unknown key 'equals' (expected one of: expr, lower, upper, points, method, scale, name))msg");
}

TEST(LoaderErrors, PathUnknownMethod) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[[path]]
expr = "x"
lower = 0
method = "quadrature"
)toml"),
      R"msg(t.toml: path[1].method: unknown method "quadrature" (expected "pointwise" or "integral"))msg");
}

TEST(LoaderErrors, PathPoints) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[[path]]
expr = "x"
lower = 0
points = 1
)toml"),
            R"msg(t.toml: path[1].points: must be at least 2, got 1)msg");
}

TEST(LoaderErrors, UnknownOption) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[options]
tolerence = 1e-6
)toml"),
            R"msg(t.toml: options.tolerence: unknown option 'tolerence')msg");
}

TEST(LoaderErrors, OptionWrongType) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[options]
max_iterations = "many"
)toml"),
            R"msg(t.toml: options.max_iterations: expected an integer, got a string)msg");
}

TEST(LoaderErrors, OptionFloatForInteger) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[options]
max_iterations = 10.5
)toml"),
            R"msg(t.toml: options.max_iterations: expected an integer, got a number)msg");
}

TEST(LoaderErrors, OptionOutOfRange) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[options]
tolerance = -1.0
)toml"),
            R"msg(t.toml: options.tolerance: must be positive, got -1)msg");
}

TEST(LoaderErrors, OptionOutOfRangeInt) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[options]
communication_points = 1
)toml"),
            R"msg(t.toml: options.communication_points: must be at least 2, got 1)msg");
}

TEST(LoaderErrors, UnknownIntegrator) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[options]
integrator = "euler"
)toml"),
      R"msg(t.toml: options.integrator: unknown integrator "euler" (expected "rkf45", "dopri5", "dop853" or "rk4"))msg");
}

TEST(LoaderErrors, UnknownGradients) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[options]
gradients = "magic"
)toml"),
      R"msg(t.toml: options.gradients: unknown gradient method "magic" (expected "exact", "forward" or "central"))msg");
}

TEST(LoaderErrors, StartsOutOfRange) {
  const std::string file = R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[options]
)toml";
  EXPECT_EQ(error_of(file + "starts = 0\n"), "t.toml: options.starts: must be at least 1, got 0");
  EXPECT_EQ(error_of(file + "starts = 10001\n"),
            "t.toml: options.starts: 10001 exceeds the limit of 10000 (each start is a whole "
            "solve)");
}

TEST(LoaderErrors, StartsInAnNlpFile) {
  EXPECT_EQ(error_of(R"toml([variables]
x = { guess = 1.0 }
[objective]
minimize = "x^2"
[options]
starts = 4
)toml"),
            "t.toml: options.starts: option 'starts' does not apply to NLP files");
}

TEST(LoaderErrors, UnknownTranscription) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[options]
transcription = "collocation"
)toml"),
      R"msg(t.toml: options.transcription: unknown transcription "collocation" (expected "single" or "multiple"))msg");
}

TEST(LoaderErrors, StateGuessListTooShort) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0, guess = [1.0] }
[controls]
u = { }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
      R"msg(t.toml: states.x.guess: 1 values; a list guess needs at least 2 (equally spaced from the initial to the final time))msg");
}

TEST(LoaderErrors, UnknownNlpSolver) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[options]
nlp_solver = "snopt"
)toml"),
      R"msg(t.toml: options.nlp_solver: unknown NLP solver "snopt" (expected "slsqp" or "ipopt"))msg");
}

TEST(LoaderErrors, NlpOnlyOption) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[options]
max_line_search_trials = 3
)toml"),
      R"msg(t.toml: options.max_line_search_trials: option 'max_line_search_trials' does not apply to optimal-control files)msg");
}

TEST(LoaderErrors, TomlSyntax) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[options
)toml"),
      R"msg(t.toml:13:9: TOML syntax error: Error while parsing table header: expected ']', saw '\n')msg");
}

TEST(LoaderErrors, LowerUpper) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0, lower = 2, upper = 1 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
            R"msg(t.toml: invalid optimal-control problem:
  - parameter 'p': lower bound 2 > upper bound 1)msg");
}

TEST(LoaderErrors, FinalBeforeInitial) {
  EXPECT_EQ(error_of(R"toml([time]
initial = 2.0
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
            R"msg(t.toml: invalid optimal-control problem:
  - final time 1 must exceed initial time 2)msg");
}

TEST(LoaderErrors, NeitherKind) {
  EXPECT_EQ(
      error_of(R"toml(title = "nothing"
)toml"),
      R"msg(t.toml: neither [variables] (a static NLP) nor [time], [states] and [dynamics] (an optimal-control problem))msg");
}

TEST(LoaderErrors, BothKinds) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[variables]
q = { }
)toml"),
      R"msg(t.toml: variables: a file is either an NLP ([variables]) or an optimal-control problem ([time], [states], [dynamics]), not both)msg");
}

TEST(LoaderErrors, TitleNotAString) {
  EXPECT_EQ(error_of(R"toml(title = 3
[time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
)toml"),
            R"msg(t.toml: title: expected a string, got an integer)msg");
}

TEST(LoaderErrors, ReferenceWithoutObjective) {
  EXPECT_EQ(error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[reference]
tolerance = 1
)toml"),
            R"msg(t.toml: reference: missing key 'objective')msg");
}

TEST(LoaderErrors, ReferenceUnknownKey) {
  EXPECT_EQ(
      error_of(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[controls]
u = { }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "u"
[objective]
lagrange = "u^2"
[reference]
objective = 1
value = 2
)toml"),
      R"msg(t.toml: reference: unknown key 'value' (expected one of: objective, tolerance, note))msg");
}

TEST(LoaderErrors, NlpUnknownName) {
  EXPECT_EQ(error_of(R"toml([variables]
x1 = { guess = 1.0 }
x2 = { guess = 2.0, lower = 0 }
[objective]
minimize = "x1^2 + x3^2"
)toml"),
            R"msg(t.toml: objective.minimize: unknown name 'x3' at column 8 in "x1^2 + x3^2")msg");
}

TEST(LoaderErrors, NlpTIsUnknown) {
  EXPECT_EQ(error_of(R"toml([variables]
x1 = { guess = 1.0 }
x2 = { guess = 2.0, lower = 0 }
[objective]
minimize = "x1^2 + t"
)toml"),
            R"msg(t.toml: objective.minimize: unknown name 't' at column 8 in "x1^2 + t")msg");
}

TEST(LoaderErrors, NlpBothObjectives) {
  EXPECT_EQ(error_of(R"toml([variables]
x1 = { guess = 1.0 }
x2 = { guess = 2.0, lower = 0 }
[objective]
minimize = "x1^2 + x2^2"
maximize = "x1"
)toml"),
            R"msg(t.toml: objective: needs exactly one of 'minimize' and 'maximize')msg");
}

TEST(LoaderErrors, NlpNoObjective) {
  EXPECT_EQ(error_of(R"toml([variables]
x1 = { guess = 1.0 }
x2 = { guess = 2.0, lower = 0 }
[objective]
)toml"),
            R"msg(t.toml: objective: needs exactly one of 'minimize' and 'maximize')msg");
}

TEST(LoaderErrors, NlpConstraintWithoutBound) {
  EXPECT_EQ(error_of(R"toml([variables]
x1 = { guess = 1.0 }
x2 = { guess = 2.0, lower = 0 }
[objective]
minimize = "x1^2 + x2^2"
[[constraints]]
expr = "x1 + x2"
)toml"),
            R"msg(t.toml: constraints[1]: needs equals, lower or upper)msg");
}

TEST(LoaderErrors, NlpOcpOption) {
  EXPECT_EQ(
      error_of(R"toml([variables]
x1 = { guess = 1.0 }
x2 = { guess = 2.0, lower = 0 }
[objective]
minimize = "x1^2 + x2^2"
[options]
ode_tolerance = 1e-3
)toml"),
      R"msg(t.toml: options.ode_tolerance: option 'ode_tolerance' does not apply to NLP files)msg");
}

TEST(LoaderErrors, NlpUnknownKeyInVariable) {
  EXPECT_EQ(
      error_of(R"toml([variables]
x1 = { guess = 1.0, start = 2 }
x2 = { guess = 2.0, lower = 0 }
[objective]
minimize = "x1^2 + x2^2"
)toml"),
      R"msg(t.toml: variables.x1: unknown key 'start' (expected one of: guess, lower, upper))msg");
}

TEST(LoaderErrors, NlpTooManyEqualities) {
  EXPECT_EQ(
      error_of(R"toml([variables]
x1 = { guess = 1.0 }
x2 = { guess = 2.0, lower = 0 }
[objective]
minimize = "x1^2 + x2^2"
[[constraints]]
expr = "x1"
equals = 0
[[constraints]]
expr = "x2"
equals = 0
[[constraints]]
expr = "x1+x2"
equals = 0
)toml"),
      R"msg(t.toml: constraints: 3 equality constraints for 2 variables (at most as many as variables))msg");
}

TEST(LoaderErrors, NlpVariableLowerUpper) {
  EXPECT_EQ(error_of(R"toml([variables]
x1 = { lower = 1, upper = 0 }
x2 = { guess = 2.0, lower = 0 }
[objective]
minimize = "x1^2 + x2^2"
)toml"),
            R"msg(t.toml: variables.x1: lower bound 1 exceeds upper bound 0)msg");
}

}  // namespace

namespace {

const char* kSmall = R"toml([time]
final = 1.0
[constants]
g = 1.0
[states]
x = { initial = 0.0 }
[parameters]
p = { guess = 1.0 }
[dynamics]
x = "g*p"
[objective]
mayer = "final(x)"
)toml";

TEST(LoaderErrors, OverrideOfNeitherConstantNorOption) {
  EXPECT_EQ(error_of(kSmall, {{"h", "2"}}),
            "t.toml: --set h: 'h' is neither a constant of the file nor an option");
}

TEST(LoaderErrors, OverrideOfWrongType) {
  EXPECT_EQ(error_of(kSmall, {{"max_iterations", "ten"}}),
            "t.toml: --set max_iterations: expected an integer, got 'ten'");
  EXPECT_EQ(error_of(kSmall, {{"tolerance", "1e-3x"}}),
            "t.toml: --set tolerance: expected a number, got '1e-3x'");
  EXPECT_EQ(error_of(kSmall, {{"check_solution", "yes"}}),
            "t.toml: --set check_solution: expected true or false, got 'yes'");
}

TEST(LoaderErrors, OverrideOutOfRange) {
  EXPECT_EQ(error_of(kSmall, {{"ode_tolerance", "0"}}),
            "t.toml: --set ode_tolerance: must be positive, got 0");
  EXPECT_EQ(error_of(kSmall, {{"starts", "0"}}), "t.toml: --set starts: must be at least 1, got 0");
}

TEST(LoaderErrors, OverrideOfAConstantIsAnExpression) {
  EXPECT_EQ(error_of(kSmall, {{"g", "2*"}}),
            R"msg(t.toml: --set g: unexpected end of expression at column 3 in "2*")msg");
}

TEST(LoaderErrors, OverridesThatWork) {
  EXPECT_EQ(error_of(kSmall,
                     {{"g", "2"},
                      {"max_iterations", "10"},
                      {"integrator", "rk4"},
                      {"check_solution", "false"}}),
            "no error");
}

TEST(LoaderErrors, LocationOfAnExpressionError) {
  try {
    tomp::loader::parse_problem_file(R"toml([time]
final = 1.0
[states]
x = { initial = 0.0 }
[dynamics]
x = "vv*cos(theta)"
[objective]
mayer = "final(x)"
)toml",
                                     "brach.toml");
    FAIL();
  } catch (const tomp::ParseError& error) {
    EXPECT_STREQ(
        error.what(),
        R"msg(brach.toml: dynamics.x: unknown name 'vv' at column 1 in "vv*cos(theta)")msg");
    EXPECT_EQ(error.location().file, "brach.toml");
    EXPECT_EQ(error.location().key, "dynamics.x");
    EXPECT_EQ(error.location().column, 1);
    EXPECT_EQ(error.location().excerpt, "vv*cos(theta)");
  }
}

TEST(LoaderErrors, UnreadableFile) {
  try {
    tomp::loader::load_problem_file("/nonexistent/dir/none.toml");
    FAIL();
  } catch (const tomp::ParseError& error) {
    EXPECT_STREQ(error.what(), "/nonexistent/dir/none.toml: cannot open the file");
  }
}

}  // namespace
