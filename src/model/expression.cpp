// SPDX-License-Identifier: Apache-2.0
// Lexer and recursive-descent parser of the expression language (grammar in
// tomp/model/expression.hpp). Every token keeps its 1-based column so that later stages
// can point at the offending name or operator.
#include "tomp/model/expression.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <string>

namespace tomp::model {

std::string expression_message(std::string_view file,
                               std::string_view key,
                               std::string_view what,
                               int column,
                               std::string_view text) {
  std::string message;
  if (!file.empty()) message += fmt::format("{}: ", file);
  if (!key.empty()) message += fmt::format("{}: ", key);
  message += fmt::format("{} at column {} in \"{}\"", what, column, text);
  return message;
}

ParseError expression_error(const Expression& expression, int column, std::string_view what) {
  return ParseError(
      expression_message(expression.file, expression.key, what, column, expression.text),
      SourceLocation{.file = expression.file,
                     .key = expression.key,
                     .line = 0,
                     .column = column,
                     .excerpt = expression.text});
}

namespace {

struct Token {
  enum class Kind { kNumber, kName, kOperator, kEnd };
  Kind kind = Kind::kEnd;
  std::string text;
  double number = 0.0;
  int column = 0;
};

bool is_name_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '_'; }
bool is_name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }
bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

Node make_node(Node::Kind kind, int column) {
  Node node;
  node.kind = kind;
  node.column = column;
  return node;
}

std::string too_deep(int depth) {
  return fmt::format(
      "expression nested more than {} levels deep (got {}; the limit keeps the "
      "parser's recursion bounded: split it with [definitions])",
      kMaxExpressionDepth,
      depth);
}

class Parser {
 public:
  explicit Parser(Expression& expression) : e_(expression), text_(expression.text) { next(); }

  Node parse() {
    if (token_.kind == Token::Kind::kEnd) fail(token_.column, "empty expression");
    Node root = sum();
    if (token_.kind != Token::Kind::kEnd) {
      if (token_.text == ")") fail(token_.column, "unbalanced ')'");
      fail(token_.column, fmt::format("unexpected '{}'", token_.text));
    }
    return root;
  }

 private:
  [[noreturn]] void fail(int column, std::string_view what) const {
    throw expression_error(e_, column, what);
  }

  bool is_operator(std::string_view op) const {
    return token_.kind == Token::Kind::kOperator && token_.text == op;
  }

