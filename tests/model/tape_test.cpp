// SPDX-License-Identifier: Apache-2.0
// The checker and the compiler: name resolution and its errors (exact text, with column),
// cycles among definitions, constant folding and common-subexpression elimination
// (observable as instruction counts), and the tape against direct evaluation on double and
// on dual numbers.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <tomp/ad.hpp>
#include <vector>

#include "tomp/model/expression.hpp"
#include "tomp/model/tape_builder.hpp"

namespace {

using tomp::ParseError;
using tomp::model::Expression;
using tomp::model::Op;
using tomp::model::parse_expression;
using tomp::model::Scope;
using tomp::model::Symbol;
using tomp::model::Tape;
using tomp::model::TapeBuilder;

/// Inputs x, y, z (0, 1, 2); constant g = 9.81; forbidden u; definitions given as text.
class TestScope : public Scope {
 public:
  explicit TestScope(std::map<std::string, std::string> definitions = {}) {
    for (const auto& [name, text] : definitions) {
      definitions_[name] = parse_expression(text, "m.toml", "definitions." + name);
    }
  }
  Symbol lookup(std::string_view name) const override {
    if (name == "x") return Symbol::make_input(0);
    if (name == "y") return Symbol::make_input(1);
    if (name == "z") return Symbol::make_input(2);
    if (name == "g") return Symbol::make_constant(9.81);
    if (name == "u") return Symbol::make_forbidden("control 'u' is not allowed in a test");
    if (const auto it = definitions_.find(std::string(name)); it != definitions_.end()) {
      return Symbol::make_definition(&it->second);
    }
    return {};
  }

