// SPDX-License-Identifier: Apache-2.0
// The checker and compiler of expressions: TapeBuilder turns expression trees into one Tape,
// resolving names through a Scope that says what a name means in the context (an input of
// the tape, a constant, a named definition, or a name not allowed there), checking
// function names and arities and cycles among definitions, and optimizing as it goes:
//   - constant folding: an operation on constants is computed at compile time (with the
//     same kernel the tape runs), and x+0, x*1, x/1, x^1, 0-x, x*-1 are simplified;
//   - common-subexpression elimination: an operation already on the tape with the same
//     operands is not emitted twice (within an expression, across the outputs of the
//     tape, and across the uses of a definition, which is compiled once per tape);
//   - dead-code elimination: finish() keeps only what the outputs need;
//   - fusion in finish(): a product used only by an addition, subtraction or product is
//     computed in that instruction (kMulAdd, ...; exactly the same operations), up to sums
//     of three products (kDot3) and x*k1 + k2 (kMulCAddC); sin(x) and cos(x) of one x
//     become one kSinCos.
//
//     class MyScope : public tomp::model::Scope { ... };   // "x" -> input 0
//     tomp::model::TapeBuilder builder(1);
//     builder.add_output(builder.compile(tomp::model::parse_expression("x^2+1", "", "f"), scope));
//     tomp::model::Tape tape = builder.finish();
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include "tomp/model/expression.hpp"
#include "tomp/model/tape.hpp"

namespace tomp::model {

/// A value during compilation: a constant, or node `id` of the builder: an input i has
/// id i, the result of instruction k the id kFirstInstruction + k.
struct Value {
  static constexpr int kFirstInstruction = 1 << 30;
  bool constant = false;
  double number = 0.0;  ///< the value of a constant
  int id = -1;          ///< the node of a non-constant
};

/// What a name means in a context.
struct Symbol {
  enum class Kind {
    kUnknown,     ///< not a name of the problem
    kInput,       ///< input `input` of the tape
    kConstant,    ///< the number `number`
    kDefinition,  ///< a named subexpression: `definition`, compiled in the same scope
    kForbidden,   ///< a name of the problem that the context does not allow; `reason`
  };
  Kind kind = Kind::kUnknown;
  int input = -1;
  double number = 0.0;
  const Expression* definition = nullptr;
  std::string reason;  ///< for kForbidden: the complete "what" of the message

  /// Input i of the tape.
  static Symbol make_input(int i) {
    Symbol s;
    s.kind = Kind::kInput;
    s.input = i;
    return s;
  }
  /// A constant.
  static Symbol make_constant(double number) {
    Symbol s;
    s.kind = Kind::kConstant;
    s.number = number;
    return s;
  }
  /// A named subexpression.
  static Symbol make_definition(const Expression* definition) {
    Symbol s;
    s.kind = Kind::kDefinition;
    s.definition = definition;
    return s;
  }
  /// A name the context does not allow; reason is the message.
  static Symbol make_forbidden(std::string reason) {
    Symbol s;
    s.kind = Kind::kForbidden;
    s.reason = std::move(reason);
    return s;
  }
};

class TapeBuilder;

/// Name resolution of one context (dynamics, a boundary condition, a constant, ...).
class Scope {
 public:
  virtual ~Scope() = default;
  /// What `name` means here. The built-in constants pi and e are resolved by the builder
  /// only when the scope returns kUnknown.
  virtual Symbol lookup(std::string_view name) const = 0;
  /// Compiles a call of a function that is not built in (e.g. initial(x) in a boundary
  /// condition), or returns nullopt when `call.name` is no function of this context. May
  /// throw the ParseError of a wrong use (through builder.error()).
  virtual std::optional<Value> call(TapeBuilder& /*builder*/,
                                    const Expression& /*expression*/,
                                    const Node& /*call*/) const {
    return std::nullopt;
  }
};

/// Deepest recursion of TapeBuilder::compile, counted over the nodes of an expression and of
/// the definitions it uses (each expression alone is at most kMaxExpressionDepth deep, but a
/// chain of definitions adds up). A deeper one is an input error naming the definitions.
inline constexpr int kMaxCompileDepth = 4 * kMaxExpressionDepth;

/// The optimizations of TapeBuilder::finish() that do not change a single value (all on by
/// default). Switched off, the tape is the plain program: the reference the tests compare
/// the optimized tapes with, bit for bit.
struct TapeOptions {
  /// Fused instructions (kMulAdd, ..., kDot3, kMulCAddC) and kSinCos pairs.
  bool fuse = true;
  /// List scheduling: the instructions reordered so that dependent ones are apart.
  bool schedule = true;
};

/// Compiles expressions into one Tape; see the header comment.
class TapeBuilder {
 public:
  /// A builder for a tape with (at least) num_inputs inputs; input(i) with a larger i adds
  /// inputs (an endpoint tape learns its interior events while compiling).
  explicit TapeBuilder(int num_inputs, TapeOptions options = {});