  // Reads the next token into token_.
  void next() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_])) != 0) {
      ++pos_;
    }
    token_ = Token{};
    token_.column = static_cast<int>(pos_) + 1;
    if (pos_ >= text_.size()) return;
    const char c = text_[pos_];
    if (is_digit(c) || (c == '.' && pos_ + 1 < text_.size() && is_digit(text_[pos_ + 1]))) {
      number();
      return;
    }
    if (is_name_start(c)) {
      const std::size_t start = pos_;
      while (pos_ < text_.size() && is_name_char(text_[pos_])) ++pos_;
      token_.kind = Token::Kind::kName;
      token_.text = std::string(text_.substr(start, pos_ - start));
      return;
    }
    if (std::string_view("+-*/^(),").find(c) != std::string_view::npos) {
      token_.kind = Token::Kind::kOperator;
      token_.text = std::string(1, c);
      ++pos_;
      return;
    }
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte >= 0x7f) {
      fail(token_.column, fmt::format("unexpected character (byte 0x{:02x})", byte));
    }
    fail(token_.column, fmt::format("unexpected character '{}'", c));
  }

  // digits [. digits] [(e|E) [+-] digits], or . digits ...
  void number() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && is_digit(text_[pos_])) ++pos_;
    if (pos_ < text_.size() && text_[pos_] == '.') {
      ++pos_;
      while (pos_ < text_.size() && is_digit(text_[pos_])) ++pos_;
    }
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      std::size_t p = pos_ + 1;
      if (p < text_.size() && (text_[p] == '+' || text_[p] == '-')) ++p;
      if (p < text_.size() && is_digit(text_[p])) {
        while (p < text_.size() && is_digit(text_[p])) ++p;
        pos_ = p;
      } else {
        // "1e", "2e+" or "3ex": an exponent without digits.
        while (p < text_.size() && is_name_char(text_[p])) ++p;
        fail(static_cast<int>(start) + 1,
             fmt::format("malformed number '{}'", text_.substr(start, p - start)));
      }
    }
    const std::string literal(text_.substr(start, pos_ - start));
    token_.kind = Token::Kind::kNumber;
    token_.text = literal;
    // from_chars: independent of the C locale (a decimal comma would break strtod).
    const auto [end, error] =
        std::from_chars(literal.data(), literal.data() + literal.size(), token_.number);
    if (error != std::errc() || end != literal.data() + literal.size()) {
      fail(static_cast<int>(start) + 1, fmt::format("number '{}' is out of range", literal));
    }
    if (pos_ < text_.size() && (is_name_char(text_[pos_]) || text_[pos_] == '.')) {
      fail(static_cast<int>(pos_) + 1,
           fmt::format("missing operator before '{}'", text_.substr(pos_, 1)));
    }
  }

  Node binary(Node::Kind kind, Node left, Node right, int column) {
    Node node = make_node(kind, column);
    node.height = 1 + std::max(left.height, right.height);
    node.children.push_back(std::move(left));
    node.children.push_back(std::move(right));
    check_height(node);
    return node;
  }

  // A chain a+b+c+... grows the tree without recursing here, but every later stage
  // recurses over it.
  void check_height(const Node& node) const {
    if (node.height > kMaxExpressionDepth) fail(node.column, too_deep(node.height));
  }

  // Counts one level of the parser's own recursion; the guard undoes it on return.
  struct Nesting {
    explicit Nesting(Parser& parser, int column) : p(parser) {
      if (++p.nesting_ > kMaxExpressionDepth) p.fail(column, too_deep(p.nesting_));
    }
    ~Nesting() { --p.nesting_; }
    Nesting(const Nesting&) = delete;
    Nesting& operator=(const Nesting&) = delete;
    Parser& p;
  };

  Node sum() {
    Node left = product();
    while (is_operator("+") || is_operator("-")) {
      const Node::Kind kind = token_.text == "+" ? Node::Kind::kAdd : Node::Kind::kSubtract;
      const int column = token_.column;
      next();
      left = binary(kind, std::move(left), product(), column);
    }
    return left;
  }

  Node product() {
    Node left = unary();
    while (is_operator("*") || is_operator("/")) {
      const Node::Kind kind = token_.text == "*" ? Node::Kind::kMultiply : Node::Kind::kDivide;
      const int column = token_.column;
      next();
      left = binary(kind, std::move(left), unary(), column);
    }
    return left;
  }

  // Unary signs bind looser than '^': -x^2 is -(x^2).
  Node unary() {
    if (is_operator("-") || is_operator("+")) return signed_operand([this] { return unary(); });
    return power();
  }

  template <class Operand>
  Node signed_operand(Operand operand) {
    const bool negate = token_.text == "-";
    const int column = token_.column;
    const Nesting nesting(*this, column);
    next();
    Node inner = operand();
    if (!negate) return inner;
    Node node = make_node(Node::Kind::kNegate, column);
    node.height = 1 + inner.height;
    node.children.push_back(std::move(inner));
    check_height(node);
    return node;
  }

  Node power() {
    Node base = primary();
    if (is_operator("^")) {
      const int column = token_.column;
      const Nesting nesting(*this, column);
      next();
      return binary(Node::Kind::kPower, std::move(base), exponent(), column);
    }
    return base;
  }

  // The right operand of '^' may carry signs: x^-2 is x^(-2); 2^-x^2 is 2^(-(x^2)).
  Node exponent() {
    if (is_operator("-") || is_operator("+")) return signed_operand([this] { return exponent(); });
    return power();
  }

  Node primary() {
    const Token token = token_;
    switch (token.kind) {
      case Token::Kind::kNumber: {
        next();
        Node node = make_node(Node::Kind::kNumber, token.column);
        node.number = token.number;
        return node;
      }
      case Token::Kind::kName: {
        next();
        if (!is_operator("(")) {
          Node node = make_node(Node::Kind::kName, token.column);
          node.name = token.text;
          return node;
        }
        const int open = token_.column;
        const Nesting nesting(*this, open);
        next();
        Node call = make_node(Node::Kind::kCall, token.column);
        call.name = token.text;
        if (is_operator(")")) {
          next();
          return call;
        }
        call.children.push_back(sum());
        while (is_operator(",")) {
          next();
          call.children.push_back(sum());
        }
        if (!is_operator(")")) missing_parenthesis(open);
        next();
        for (const Node& argument : call.children) {
          call.height = std::max(call.height, 1 + argument.height);
        }
        check_height(call);
        return call;
      }
      case Token::Kind::kOperator: {
        if (token.text == "(") {
          const Nesting nesting(*this, token.column);
          next();
          Node inner = sum();
          if (!is_operator(")")) missing_parenthesis(token.column);
          next();
          return inner;
        }
        fail(token.column, fmt::format("expected a number, a name or '(' before '{}'", token.text));
      }
      case Token::Kind::kEnd:
        break;
    }
    fail(token.column, "unexpected end of expression");
  }

  [[noreturn]] void missing_parenthesis(int open_column) const {
    if (token_.kind == Token::Kind::kEnd) {
      fail(open_column, "'(' is never closed");
    }
    fail(token_.column, fmt::format("expected ')' or ',' before '{}'", token_.text));
  }

  Expression& e_;
  std::string_view text_;
  std::size_t pos_ = 0;
  Token token_;
  int nesting_ = 0;  // current depth of the recursive productions (Nesting)
};

}  // namespace