 private:
  std::map<std::string, Expression> definitions_;
};

Tape compile(const std::vector<std::string>& texts,
             const TestScope& scope = TestScope(),
             tomp::model::TapeOptions options = {}) {
  std::vector<Expression> expressions;
  for (const std::string& text : texts) {
    expressions.push_back(parse_expression(text, "m.toml", "dynamics.x"));
  }
  TapeBuilder builder(3, options);
  for (const Expression& e : expressions) builder.add_output(builder.compile(e, scope));
  return builder.finish();
}

double eval(const Tape& tape, double x, double y, double z, int output = 0) {
  const double in[3] = {x, y, z};
  std::vector<double> out(static_cast<std::size_t>(tape.num_outputs()));
  tape.evaluate<double>([&](int i) { return in[i]; }, out.data());
  return out[static_cast<std::size_t>(output)];
}

double eval1(const std::string& text, double x = 0.7, double y = -1.3, double z = 2.1) {
  return eval(compile({text}), x, y, z);
}

std::string error_of(const std::string& text, const TestScope& scope = TestScope()) {
  try {
    compile({text}, scope);
  } catch (const ParseError& error) {
    return error.what();
  }
  return "no error";
}

TEST(Tape, EveryOperationMatchesTheStandardLibrary) {
  const double x = 0.7, y = -1.3, z = 2.1;
  EXPECT_DOUBLE_EQ(eval1("x + y*z - x/z"), x + y * z - x / z);
  EXPECT_DOUBLE_EQ(eval1("-x^2"), -(x * x));
  EXPECT_DOUBLE_EQ(eval1("z^-2"), std::pow(z, -2.0));
  EXPECT_DOUBLE_EQ(eval1("z^0.5"), std::pow(z, 0.5));
  EXPECT_DOUBLE_EQ(eval1("z^x"), std::pow(z, x));
  EXPECT_DOUBLE_EQ(eval1("2^z"), std::pow(2.0, z));
  EXPECT_DOUBLE_EQ(eval1("y^3"), y * y * y);
  EXPECT_DOUBLE_EQ(eval1("pow(z, 3)"), std::pow(z, 3.0));
  EXPECT_DOUBLE_EQ(eval1("sin(x)+cos(x)+tan(x)"), std::sin(x) + std::cos(x) + std::tan(x));
  EXPECT_DOUBLE_EQ(eval1("asin(x)+acos(x)+atan(y)"), std::asin(x) + std::acos(x) + std::atan(y));
  EXPECT_DOUBLE_EQ(eval1("sinh(y)+cosh(y)+tanh(y)"), std::sinh(y) + std::cosh(y) + std::tanh(y));
  EXPECT_DOUBLE_EQ(eval1("exp(y)+log(z)+log10(z)+sqrt(z)"),
                   std::exp(y) + std::log(z) + std::log10(z) + std::sqrt(z));
  EXPECT_DOUBLE_EQ(eval1("abs(y)"), 1.3);
  EXPECT_DOUBLE_EQ(eval1("sign(y)"), -1.0);
  EXPECT_DOUBLE_EQ(eval1("sign(x - x)"), 0.0);
  EXPECT_DOUBLE_EQ(eval1("atan2(y, x)"), std::atan2(y, x));
  EXPECT_DOUBLE_EQ(eval1("hypot(y, z)"), std::hypot(y, z));
  EXPECT_DOUBLE_EQ(eval1("min(x, y)"), y);
  EXPECT_DOUBLE_EQ(eval1("max(x, y)"), x);
  EXPECT_DOUBLE_EQ(eval1("if(x, y, z)"), y);
  EXPECT_DOUBLE_EQ(eval1("if(y, x, z)"), z);
  EXPECT_DOUBLE_EQ(eval1("if(x - x, x, z)"), z);  // c > 0 only
  EXPECT_DOUBLE_EQ(eval1("pi"), M_PI);
  EXPECT_DOUBLE_EQ(eval1("e"), M_E);
  EXPECT_DOUBLE_EQ(eval1("g*x"), 9.81 * x);
  EXPECT_DOUBLE_EQ(eval1("3 - x"), 3.0 - x);
  EXPECT_DOUBLE_EQ(eval1("3 / x"), 3.0 / x);
  EXPECT_DOUBLE_EQ(eval1("x / 4"), x / 4.0);
  EXPECT_DOUBLE_EQ(eval1("x - 4"), x - 4.0);
  EXPECT_DOUBLE_EQ(eval1("4 + x"), 4.0 + x);
  EXPECT_TRUE(std::isnan(eval1("log(y)")));
}

TEST(Tape, ConstantFoldingLeavesNoInstructions) {
  const Tape tape = compile({"2*pi*g + sqrt(16) - 2^3 + max(1, 2)"});
  EXPECT_EQ(tape.num_instructions(), 0);
  double value = 0.0;
  ASSERT_TRUE(tape.output_is_constant(0, &value));
  EXPECT_DOUBLE_EQ(value, 2 * M_PI * 9.81 + 4.0 - 8.0 + 2.0);
  EXPECT_TRUE(tape.used_inputs().empty());
}

TEST(Tape, ConstantSubexpressionsFoldInsideLargerOnes) {
  // (2*3)*x: one multiplication by the folded 6, as an immediate operand.
  const Tape tape = compile({"(2*3)*x"});
  ASSERT_EQ(tape.num_instructions(), 1);
  EXPECT_EQ(tape.code()[0].op, tomp::model::Op::kMulC);
  EXPECT_EQ(tape.code()[0].imm, 6.0);
  EXPECT_EQ(tape.num_constants(), 0);
}

TEST(Tape, ExactSimplifications) {
  EXPECT_EQ(compile({"x*1 + 0"}).num_instructions(), 0);
  EXPECT_EQ(compile({"1*x/1 - 0"}).num_instructions(), 0);
  EXPECT_EQ(compile({"x^1"}).num_instructions(), 0);
  EXPECT_EQ(compile({"-(-x)"}).num_instructions(), 0);
  EXPECT_EQ(compile({"x^0"}).num_instructions(), 0);
  EXPECT_EQ(compile({"if(1, x, y)"}).num_instructions(), 0);
  const Tape neg = compile({"0 - x"});
  ASSERT_EQ(neg.num_instructions(), 1);
  EXPECT_EQ(neg.code()[0].op, tomp::model::Op::kNeg);
  // Not simplified: 0*x is NaN for x = inf, so it stays.
  EXPECT_EQ(compile({"0*x"}).num_instructions(), 1);
}

TEST(Tape, CommonSubexpressionsAreComputedOnce) {
  // Counted in elementary operations (num_operations), which fusion does not change.
  // sin(theta) appears three times, v*... twice in the brachistochrone-like outputs.
  const Tape shared = compile({"y*cos(x)", "y*sin(x)", "sin(x)", "y*sin(x) + 1"});
  // cos, sin, mul, mul, addc: five operations for four outputs.
  EXPECT_EQ(shared.num_operations(), 5);
  // Commutative operands are recognised: x*y and y*x are one product.
  EXPECT_EQ(compile({"x*y + y*x"}).num_operations(), 2);
  EXPECT_EQ(compile({"(x+y)^2 + (y+x)^2"}).num_operations(), 3);
  // A definition used twice is compiled once.
  const TestScope scope(std::map<std::string, std::string>{{"s", "sin(x)*z"}});
  EXPECT_EQ(compile({"s + s*s"}, scope).num_operations(), 4);  // sin, mul, square, add
}

TEST(Tape, DeadCodeIsRemoved) {
  const Expression a = parse_expression("sin(x)*cos(y)", "", "a");
  const Expression b = parse_expression("x + 1", "", "b");
  const TestScope scope;
  TapeBuilder builder(3);
  builder.compile(a, scope);  // checked, but not an output
  builder.add_output(builder.compile(b, scope));
  const Tape tape = builder.finish();
  EXPECT_EQ(tape.num_instructions(), 1);
  EXPECT_EQ(tape.used_inputs(), std::vector<int>{0});
}

TEST(Tape, ListingShowsTheProgram) {
  const Tape tape = compile({"y*sin(x) + 2"});
  EXPECT_EQ(tape.listing(),
            "r3 = sin r0\n"
            "r4 = mul r1 r3\n"
            "r5 = addc r4 2\n"
            "out0 = r5\n");
}

template <class D>
void expect_dual_matches(const std::string& text) {
  SCOPED_TRACE(text);
  const Tape tape = compile({text});
  const double in[3] = {0.7, 1.3, 2.1};
  D dual_in[3];
  for (int i = 0; i < 3; ++i) dual_in[i] = D::variable(in[i], i);
  D result;
  tape.evaluate<D>([&](int i) -> const D& { return dual_in[i]; }, &result);
  // Value: bitwise the double evaluation (the dual numbers' contract).
  EXPECT_EQ(result.value(), eval(tape, in[0], in[1], in[2]));
  // Derivatives: central differences.
  for (int i = 0; i < 3; ++i) {
    const double h = 1e-6;
    double plus[3] = {in[0], in[1], in[2]};
    double minus[3] = {in[0], in[1], in[2]};
    plus[i] += h;
    minus[i] -= h;
    const double fd =
        (eval(tape, plus[0], plus[1], plus[2]) - eval(tape, minus[0], minus[1], minus[2])) /
        (2 * h);
    EXPECT_NEAR(result.derivative(i), fd, 1e-6 * std::max(1.0, std::abs(fd))) << "direction " << i;
  }
}

TEST(Tape, DualEvaluationGivesExactDerivatives) {
  for (const char* text : {"x*y + y/z - 3*x",
                           "-x^2 + z^-2 + y^3 + z^0.5 + z^x + 2^y",
                           "sin(x)*cos(y) + tan(x) + asin(x/2) + acos(x/3) + atan(y)",
                           "sinh(x) + cosh(y) + tanh(z) + exp(-x) + log(z) + log10(y) + sqrt(z)",
                           "abs(x - y) + atan2(y, x) + hypot(x, z) + min(x, y) + max(y, z)",
                           "if(x - 0.5, x*y, z) + sign(y)*x + pow(x, y)"}) {
    expect_dual_matches<tomp::ad::Dual<3>>(text);
    expect_dual_matches<tomp::ad::Dual<16>>(text);
  }
}

// The tape of `text` (one output) against f, the same expression written in C++ with the
// same association: bitwise equal on double, and in value and every derivative on Dual<3>
// and Dual<16>. Fused instructions compute exactly the operations they replace.
template <class F>
void expect_exact(const std::string& text, F f) {
  SCOPED_TRACE(text);
  const Tape tape = compile({text});
  const double in[3] = {0.7, -1.3, 2.1};
  EXPECT_EQ(eval(tape, in[0], in[1], in[2]), f(in[0], in[1], in[2]));
  auto check_dual = [&]<class D>(D) {
    D x[3];
    for (int i = 0; i < 3; ++i) x[i] = D::variable(in[i], i);
    D result;
    tape.evaluate<D>([&](int i) -> const D& { return x[i]; }, &result);
    const D expected = f(x[0], x[1], x[2]);
    EXPECT_EQ(result.value(), expected.value());
    for (int i = 0; i < D::num_directions(); ++i) {
      EXPECT_EQ(result.derivative(i), expected.derivative(i)) << "direction " << i;
    }
  };
  check_dual(tomp::ad::Dual<3>());
  check_dual(tomp::ad::Dual<16>());
}

std::vector<Op> ops_of(const std::string& text) {
  std::vector<Op> ops;
  const Tape tape = compile({text});
  for (const auto& ins : tape.code()) ops.push_back(ins.op);
  return ops;
}

TEST(Tape, ProductsFuseIntoTheirOnlyUse) {
  EXPECT_EQ(ops_of("x*y + z"), std::vector<Op>{Op::kMulAdd});
  EXPECT_EQ(ops_of("z + x*y"), std::vector<Op>{Op::kMulAdd});
  EXPECT_EQ(ops_of("x*y - z"), std::vector<Op>{Op::kMulSub});
  EXPECT_EQ(ops_of("z - x*y"), std::vector<Op>{Op::kSubMul});
  EXPECT_EQ(ops_of("x*y*z"), std::vector<Op>{Op::kMulMul});
  EXPECT_EQ(ops_of("z*(x*y)"), std::vector<Op>{Op::kMulMul});
  EXPECT_EQ(ops_of("3*x*y"), std::vector<Op>{Op::kMulCMul});
  EXPECT_EQ(ops_of("y*(x*3)"), std::vector<Op>{Op::kMulCMul});
  EXPECT_EQ(ops_of("2*x + y"), std::vector<Op>{Op::kMulCAdd});
  EXPECT_EQ(ops_of("y + x*2"), std::vector<Op>{Op::kMulCAdd});
  EXPECT_EQ(ops_of("2*x - y"), std::vector<Op>{Op::kMulCSub});
  EXPECT_EQ(ops_of("y - 2*x"), std::vector<Op>{Op::kSubMulC});
  // Two products: a*b ± c*d, one instruction of four operands.
  EXPECT_EQ(ops_of("x*y + z*x"), std::vector<Op>{Op::kMulMulAdd});
  EXPECT_EQ(ops_of("x*y - z*x"), std::vector<Op>{Op::kMulMulSub});
  // (z*x is x*z: commutative operands are ordered for common-subexpression elimination.)
  EXPECT_EQ(compile({"x*y - z*x"}).listing(), "r3 = mulmulsub r0 r1 r0 r2\nout0 = r3\n");
  EXPECT_EQ(compile({"x*y - z*x"}).num_operations(), 3);
  // Only products fuse: x*y + z is one instruction, and its product with x a mul.
  EXPECT_EQ(ops_of("(x*y + z)*x"), (std::vector<Op>{Op::kMulAdd, Op::kMul}));
  // A product used twice is computed once and not fused.
  EXPECT_EQ(ops_of("x*y + sin(x*y)"), (std::vector<Op>{Op::kMul, Op::kSin, Op::kAdd}));
  // An output is a use: x*y stays its own instruction.
  EXPECT_EQ(compile({"x*y", "x*y + z"}).num_instructions(), 2);
  const Tape tape = compile({"x*y + z", "2*x - y"});
  EXPECT_EQ(tape.num_operations(), 4);
  EXPECT_EQ(tape.listing(),
            "r3 = muladd r0 r1 r2\n"
            "r4 = mulcsub r0 r1 2\n"
            "out0 = r3\n"
            "out1 = r4\n");
}

TEST(Tape, FusedInstructionsAreExact) {
  expect_exact("x*y + z", [](const auto& x, const auto& y, const auto& z) { return x * y + z; });
  expect_exact("z + x*y", [](const auto& x, const auto& y, const auto& z) { return z + x * y; });
  expect_exact("x*y - z", [](const auto& x, const auto& y, const auto& z) { return x * y - z; });
  expect_exact("z - x*y", [](const auto& x, const auto& y, const auto& z) { return z - x * y; });
  expect_exact("x*y*z", [](const auto& x, const auto& y, const auto& z) { return x * y * z; });
  expect_exact("z*(x*y)", [](const auto& x, const auto& y, const auto& z) { return z * (x * y); });
  expect_exact("0.3*x*y", [](const auto& x, const auto& y, const auto&) { return 0.3 * x * y; });
  expect_exact("y*(x*0.3)",
               [](const auto& x, const auto& y, const auto&) { return y * (x * 0.3); });
  expect_exact("0.3*x + y", [](const auto& x, const auto& y, const auto&) { return 0.3 * x + y; });
  expect_exact("y + x*0.3", [](const auto& x, const auto& y, const auto&) { return y + x * 0.3; });
  expect_exact("0.3*x - y", [](const auto& x, const auto& y, const auto&) { return 0.3 * x - y; });
  expect_exact("y - 0.3*x", [](const auto& x, const auto& y, const auto&) { return y - 0.3 * x; });
  expect_exact("x*y + z*x",
               [](const auto& x, const auto& y, const auto& z) { return x * y + z * x; });
  expect_exact("x*y - z*x",
               [](const auto& x, const auto& y, const auto& z) { return x * y - z * x; });
  expect_exact("sin(x)*y + cos(x)*z", [](const auto& x, const auto& y, const auto& z) {
    using std::cos, std::sin, tomp::cos, tomp::sin;
    return sin(x) * y + cos(x) * z;
  });
  expect_exact("(x*y - z*x)/(z*0.7 + y*y*x)", [](const auto& x, const auto& y, const auto& z) {
    return (x * y - z * x) / (z * 0.7 + y * y * x);
  });
}

TEST(Tape, SineAndCosineOfOneArgumentAreOneInstruction) {
  const Tape tape = compile({"sin(x) + cos(x)"});
  EXPECT_EQ(tape.listing(),
            "r3, r4 = sincos r0\n"
            "r5 = add r3 r4\n"
            "out0 = r5\n");
  EXPECT_EQ(tape.num_operations(), 3);
  // Cosine first: the pair sits where the first of the two was; r3 is still the sine.
  EXPECT_EQ(compile({"cos(y)*2 - sin(y)"}).listing(),
            "r3, r4 = sincos r1\n"
            "r5 = mulcsub r4 r3 2\n"
            "out0 = r5\n");
  // Different arguments are not paired.
  EXPECT_EQ(ops_of("sin(x) + cos(y)"), (std::vector<Op>{Op::kSin, Op::kCos, Op::kAdd}));
  expect_exact("cos(y)*2 - sin(y)", [](const auto&, const auto& y, const auto&) {
    using std::cos, std::sin, tomp::cos, tomp::sin;
    return cos(y) * 2.0 - sin(y);
  });
  // sincos is no operation of expressions.
  TapeBuilder builder(1);
  EXPECT_THROW(builder.apply(Op::kSinCos, builder.input(0)), tomp::InvalidArgument);
  EXPECT_THROW(builder.apply(Op::kMulMulAdd, builder.input(0), builder.input(0), builder.input(0)),
               tomp::InvalidArgument);
}

TEST(Tape, ProductsOfConstantsSquaresAndThreeProductsFuse) {
  // x*x (and x^2, pow(x, 2)) is a product like any other.
  EXPECT_EQ(ops_of("x*x - y"), std::vector<Op>{Op::kMulSub});
  EXPECT_EQ(ops_of("x^2 + y"), std::vector<Op>{Op::kMulAdd});
  EXPECT_EQ(ops_of("pow(x, 2) + y"), std::vector<Op>{Op::kMulAdd});
  EXPECT_EQ(compile({"y*z - x^2"}).listing(), "r3 = mulmulsub r1 r2 r0 r0\nout0 = r3\n");
  // Second level with a product by a constant, whichever operand it is.
  EXPECT_EQ(ops_of("2*x + y*z"), std::vector<Op>{Op::kMulCMulAdd});
  EXPECT_EQ(ops_of("x*y + 2*z"), std::vector<Op>{Op::kMulCMulAdd});
  EXPECT_EQ(ops_of("2*x - y*z"), std::vector<Op>{Op::kMulCMulSub});
  EXPECT_EQ(ops_of("x*y - 2*z"), std::vector<Op>{Op::kMulMulCSub});
  EXPECT_EQ(compile({"x*y + 2*z"}).listing(), "r3 = mulcmuladd r2 r0 r1 2\nout0 = r3\n");
  EXPECT_EQ(compile({"2*x - 3*y"}).listing(), "r3 = mulcmulcsub r0 r1 2 3\nout0 = r3\n");
  EXPECT_EQ(ops_of("2*x + 3*y"), std::vector<Op>{Op::kMulCMulCAdd});
  // x*k1 ± k2 (x - k is x + -k exactly); k2 - x*k1 stays two instructions.
  EXPECT_EQ(compile({"x*2 - 3"}).listing(), "r3 = mulcaddc r0 2 -3\nout0 = r3\n");
  EXPECT_EQ(ops_of("3 + 2*x"), std::vector<Op>{Op::kMulCAddC});
  EXPECT_EQ(ops_of("3 - 2*x"), (std::vector<Op>{Op::kMulC, Op::kCSub}));
  // Sums of three products, however parenthesized, as long as two products come first.
  EXPECT_EQ(ops_of("x*y + y*z + z*x"), std::vector<Op>{Op::kDot3});
  EXPECT_EQ(ops_of("x*y + (y*z + z*x)"), std::vector<Op>{Op::kDot3});
  EXPECT_EQ(ops_of("x*y - y*z + z*x"), (std::vector<Op>{Op::kMulMulSub, Op::kMulAdd}));
  const Tape dot = compile({"x*y + y*z + z*x"});
  EXPECT_EQ(dot.listing(), "r3 = dot3 r0 r1 r1 r2 r0 r2\nout0 = r3\n");
  EXPECT_EQ(dot.num_operations(), 5);
  // A sum used twice stays: the last product is added in an instruction of its own.
  EXPECT_EQ(compile({"x*y + y*z + z*x", "x*y + y*z"}).num_instructions(), 2);
  // Formed by finish() only.
  TapeBuilder builder(1);
  EXPECT_THROW(builder.apply(Op::kMulCAddC, builder.input(0)), tomp::InvalidArgument);
  EXPECT_THROW(builder.apply(Op::kMulCMulCAdd, builder.input(0), builder.input(0)),
               tomp::InvalidArgument);
}

TEST(Tape, NewFusedInstructionsAreExact) {
  expect_exact("x*x - y", [](const auto& x, const auto& y, const auto&) { return x * x - y; });
  expect_exact("y*z - x^2",
               [](const auto& x, const auto& y, const auto& z) { return y * z - x * x; });
  expect_exact("0.3*x + y*z",
               [](const auto& x, const auto& y, const auto& z) { return 0.3 * x + y * z; });
  expect_exact("x*y + 0.3*z",
               [](const auto& x, const auto& y, const auto& z) { return x * y + 0.3 * z; });
  expect_exact("0.3*x - y*z",
               [](const auto& x, const auto& y, const auto& z) { return 0.3 * x - y * z; });
  expect_exact("x*y - 0.3*z",
               [](const auto& x, const auto& y, const auto& z) { return x * y - 0.3 * z; });
  expect_exact("0.3*x + 0.7*y",
               [](const auto& x, const auto& y, const auto&) { return 0.3 * x + 0.7 * y; });
  expect_exact("0.3*x - 0.7*y",
               [](const auto& x, const auto& y, const auto&) { return 0.3 * x - 0.7 * y; });
  expect_exact("x*0.3 + 0.1",
               [](const auto& x, const auto&, const auto&) { return x * 0.3 + 0.1; });
  expect_exact("x*0.3 - 0.1",
               [](const auto& x, const auto&, const auto&) { return x * 0.3 - 0.1; });
  expect_exact("x*y + y*z + z*x",
               [](const auto& x, const auto& y, const auto& z) { return x * y + y * z + z * x; });
  expect_exact("x*y + (y*z + z*x)",
               [](const auto& x, const auto& y, const auto& z) { return x * y + (y * z + z * x); });
}

// Equal values, with NaN equal to NaN and the sign of zero compared.
bool same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || (a == b && std::signbit(a) == std::signbit(b));
}

