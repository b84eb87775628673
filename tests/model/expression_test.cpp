// SPDX-License-Identifier: Apache-2.0
// The parser of the expression language: every construct of the grammar (problem-format.md,
// "Expressions") and the exact text of every syntax error, with its column.
#include "tomp/model/expression.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {

using tomp::ParseError;
using tomp::model::canonical_text;
using tomp::model::Node;
using tomp::model::parse_expression;

std::string tree(const std::string& text) {
  return canonical_text(parse_expression(text, "f.toml", "k").root);
}

std::string error_of(const std::string& text) {
  try {
    parse_expression(text, "brach.toml", "dynamics.x");
  } catch (const ParseError& error) {
    return error.what();
  }
  return "no error";
}

TEST(Parser, Numbers) {
  EXPECT_EQ(tree("1"), "1");
  EXPECT_EQ(tree("2.5"), "2.5");
  EXPECT_EQ(tree("1e-3"), "0.001");
  EXPECT_EQ(tree(".5"), "0.5");
  EXPECT_EQ(tree("3."), "3");
  EXPECT_EQ(tree("1.5E+2"), "150");
  EXPECT_EQ(tree("-2.5"), "(-2.5)");
}

TEST(Parser, PrecedenceAndAssociativity) {
  EXPECT_EQ(tree("a + b*c"), "(a+(b*c))");
  EXPECT_EQ(tree("a - b - c"), "((a-b)-c)");
  EXPECT_EQ(tree("a / b / c"), "((a/b)/c)");
  EXPECT_EQ(tree("a*b/c*d"), "(((a*b)/c)*d)");
  EXPECT_EQ(tree("(a + b)*c"), "((a+b)*c)");
}

TEST(Parser, PowerIsRightAssociativeAndBindsTighterThanUnaryMinus) {
  EXPECT_EQ(tree("a^b^c"), "(a^(b^c))");
  EXPECT_EQ(tree("-x^2"), "(-(x^2))");
  EXPECT_EQ(tree("x^-2"), "(x^(-2))");
  EXPECT_EQ(tree("2^-x^2"), "(2^(-(x^2)))");
  EXPECT_EQ(tree("x^+2"), "(x^2)");
  EXPECT_EQ(tree("2*-x"), "(2*(-x))");
  EXPECT_EQ(tree("--x"), "(-(-x))");
  EXPECT_EQ(tree("(-x)^2"), "((-x)^2)");
  EXPECT_EQ(tree("a*b^c"), "(a*(b^c))");
}

TEST(Parser, CallsAndNames) {
  EXPECT_EQ(tree("sin(theta)"), "sin(theta)");
  EXPECT_EQ(tree("atan2(y, x)"), "atan2(y,x)");
  EXPECT_EQ(tree("if(x - 1, a, b)"), "if((x-1),a,b)");
  EXPECT_EQ(tree("f()"), "f()");
  EXPECT_EQ(tree("x_1 + _y2"), "(x_1+_y2)");
  EXPECT_EQ(tree("  v * cos( theta )  "), "(v*cos(theta))");
}

TEST(Parser, ColumnsPointAtTokens) {
  const auto e = parse_expression("vv*cos(theta)", "", "k");
  ASSERT_EQ(e.root.kind, Node::Kind::kMultiply);
  EXPECT_EQ(e.root.column, 3);
  EXPECT_EQ(e.root.children[0].column, 1);
  EXPECT_EQ(e.root.children[1].column, 4);
  EXPECT_EQ(e.root.children[1].children[0].column, 8);
}

TEST(Parser, ErrorLocationHasEveryPart) {
  try {
    parse_expression("x + $", "brach.toml", "dynamics.x");
    FAIL();
  } catch (const ParseError& error) {
    EXPECT_EQ(error.location().file, "brach.toml");
    EXPECT_EQ(error.location().key, "dynamics.x");
    EXPECT_EQ(error.location().column, 5);
    EXPECT_EQ(error.location().excerpt, "x + $");
  }
}

TEST(Parser, ErrorMessages) {
  EXPECT_EQ(error_of("x + $"),
            R"m(brach.toml: dynamics.x: unexpected character '$' at column 5 in "x + $")m");
  EXPECT_EQ(error_of(""), R"m(brach.toml: dynamics.x: empty expression at column 1 in "")m");
  EXPECT_EQ(error_of("   "), R"m(brach.toml: dynamics.x: empty expression at column 4 in "   ")m");
  EXPECT_EQ(error_of("x +"),
            R"m(brach.toml: dynamics.x: unexpected end of expression at column 4 in "x +")m");
  EXPECT_EQ(error_of("(x + 1"),
            R"m(brach.toml: dynamics.x: '(' is never closed at column 1 in "(x + 1")m");
  EXPECT_EQ(error_of("sin(x"),
            R"m(brach.toml: dynamics.x: '(' is never closed at column 4 in "sin(x")m");
  EXPECT_EQ(error_of("x + 1)"),
            R"m(brach.toml: dynamics.x: unbalanced ')' at column 6 in "x + 1)")m");
  EXPECT_EQ(error_of("x y"), R"m(brach.toml: dynamics.x: unexpected 'y' at column 3 in "x y")m");
  EXPECT_EQ(error_of("2x"),
            R"m(brach.toml: dynamics.x: missing operator before 'x' at column 2 in "2x")m");
  EXPECT_EQ(error_of("1e"),
            R"m(brach.toml: dynamics.x: malformed number '1e' at column 1 in "1e")m");
  EXPECT_EQ(error_of("2*1e+"),
            R"m(brach.toml: dynamics.x: malformed number '1e+' at column 3 in "2*1e+")m");
  EXPECT_EQ(error_of("1.2.3"),
            R"m(brach.toml: dynamics.x: missing operator before '.' at column 4 in "1.2.3")m");
  EXPECT_EQ(
      error_of("x * * y"),
      R"m(brach.toml: dynamics.x: expected a number, a name or '(' before '*' at column 5 in "x * * y")m");
  EXPECT_EQ(
      error_of("max(x y)"),
      R"m(brach.toml: dynamics.x: expected ')' or ',' before 'y' at column 7 in "max(x y)")m");
  EXPECT_EQ(
      error_of("f(x,)"),
      R"m(brach.toml: dynamics.x: expected a number, a name or '(' before ')' at column 5 in "f(x,)")m");
  EXPECT_EQ(error_of("x = 1"),
            R"m(brach.toml: dynamics.x: unexpected character '=' at column 3 in "x = 1")m");
  EXPECT_EQ(error_of(". 5"),
            R"m(brach.toml: dynamics.x: unexpected character '.' at column 1 in ". 5")m");
}

TEST(Parser, MessageWithoutFileName) {
  try {
    parse_expression("x +", "", "f");
    FAIL();
  } catch (const ParseError& error) {
    EXPECT_STREQ(error.what(), R"m(f: unexpected end of expression at column 4 in "x +")m");
  }
}

}  // namespace
