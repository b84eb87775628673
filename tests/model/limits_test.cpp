// SPDX-License-Identifier: Apache-2.0
// Limits on hostile expressions (issue 12): a text longer than kMaxExpressionLength, a tree
// deeper than kMaxExpressionDepth (parentheses, signs, '^' chains, long operator chains) and
// a compile recursion deeper than kMaxCompileDepth through definitions are input errors
// that say how large and why, never a stack overflow.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tomp/model/expression.hpp"
#include "tomp/model/tape_builder.hpp"

namespace {

using tomp::ParseError;
using tomp::model::Expression;
using tomp::model::kMaxCompileDepth;
using tomp::model::kMaxExpressionDepth;
using tomp::model::kMaxExpressionLength;
using tomp::model::parse_expression;
using tomp::model::Symbol;
using tomp::model::TapeBuilder;

std::string parse_error(const std::string& text) {
  try {
    parse_expression(text, "f.toml", "dynamics.x");
  } catch (const ParseError& error) {
    return error.what();
  }
  return "no error";
}

std::string repeat(const std::string& piece, int count) {
  std::string text;
  for (int i = 0; i < count; ++i) text += piece;
  return text;
}

TEST(ExpressionLimits, NestingUpToTheLimitParses) {
  const int n = kMaxExpressionDepth - 1;
  EXPECT_NO_THROW(parse_expression(repeat("(", n) + "x" + repeat(")", n), "", "e"));
  EXPECT_NO_THROW(parse_expression(repeat("-", n) + "x", "", "e"));
  EXPECT_NO_THROW(parse_expression("x" + repeat("+x", n - 1), "", "e"));
}

TEST(ExpressionLimits, DeepParenthesesAreAnInputError) {
  // Beyond the length limit the text is rejected before parsing.
  const std::string message = parse_error(repeat("(", 5000) + "x" + repeat(")", 5000));
  EXPECT_NE(message.find("f.toml: dynamics.x: expression of 10001 characters exceeds the limit "
                         "of 10000 (split it with [definitions])"),
            std::string::npos)
      << message;
  const std::string deep = parse_error(repeat("(", 600) + "x" + repeat(")", 600));
  EXPECT_NE(deep.find("f.toml: dynamics.x: expression nested more than 500 levels deep (got 501; "
                      "the limit keeps the parser's recursion bounded: split it with "
                      "[definitions]) at column 501"),
            std::string::npos)
      << deep;
}

TEST(ExpressionLimits, SignChainsPowerChainsAndCallsAreBounded) {
  for (const std::string& text : {repeat("-", 3000) + "x",
                                  "x" + repeat("^x", 3000),
                                  "x" + repeat("^-x", 2000),
                                  repeat("sin(", 1000) + "x" + repeat(")", 1000)}) {
    const std::string message = parse_error(text);
    EXPECT_NE(message.find("nested more than 500 levels deep"), std::string::npos)
        << text.substr(0, 20) << ": " << message;
  }
}

TEST(ExpressionLimits, LongOperatorChainsAreBounded) {
  // x+x+...: the parser loops, but the tree it builds is as deep as the chain.
  const std::string message = parse_error("x" + repeat("+x", 1000));
  EXPECT_NE(message.find("nested more than 500 levels deep (got 501"), std::string::npos)
      << message;
  EXPECT_NE(parse_error("x" + repeat("*x", 1000)).find("nested more than 500"), std::string::npos);
}

TEST(ExpressionLimits, TooLongTextIsAnInputError) {
  const std::string text = "x" + repeat(" + 1", 2600);  // 10401 characters, shallow enough
  ASSERT_GT(text.size(), kMaxExpressionLength);
  const std::string message = parse_error(text);
  EXPECT_NE(message.find("expression of 10401 characters exceeds the limit of 10000"),
            std::string::npos)
      << message.substr(0, 200);
  EXPECT_LT(message.size(), 300u);  // the message quotes only the start of the text
  EXPECT_NO_THROW(parse_expression(std::string(kMaxExpressionLength - 1, ' ') + "x", "", "e"));
}

TEST(ExpressionLimits, DefinitionChainsAreBoundedWhenCompiled) {
  // Each definition alone is within the depth limit; 100 of them chained recurse deeper.
  std::vector<Expression> chain;
  struct Scope : tomp::model::Scope {
    std::vector<Expression>* chain = nullptr;
    Symbol lookup(std::string_view name) const override {
      if (name == "x") return Symbol::make_input(0);
      if (name.size() > 1 && name[0] == 'd') {
        return Symbol::make_definition(
            &(*chain)[static_cast<std::size_t>(std::stoi(std::string(name.substr(1))))]);
      }
      return {};
    }
  } scope;
  const int count = 100;
  chain.reserve(count);
  for (int i = 0; i < count; ++i) {
    const std::string previous = i == 0 ? "x" : "d" + std::to_string(i - 1);
    // previous + 1 + 1 + ...: a left chain, the previous definition at its bottom.
    chain.push_back(parse_expression(
        previous + repeat("+1", 300), "f.toml", "definitions.d" + std::to_string(i)));
  }
  scope.chain = &chain;
  TapeBuilder shallow(1);
  EXPECT_NO_THROW(shallow.compile(chain[5], scope));  // 6 x 301 levels: within the limit
  TapeBuilder builder(1);
  try {
    builder.compile(chain[count - 1], scope);
    ADD_FAILURE() << "no error";
  } catch (const ParseError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("expression nested more than " + std::to_string(kMaxCompileDepth) +
                           " levels deep through the definitions d98 -> d97"),
              std::string::npos)
        << message.substr(0, 300);
  }
  // The builder is usable afterwards: its depth was restored.
  EXPECT_NO_THROW(builder.compile(chain[0], scope));
}

}  // namespace