Expression parse_expression(std::string_view text, std::string_view file, std::string_view key) {
  Expression expression;
  expression.file = std::string(file);
  expression.key = std::string(key);
  if (text.size() > kMaxExpressionLength) {
    // The message quotes only the start: the whole text would drown it.
    std::string message;
    if (!file.empty()) message += fmt::format("{}: ", file);
    if (!key.empty()) message += fmt::format("{}: ", key);
    message += fmt::format(
        "expression of {} characters exceeds the limit of {} (split it with [definitions]) "
        "in \"{}...\"",
        text.size(),
        kMaxExpressionLength,
        text.substr(0, 40));
    throw ParseError(message,
                     SourceLocation{.file = expression.file,
                                    .key = expression.key,
                                    .line = 0,
                                    .column = 1,
                                    .excerpt = std::string(text.substr(0, 40))});
  }
  expression.text = std::string(text);
  Parser parser(expression);
  expression.root = parser.parse();
  return expression;
}

std::string canonical_text(const Node& node) {
  switch (node.kind) {
    case Node::Kind::kNumber:
      return fmt::format("{}", node.number);
    case Node::Kind::kName:
      return node.name;
    case Node::Kind::kCall: {
      std::string text = fmt::format("{}(", node.name);
      for (std::size_t i = 0; i < node.children.size(); ++i) {
        if (i > 0) text += ",";
        text += canonical_text(node.children[i]);
      }
      text += ")";
      return text;
    }
    case Node::Kind::kNegate:
      return fmt::format("(-{})", canonical_text(node.children[0]));
    default:
      break;
  }
  const char* op = node.kind == Node::Kind::kAdd        ? "+"
                   : node.kind == Node::Kind::kSubtract ? "-"
                   : node.kind == Node::Kind::kMultiply ? "*"
                   : node.kind == Node::Kind::kDivide   ? "/"
                                                        : "^";
  return fmt::format(
      "({}{}{})", canonical_text(node.children[0]), op, canonical_text(node.children[1]));
}

}  // namespace tomp::model