// The tape of `outputs` (with definitions) optimized against the plain program
// (TapeOptions{false, false}): every instruction's operands defined before it, and on double,
// Dual<3> and Dual<16> the same values and derivatives bit for bit, at ordinary points and
// at signed zeros, infinities, NaN and a subnormal.
void expect_same_as_plain(const std::vector<std::string>& outputs,
                          const std::map<std::string, std::string>& definitions = {}) {
  const TestScope scope(definitions);
  const Tape tape = compile(outputs, scope);
  const Tape plain = compile(outputs, scope, {.fuse = false, .schedule = false});
  ASSERT_LE(tape.num_instructions(), plain.num_instructions());
  EXPECT_EQ(tape.num_operations(), plain.num_operations());
  for (const auto& ins : tape.code()) {
    for (const int operand : {ins.a, ins.b, ins.c, ins.d, ins.e, ins.f}) {
      EXPECT_LT(operand, ins.out) << tape.listing();
    }
  }
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::array<double, 3>> points = {{0.7, -1.3, 2.1},
                                                     {-0.0, 0.0, 1.0},
                                                     {0.0, -0.0, -0.0},
                                                     {nan, 1.0, 2.0},
                                                     {inf, -2.0, 0.5},
                                                     {1e-310, 3.0, -inf},
                                                     {-4.5, 1e300, 0.25}};
  const auto n = static_cast<std::size_t>(tape.num_outputs());
  auto check = [&]<class D>(D) {
    for (const auto& point : points) {
      D in[3];
      for (int i = 0; i < 3; ++i) in[i] = D::variable(point[static_cast<std::size_t>(i)], i);
      std::vector<D> a(n), b(n);
      tape.evaluate<D>([&](int i) -> const D& { return in[i]; }, a.data());
      plain.evaluate<D>([&](int i) -> const D& { return in[i]; }, b.data());
      for (std::size_t k = 0; k < n; ++k) {
        EXPECT_TRUE(same(a[k].value(), b[k].value()))
            << "output " << k << " at " << point[0] << ", " << point[1] << ", " << point[2];
        for (int i = 0; i < D::num_directions(); ++i) {
          EXPECT_TRUE(same(a[k].derivative(i), b[k].derivative(i)))
              << "output " << k << " direction " << i << " at " << point[0] << ", " << point[1]
              << ", " << point[2];
        }
      }
    }
  };
  for (const auto& point : points) {
    std::vector<double> a(n), b(n);
    tape.evaluate<double>([&](int i) { return point[static_cast<std::size_t>(i)]; }, a.data());
    plain.evaluate<double>([&](int i) { return point[static_cast<std::size_t>(i)]; }, b.data());
    for (std::size_t k = 0; k < n; ++k) {
      EXPECT_TRUE(same(a[k], b[k])) << "output " << k << ": " << a[k] << " vs " << b[k] << " at "
                                    << point[0] << ", " << point[1] << ", " << point[2];
    }
  }
  check(tomp::ad::Dual<3>());
  check(tomp::ad::Dual<16>());
}

