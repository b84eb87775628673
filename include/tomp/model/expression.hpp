// SPDX-License-Identifier: Apache-2.0
// The expression language of problem files (problem-format.md, "Expressions"): the syntax
// tree and the parser. An expression is text such as "v*cos(theta) + 0.5*x^-2"; parsing
// turns it into a tree of Nodes that remembers the column of every name and operator, so
// that the checker and the compiler (tape_builder.hpp) can report errors precisely:
//
//     brach.toml: dynamics.x: unknown name 'vv' at column 1 in "vv*cos(theta)"
//
// Grammar (lowest precedence first):
//     sum     := product (('+' | '-') product)*
//     product := unary (('*' | '/') unary)*
//     unary   := ('-' | '+') unary | power
//     power   := primary ('^' exponent)?          right-associative
//     exponent:= ('-' | '+') exponent | power      so x^-2 is x^(-2) and -x^2 is -(x^2)
//     primary := number | name | name '(' sum (',' sum)* ')' | '(' sum ')'
// Numbers: 1, 2.5, 1e-3, .5, 3. (a sign is unary minus).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "tomp/error.hpp"

namespace tomp::model {

/// One node of an expression tree.
struct Node {
  /// What the node is.
  enum class Kind {
    kNumber,    ///< a literal; `number`
    kName,      ///< a name (constant, state, ...); `name`
    kCall,      ///< a function call; `name` and the arguments in `children`
    kNegate,    ///< unary minus of children[0]
    kAdd,       ///< children[0] + children[1]
    kSubtract,  ///< children[0] - children[1]
    kMultiply,  ///< children[0] * children[1]
    kDivide,    ///< children[0] / children[1]
    kPower,     ///< children[0] ^ children[1]
  };
  Kind kind = Kind::kNumber;
  double number = 0.0;         ///< value of a kNumber
  std::string name;            ///< the name of a kName or kCall
  int column = 0;              ///< 1-based column of the node's token in the text
  std::vector<Node> children;  ///< operands or arguments
  /// Height of the subtree (1 for a leaf), at most kMaxExpressionDepth for a parsed tree.
  int height = 1;
};

/// Longest expression text parse_expression accepts (characters). Far above any written
/// formula; a longer one is an input error (split it with [definitions]).
inline constexpr std::size_t kMaxExpressionLength = 10000;
/// Deepest nesting parse_expression accepts: parentheses, signs and '^' chains each add a
/// level, and so does every operator of a left-to-right chain (a+b+c is two levels).
/// Parsing, checking and compiling recurse over the tree, so the bound keeps the stack
/// small on hostile input such as "((((...x" or "-----...x"; a deeper one is an input error.
inline constexpr int kMaxExpressionDepth = 500;

/// A parsed expression together with where it came from.
struct Expression {
  std::string text;  ///< the expression as written
  std::string file;  ///< the file it came from (may be empty)
  std::string key;   ///< dotted TOML key, e.g. "dynamics.x"
  Node root;         ///< the syntax tree
};

/// The complete message of an error in an expression:
/// `<file>: <key>: <what> at column <column> in "<text>"` (the file part is left out when
/// the file name is empty).
std::string expression_message(std::string_view file,
                               std::string_view key,
                               std::string_view what,
                               int column,
                               std::string_view text);

/// A ParseError for an error at `column` of expression `expression`; see expression_message.
ParseError expression_error(const Expression& expression, int column, std::string_view what);

/// Parses `text`; file and key are used in messages and kept in the result. Throws ParseError
/// (with file, key, column and the text as excerpt) for a malformed expression: an unexpected
/// character or token, a malformed number, a missing parenthesis, an empty expression, a
/// text longer than kMaxExpressionLength or nested deeper than kMaxExpressionDepth.
Expression parse_expression(std::string_view text, std::string_view file, std::string_view key);

/// A canonical text of a tree (fully parenthesized), used to recognise equal expressions.
std::string canonical_text(const Node& node);

}  // namespace tomp::model