  /// Checks and compiles `expression` in `scope`. Throws ParseError for an unknown name or
  /// function, a wrong number of arguments, a name the scope forbids, or a cycle among
  /// definitions (the message names the cycle).
  Value compile(const Expression& expression, const Scope& scope);
  /// Compiles one node of `expression` (a subexpression, e.g. an argument of a special call).
  Value compile(const Expression& expression, const Node& node, const Scope& scope);

  /// Appends an output of the tape.
  void add_output(Value value);
  /// The value of input i (i >= 0).
  Value input(int i);
  /// A constant.
  static Value constant(double number) { return Value{.constant = true, .number = number}; }
  /// The value of op(a, b, c; imm), folded, simplified or shared where possible. Not for
  /// kSinCos and the fused instructions of more than 3 operands or of two constants
  /// (InvalidArgument): finish() forms them.
  Value apply(Op op, Value a, Value b = {}, Value c = {}, double imm = 0.0);

  /// The ParseError for `what` at `column` of `expression`; when the error arises inside a
  /// definition used by another expression, the message adds where it is used:
  /// `... (in 'speed', used by dynamics.x) at column ...`.
  ParseError error(const Expression& expression, int column, std::string_view what) const;

  /// The finished tape (dead code removed). The builder is left empty.
  Tape finish();

  /// Number of instructions emitted so far (before dead-code elimination).
  int num_instructions() const { return static_cast<int>(nodes_.size()); }

 private:
  struct NodeData {
    Op op = Op::kAdd;
    Value a, b, c, d, e, f;  // d, e, f: fused instructions of 4 or 6 operands (fuse())
    double imm = 0.0;
    double imm2 = 0.0;  // fused instructions of two constants (fuse())
  };
  using Key =
      std::tuple<int, int, int, int, std::uint64_t, std::uint64_t, std::uint64_t, std::uint64_t>;

  Value compile_node(const Expression& expression, const Node& node, const Scope& scope);
  Value compile_name(const Expression& expression, const Node& node, const Scope& scope);
  Value compile_call(const Expression& expression, const Node& node, const Scope& scope);
  Value emit(Op op, Value a, Value b, Value c, double imm);
  // Fuses products into the one operation that uses them (kMulAdd, ..., kDot3), see tape.hpp.
  void fuse(std::vector<char>& live);
  // The order of the live instructions on the tape (partner: the sine-cosine pairs); the
  // program order without options_.schedule.
  std::vector<std::size_t> schedule(const std::vector<char>& live,
                                    const std::vector<std::ptrdiff_t>& partner) const;

  int num_inputs_ = 0;
  TapeOptions options_;
  std::vector<NodeData> nodes_;  // the instructions; node id kFirstInstruction + index
  std::map<Key, int> known_;     // CSE: operation and operands -> node
  std::vector<Value> outputs_;
  // Compiled definitions, per scope (a name may mean different inputs in another scope).
  std::map<std::pair<const Scope*, const Expression*>, Value> definitions_;
  std::vector<const Expression*> stack_;  // expressions being compiled, outermost first
  std::vector<std::string> stack_names_;  // their definition names ("" for the outermost)
  int depth_ = 0;                         // current recursion depth of compile_node
};

/// The built-in functions: name, number of arguments and operation; nullptr if unknown.
struct BuiltinFunction {
  const char* name;
  int arity;
  Op op;
};
const BuiltinFunction* find_builtin_function(std::string_view name);

/// True for the names the language reserves: the built-in constants and functions.
bool is_reserved_name(std::string_view name);

}  // namespace tomp::model