TEST(Tape, OptimizedTapeEqualsThePlainProgram) {
  // The structure of the Manutec r3 model (examples/manutec-r3.toml): a mass matrix of sines
  // and cosines, Coriolis terms, and the solve by the symmetric adjugate.
  const std::map<std::string, std::string> robot = {
      {"s2", "sin(y)"},
      {"c2", "cos(y)"},
      {"s23", "sin(y + z)"},
      {"c23", "cos(y + z)"},
      {"m11", "2.1 + 0.7*s2*s2 + 0.3*s23*s23 + 2.0*0.4*s2*s23"},
      {"m12", "-0.46*c2 + 0.33*c23"},
      {"m22", "3.3 + 2.0*0.4*cos(z)"},
      {"d2", "0.7*(2.0*s2*c2) + 0.3*(2.0*s23*c23) + 2.0*0.4*(s2*c23 + c2*s23)"},
      {"b1", "945*x - d2*x*y + 0.46*s2*y*y"},
      {"b2", "1890*z + 0.5*d2*x*x - 9.81*(0.7*s2 + 0.3*s23)"},
      {"k11", "m22*1.2 - 0.4*0.4"},
      {"k12", "0.33*c23*m12 - m12*1.2"},
      {"k22", "m11*1.2 - m12*m12"},
      {"det", "m11*k11 + m12*k12 + m12*k22"},
  };
  expect_same_as_plain({"(k11*b1 + k12*b2)/det", "(k12*b1 + k22*b2 + k11*b2)/det", "x*y"}, robot);
  expect_same_as_plain({"x*2 - 3",
                        "3 + 0*x",
                        "x*x - y",
                        "x^2 + pow(y, 2)*z - 2*x*y",
                        "0.5*x + 0.25*y - 0.125*z",
                        "-x*y - z",
                        "x*y - 3*z + sin(x)*cos(x)"});
  // Random expressions of products, sums and functions, with shared definitions.
  std::mt19937 rng(20261220);
  const char* leaves[] = {"x", "y", "z", "2", "0.5", "-3", "1.7", "a", "b"};
  std::function<std::string(int, int)> random_expression = [&](int depth,
                                                               int num_leaves) -> std::string {
    if (depth == 0 || rng() % 5 == 0) return leaves[rng() % static_cast<unsigned>(num_leaves)];
    const std::string l = random_expression(depth - 1, num_leaves);
    switch (rng() % 9) {
      case 0:
        return "(" + l + " + " + random_expression(depth - 1, num_leaves) + ")";
      case 1:
        return "(" + l + " - " + random_expression(depth - 1, num_leaves) + ")";
      case 2:
      case 3:
      case 4:
        return "(" + l + " * " + random_expression(depth - 1, num_leaves) + ")";
      case 5:
        return "(" + l + " / " + random_expression(depth - 1, num_leaves) + ")";
      case 6:
        return "sin(" + l + ")";
      case 7:
        return "cos(" + l + ")";
      default:
        return "(" + l + ")^2";
    }
  };
  for (int trial = 0; trial < 40; ++trial) {
    SCOPED_TRACE(trial);
    const std::map<std::string, std::string> definitions = {{"a", random_expression(4, 7)},
                                                            {"b", random_expression(4, 8)}};
    expect_same_as_plain(
        {random_expression(5, 9), random_expression(5, 9), random_expression(3, 9)}, definitions);
  }
}

TEST(Tape, SchedulingSpreadsDependentInstructions) {
  // Program order: the three products of one chain, then exp and sin. Scheduled: exp and
  // sin first (the longest latencies), then the chain.
  const std::vector<std::string> outputs = {"x*y*z*x", "exp(z)", "sin(y)"};
  EXPECT_EQ(compile(outputs, TestScope(), {.fuse = false, .schedule = false}).listing(),
            "r3 = mul r0 r1\n"
            "r4 = mul r2 r3\n"
            "r5 = mul r0 r4\n"
            "r6 = exp r2\n"
            "r7 = sin r1\n"
            "out0 = r5\n"
            "out1 = r6\n"
            "out2 = r7\n");
  EXPECT_EQ(compile(outputs, TestScope(), {.fuse = false}).listing(),
            "r3 = exp r2\n"
            "r4 = sin r1\n"
            "r5 = mul r0 r1\n"
            "r6 = mul r2 r5\n"
            "r7 = mul r0 r6\n"
            "out0 = r7\n"
            "out1 = r3\n"
            "out2 = r4\n");
  // Two independent chains of products are interleaved: each product's operand has had the
  // time of another instruction to arrive.
  EXPECT_EQ(compile({"x*y*y*z", "z*x*x*y"}, TestScope(), {.fuse = false}).listing(),
            "r3 = mul r0 r1\n"
            "r4 = mul r0 r2\n"
            "r5 = mul r1 r3\n"
            "r6 = mul r0 r4\n"
            "r7 = mul r2 r5\n"
            "r8 = mul r1 r6\n"
            "out0 = r7\n"
            "out1 = r8\n");
}

TEST(Tape, ConcurrentEvaluationIsSafe) {
  const Tape tape = compile({"sin(x)*y + exp(z)*x", "hypot(x, y)"});
  std::vector<double> results(8);
  std::vector<std::thread> threads;
  for (int k = 0; k < 8; ++k) {
    threads.emplace_back([&, k] {
      double sum = 0.0;
      for (int r = 0; r < 2000; ++r) {
        const double in[3] = {0.1 * k, 0.2, 0.3 + 1e-4 * r};
        double out[2];
        tape.evaluate<double>([&](int i) { return in[i]; }, out);
        sum += out[0] + out[1];
      }
      results[static_cast<std::size_t>(k)] = sum;
    });
  }
  for (auto& t : threads) t.join();
  for (int k = 0; k < 8; ++k) {
    double sum = 0.0;
    for (int r = 0; r < 2000; ++r)
      sum +=
          eval(tape, 0.1 * k, 0.2, 0.3 + 1e-4 * r, 0) + eval(tape, 0.1 * k, 0.2, 0.3 + 1e-4 * r, 1);
    EXPECT_EQ(results[static_cast<std::size_t>(k)], sum);
  }
}

TEST(Checker, ErrorMessages) {
  EXPECT_EQ(error_of("vv*cos(x)"),
            R"m(m.toml: dynamics.x: unknown name 'vv' at column 1 in "vv*cos(x)")m");
  EXPECT_EQ(error_of("x + sinn(y)"),
            R"m(m.toml: dynamics.x: unknown function 'sinn' at column 5 in "x + sinn(y)")m");
  EXPECT_EQ(error_of("atan2(y)"),
            R"m(m.toml: dynamics.x: 'atan2' takes 2 arguments, got 1 at column 1 in "atan2(y)")m");
  EXPECT_EQ(error_of("2*sin(x, y)"),
            R"m(m.toml: dynamics.x: 'sin' takes 1 argument, got 2 at column 3 in "2*sin(x, y)")m");
  EXPECT_EQ(error_of("if(x, y)"),
            R"m(m.toml: dynamics.x: 'if' takes 3 arguments, got 2 at column 1 in "if(x, y)")m");
  EXPECT_EQ(error_of("x + u"),
            R"m(m.toml: dynamics.x: control 'u' is not allowed in a test at column 5 in "x + u")m");
  EXPECT_EQ(error_of("x(2)"),
            R"m(m.toml: dynamics.x: 'x' is not a function at column 1 in "x(2)")m");
  EXPECT_EQ(error_of("pi(2)"),
            R"m(m.toml: dynamics.x: 'pi' is not a function at column 1 in "pi(2)")m");
  EXPECT_EQ(error_of("2*sin"),
            R"m(m.toml: dynamics.x: 'sin' is a function: write sin(...) at column 3 in "2*sin")m");
}

TEST(Checker, ErrorsInsideDefinitionsNameTheirUse) {
  const TestScope scope(std::map<std::string, std::string>{{"a", "x + w"}});
  EXPECT_EQ(
      error_of("2*a", scope),
      R"m(m.toml: definitions.a: unknown name 'w' (in 'a', used by dynamics.x) at column 5 in "x + w")m");
}

TEST(Checker, CyclesAreNamed) {
  const TestScope scope({{"a", "b + 1"}, {"b", "2*c"}, {"c", "a - x"}, {"s", "s*2"}});
  EXPECT_EQ(
      error_of("x + a", scope),
      R"m(m.toml: definitions.c: cyclic definition: a -> b -> c -> a (in 'c', used by dynamics.x) at column 1 in "a - x")m");
  EXPECT_EQ(
      error_of("s", scope),
      R"m(m.toml: definitions.s: cyclic definition: s -> s (in 's', used by dynamics.x) at column 1 in "s*2")m");
}

}  // namespace
