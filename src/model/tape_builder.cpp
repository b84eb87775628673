// SPDX-License-Identifier: Apache-2.0
// The expression compiler: name resolution and checks, constant folding, algebraic
// simplifications that are exact in IEEE arithmetic, common-subexpression elimination by
// hashing (operation, operands), and dead-code elimination with register assignment in
// finish().
#include "tomp/model/tape_builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <queue>

#include "tomp/error.hpp"

namespace tomp::model {

namespace {

constexpr BuiltinFunction kBuiltins[] = {
    {"sin", 1, Op::kSin},     {"cos", 1, Op::kCos},   {"tan", 1, Op::kTan},
    {"asin", 1, Op::kAsin},   {"acos", 1, Op::kAcos}, {"atan", 1, Op::kAtan},
    {"sinh", 1, Op::kSinh},   {"cosh", 1, Op::kCosh}, {"tanh", 1, Op::kTanh},
    {"exp", 1, Op::kExp},     {"log", 1, Op::kLog},   {"log10", 1, Op::kLog10},
    {"sqrt", 1, Op::kSqrt},   {"abs", 1, Op::kAbs},   {"sign", 1, Op::kSign},
    {"atan2", 2, Op::kAtan2}, {"pow", 2, Op::kPow},   {"hypot", 2, Op::kHypot},
    {"min", 2, Op::kMin},     {"max", 2, Op::kMax},   {"if", 3, Op::kSelect},
};

constexpr double kPi = 3.14159265358979323846;
constexpr double kE = 2.71828182845904523536;

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

bool is_constant(const Value& v, double number) { return v.constant && v.number == number; }

}  // namespace

const BuiltinFunction* find_builtin_function(std::string_view name) {
  for (const BuiltinFunction& f : kBuiltins) {
    if (name == f.name) return &f;
  }
  return nullptr;
}

bool is_reserved_name(std::string_view name) {
  return name == "pi" || name == "e" || find_builtin_function(name) != nullptr;
}

const char* to_string(Op op) {
  switch (op) {
    case Op::kAdd:
      return "add";
    case Op::kSub:
      return "sub";
    case Op::kMul:
      return "mul";
    case Op::kDiv:
      return "div";
    case Op::kNeg:
      return "neg";
    case Op::kSquare:
      return "square";
    case Op::kPowInt:
      return "powi";
    case Op::kPow:
      return "pow";
    case Op::kAddC:
      return "addc";
    case Op::kSubC:
      return "subc";
    case Op::kCSub:
      return "csub";
    case Op::kMulC:
      return "mulc";
    case Op::kDivC:
      return "divc";
    case Op::kCDiv:
      return "cdiv";
    case Op::kSin:
      return "sin";
    case Op::kCos:
      return "cos";
    case Op::kSinCos:
      return "sincos";
    case Op::kTan:
      return "tan";
    case Op::kAsin:
      return "asin";
    case Op::kAcos:
      return "acos";
    case Op::kAtan:
      return "atan";
    case Op::kSinh:
      return "sinh";
    case Op::kCosh:
      return "cosh";
    case Op::kTanh:
      return "tanh";
    case Op::kExp:
      return "exp";
    case Op::kLog:
      return "log";
    case Op::kLog10:
      return "log10";
    case Op::kSqrt:
      return "sqrt";
    case Op::kAbs:
      return "abs";
    case Op::kSign:
      return "sign";
    case Op::kAtan2:
      return "atan2";
    case Op::kHypot:
      return "hypot";
    case Op::kMin:
      return "min";
    case Op::kMax:
      return "max";
    case Op::kSelect:
      return "if";
    case Op::kMulAdd:
      return "muladd";
    case Op::kMulSub:
      return "mulsub";
    case Op::kSubMul:
      return "submul";
    case Op::kMulMul:
      return "mulmul";
    case Op::kMulCMul:
      return "mulcmul";
    case Op::kMulCAdd:
      return "mulcadd";
    case Op::kMulCSub:
      return "mulcsub";
    case Op::kSubMulC:
      return "submulc";
    case Op::kMulMulAdd:
      return "mulmuladd";
    case Op::kMulMulSub:
      return "mulmulsub";
    case Op::kMulCMulAdd:
      return "mulcmuladd";
    case Op::kMulCMulSub:
      return "mulcmulsub";
    case Op::kMulMulCSub:
      return "mulmulcsub";
    case Op::kMulCMulCAdd:
      return "mulcmulcadd";
    case Op::kMulCMulCSub:
      return "mulcmulcsub";
    case Op::kMulCAddC:
      return "mulcaddc";
    case Op::kDot3:
      return "dot3";
  }
  return "unknown";
}

int num_operands(Op op) {
  switch (op) {
    case Op::kAdd:
    case Op::kSub:
    case Op::kMul:
    case Op::kDiv:
    case Op::kPow:
    case Op::kAtan2:
    case Op::kHypot:
    case Op::kMin:
    case Op::kMax:
    case Op::kMulCMul:
    case Op::kMulCAdd:
    case Op::kMulCSub:
    case Op::kSubMulC:
    case Op::kMulCMulCAdd:
    case Op::kMulCMulCSub:
      return 2;
    case Op::kSelect:
    case Op::kMulAdd:
    case Op::kMulSub:
    case Op::kSubMul:
    case Op::kMulMul:
    case Op::kMulCMulAdd:
    case Op::kMulCMulSub:
    case Op::kMulMulCSub:
      return 3;
    case Op::kMulMulAdd:
    case Op::kMulMulSub:
      return 4;
    case Op::kDot3:
      return 6;
    default:
      return 1;
  }
}

bool has_immediate(Op op) {
  switch (op) {
    case Op::kPowInt:
    case Op::kAddC:
    case Op::kSubC:
    case Op::kCSub:
    case Op::kMulC:
    case Op::kDivC:
    case Op::kCDiv:
    case Op::kMulCMul:
    case Op::kMulCAdd:
    case Op::kMulCSub:
    case Op::kSubMulC:
    case Op::kMulCMulAdd:
    case Op::kMulCMulSub:
    case Op::kMulMulCSub:
    case Op::kMulCMulCAdd:
    case Op::kMulCMulCSub:
    case Op::kMulCAddC:
      return true;
    default:
      return false;
  }
}

bool has_second_immediate(Op op) {
  return op == Op::kMulCMulCAdd || op == Op::kMulCMulCSub || op == Op::kMulCAddC;
}

int num_elementary(Op op) {
  switch (op) {
    case Op::kDot3:
      return 5;
    case Op::kMulMulAdd:
    case Op::kMulMulSub:
    case Op::kMulCMulAdd:
    case Op::kMulCMulSub:
    case Op::kMulMulCSub:
    case Op::kMulCMulCAdd:
    case Op::kMulCMulCSub:
      return 3;
    case Op::kSinCos:
    case Op::kMulCAddC:
      return 2;
    default:
      return op >= Op::kMulAdd ? 2 : 1;
  }
}

int Tape::num_operations() const {
  int count = 0;
  for (const Instruction& ins : code()) count += num_elementary(ins.op);
  return count;
}

bool Tape::output_is_constant(int i, double* value) const {
  const int reg = outputs_.at(static_cast<std::size_t>(i));
  for (const auto& [r, v] : constants_) {
    if (r == reg) {
      if (value != nullptr) *value = v;
      return true;
    }
  }
  return false;
}

std::string Tape::listing() const {
  std::string text;
  for (const auto& [reg, value] : constants_) text += fmt::format("r{} = {}\n", reg, value);
  for (const Instruction& ins : code()) {
    text += fmt::format("r{}", ins.out);
    if (ins.op == Op::kSinCos) text += fmt::format(", r{}", ins.out + 1);  // sine, cosine
    text += fmt::format(" = {} r{}", to_string(ins.op), ins.a);
    const int n = num_operands(ins.op);
    if (n >= 2) text += fmt::format(" r{}", ins.b);
    if (n >= 3) text += fmt::format(" r{}", ins.c);
    if (n >= 4) text += fmt::format(" r{}", ins.d);
    if (n >= 5) text += fmt::format(" r{} r{}", ins.e, ins.f);
    if (has_immediate(ins.op)) text += fmt::format(" {}", ins.imm);
    if (has_second_immediate(ins.op)) text += fmt::format(" {}", ins.imm2);
    text += "\n";
  }
  for (std::size_t i = 0; i < outputs_.size(); ++i) {
    text += fmt::format("out{} = r{}\n", i, outputs_[i]);
  }
  return text;
}

TapeBuilder::TapeBuilder(int num_inputs, TapeOptions options)
    : num_inputs_(num_inputs), options_(options) {}

Value TapeBuilder::input(int i) {
  num_inputs_ = std::max(num_inputs_, i + 1);
  return Value{.constant = false, .id = i};
}

void TapeBuilder::add_output(Value value) { outputs_.push_back(value); }

ParseError TapeBuilder::error(const Expression& expression,
                              int column,
                              std::string_view what) const {
  if (!stack_.empty() && stack_.front() != &expression) {
    std::string name;
    for (std::size_t i = 0; i < stack_.size(); ++i) {
      if (stack_[i] == &expression) name = stack_names_[i];
    }
    return expression_error(
        expression,
        column,
        fmt::format("{} (in '{}', used by {})", what, name, stack_.front()->key));
  }
  return expression_error(expression, column, what);
}

Value TapeBuilder::compile(const Expression& expression, const Scope& scope) {
  return compile(expression, expression.root, scope);
}

Value TapeBuilder::compile(const Expression& expression, const Node& node, const Scope& scope) {
  const bool push = stack_.empty() || stack_.back() != &expression;
  if (push) {
    stack_.push_back(&expression);
    stack_names_.emplace_back();
  }
  struct Pop {
    TapeBuilder* self;
    bool active;
    ~Pop() {
      if (active) {
        self->stack_.pop_back();
        self->stack_names_.pop_back();
      }
    }
  } pop{this, push};
  return compile_node(expression, node, scope);
}

Value TapeBuilder::compile_node(const Expression& expression,
                                const Node& node,
                                const Scope& scope) {
  struct Depth {
    int& depth;
    ~Depth() { --depth; }
  } depth{++depth_};
  if (depth_ > kMaxCompileDepth) {
    std::string chain;
    for (const std::string& name : stack_names_) {
      if (name.empty()) continue;
      chain += chain.empty() ? name : " -> " + name;
    }
    throw error(expression,
                node.column,
                fmt::format("expression nested more than {} levels deep through the definitions "
                            "{} (the limit keeps the compiler's recursion bounded)",
                            kMaxCompileDepth,
                            chain.size() > 200 ? chain.substr(0, 200) + "..." : chain));
  }
  switch (node.kind) {
    case Node::Kind::kNumber:
      return constant(node.number);
    case Node::Kind::kName:
      return compile_name(expression, node, scope);
    case Node::Kind::kCall:
      return compile_call(expression, node, scope);
    case Node::Kind::kNegate:
      return apply(Op::kNeg, compile_node(expression, node.children[0], scope));
    case Node::Kind::kAdd:
    case Node::Kind::kSubtract:
    case Node::Kind::kMultiply:
    case Node::Kind::kDivide:
    case Node::Kind::kPower: {
      const Value a = compile_node(expression, node.children[0], scope);
      const Value b = compile_node(expression, node.children[1], scope);
      const Op op = node.kind == Node::Kind::kAdd        ? Op::kAdd
                    : node.kind == Node::Kind::kSubtract ? Op::kSub
                    : node.kind == Node::Kind::kMultiply ? Op::kMul
                    : node.kind == Node::Kind::kDivide   ? Op::kDiv
                                                         : Op::kPow;
      return apply(op, a, b);
    }
  }
  throw expression_error(expression, node.column, "internal error: unknown node");
}

Value TapeBuilder::compile_name(const Expression& expression,
                                const Node& node,
                                const Scope& scope) {
  const Symbol symbol = scope.lookup(node.name);
  switch (symbol.kind) {
    case Symbol::Kind::kInput:
      return input(symbol.input);
    case Symbol::Kind::kConstant:
      return constant(symbol.number);
    case Symbol::Kind::kForbidden:
      throw error(expression, node.column, symbol.reason);
    case Symbol::Kind::kDefinition: {
      const auto key = std::make_pair(&scope, symbol.definition);
      if (const auto known = definitions_.find(key); known != definitions_.end()) {
        return known->second;
      }
      const auto open = std::find(stack_.begin(), stack_.end(), symbol.definition);
      if (open != stack_.end()) {
        // The definition at `open` is the one referenced here (its stack name may be empty
        // when it is the outermost expression).
        std::string cycle = node.name;
        for (auto i = static_cast<std::size_t>(open - stack_.begin()) + 1; i < stack_.size(); ++i) {
          cycle += fmt::format(" -> {}", stack_names_[i]);
        }
        cycle += fmt::format(" -> {}", node.name);
        throw error(expression, node.column, fmt::format("cyclic definition: {}", cycle));
      }
      stack_.push_back(symbol.definition);
      stack_names_.push_back(node.name);
      struct Pop {
        TapeBuilder* self;
        ~Pop() {
          self->stack_.pop_back();
          self->stack_names_.pop_back();
        }
      } pop{this};
      const Value value = compile_node(*symbol.definition, symbol.definition->root, scope);
      definitions_[key] = value;
      return value;
    }
    case Symbol::Kind::kUnknown:
      break;
  }
  if (node.name == "pi") return constant(kPi);
  if (node.name == "e") return constant(kE);
  if (find_builtin_function(node.name) != nullptr) {
    throw error(expression,
                node.column,
                fmt::format("'{}' is a function: write {}(...)", node.name, node.name));
  }
  throw error(expression, node.column, fmt::format("unknown name '{}'", node.name));
}

Value TapeBuilder::compile_call(const Expression& expression,
                                const Node& node,
                                const Scope& scope) {
  const BuiltinFunction* builtin = find_builtin_function(node.name);
  if (builtin == nullptr) {
    if (std::optional<Value> special = scope.call(*this, expression, node)) return *special;
    if (scope.lookup(node.name).kind != Symbol::Kind::kUnknown || node.name == "pi" ||
        node.name == "e") {
      throw error(expression, node.column, fmt::format("'{}' is not a function", node.name));
    }
    throw error(expression, node.column, fmt::format("unknown function '{}'", node.name));
  }
  const int given = static_cast<int>(node.children.size());
  if (given != builtin->arity) {
    throw error(expression,
                node.column,
                fmt::format("'{}' takes {} argument{}, got {}",
                            node.name,
                            builtin->arity,
                            builtin->arity == 1 ? "" : "s",
                            given));
  }
  Value args[3];
  for (int i = 0; i < given; ++i) {
    args[i] = compile_node(expression, node.children[static_cast<std::size_t>(i)], scope);
  }
  return apply(builtin->op, args[0], args[1], args[2]);
}

Value TapeBuilder::apply(Op op, Value a, Value b, Value c, double imm) {
  if (op == Op::kSinCos || num_operands(op) > 3 || has_second_immediate(op)) {
    // Two results, more than three operands or two constants: formed by finish() only.
    throw InvalidArgument(
        fmt::format("TapeBuilder::apply: {} is formed by finish() only", to_string(op)));
  }
  const int n = num_operands(op);
  const bool all_constant = a.constant && (n < 2 || b.constant) && (n < 3 || c.constant);
  if (all_constant) {
    return constant(model::apply<double>(op, a.number, b.number, c.number, imm));
  }
  switch (op) {
    case Op::kAdd:
      if (is_constant(a, 0.0)) return b;
      if (is_constant(b, 0.0)) return a;
      if (a.constant) return emit(Op::kAddC, b, {}, {}, a.number);
      if (b.constant) return emit(Op::kAddC, a, {}, {}, b.number);
      break;
    case Op::kSub:
      if (is_constant(b, 0.0)) return a;
      if (is_constant(a, 0.0)) return apply(Op::kNeg, b);
      if (b.constant) return emit(Op::kSubC, a, {}, {}, b.number);
      if (a.constant) return emit(Op::kCSub, b, {}, {}, a.number);
      break;
    case Op::kMul:
      if (is_constant(a, 1.0)) return b;
      if (is_constant(b, 1.0)) return a;
      if (is_constant(a, -1.0)) return apply(Op::kNeg, b);
      if (is_constant(b, -1.0)) return apply(Op::kNeg, a);
      if (a.constant) return emit(Op::kMulC, b, {}, {}, a.number);
      if (b.constant) return emit(Op::kMulC, a, {}, {}, b.number);
      if (a.id == b.id) return emit(Op::kSquare, a, {}, {}, 0.0);
      break;
    case Op::kDiv:
      if (is_constant(b, 1.0)) return a;
      if (b.constant) return emit(Op::kDivC, a, {}, {}, b.number);
      if (a.constant) return emit(Op::kCDiv, b, {}, {}, a.number);
      break;
    case Op::kNeg:
      // -(-x) is x exactly.
      if (a.id >= Value::kFirstInstruction &&
          nodes_[static_cast<std::size_t>(a.id - Value::kFirstInstruction)].op == Op::kNeg) {
        return nodes_[static_cast<std::size_t>(a.id - Value::kFirstInstruction)].a;
      }
      break;
    case Op::kPow:
      if (b.constant) {
        const double y = b.number;
        if (y == 1.0) return a;
        if (y == 0.0) return constant(1.0);  // pow(x, 0) is 1 for every x, also NaN
        if (y == 2.0) return emit(Op::kSquare, a, {}, {}, 0.0);
        if (std::abs(y) <= 16.0 && y == std::trunc(y)) return emit(Op::kPowInt, a, {}, {}, y);
      }
      break;
    case Op::kSelect:
      if (a.constant) return a.number > 0.0 ? b : c;
      break;
    default:
      break;
  }
  if (n < 2) b = {};
  if (n < 3) c = {};
  return emit(op, a, b, c, imm);
}

Value TapeBuilder::emit(Op op, Value a, Value b, Value c, double imm) {
  if ((op == Op::kAdd || op == Op::kMul) && !a.constant && !b.constant && b.id < a.id) {
    std::swap(a, b);
  }
  const Key key{static_cast<int>(op),
                a.constant ? -1 : a.id,
                b.constant ? -1 : b.id,
                c.constant ? -1 : c.id,
                bits(a.number),
                bits(b.number),
                bits(c.number),
                bits(imm)};
  if (const auto known = known_.find(key); known != known_.end()) {
    return Value{.constant = false, .id = known->second};
  }
  const int id = Value::kFirstInstruction + static_cast<int>(nodes_.size());
  NodeData node;
  node.op = op;
  node.a = a;
  node.b = b;
  node.c = c;
  node.imm = imm;
  nodes_.push_back(node);
  known_.emplace(key, id);
  return Value{.constant = false, .id = id};
}

void TapeBuilder::fuse(std::vector<char>& live) {
  const auto count = nodes_.size();
  const auto first = static_cast<std::size_t>(Value::kFirstInstruction);
  auto node_of = [&](const Value& v) -> std::ptrdiff_t {
    if (v.constant || static_cast<std::size_t>(v.id) < first) return -1;
    return static_cast<std::ptrdiff_t>(static_cast<std::size_t>(v.id) - first);
  };
  std::vector<int> uses(count, 0);
  for (const Value& v : outputs_) {
    if (const auto j = node_of(v); j >= 0) ++uses[static_cast<std::size_t>(j)];
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (live[i] == 0) continue;
    const NodeData& node = nodes_[i];
    const int n = num_operands(node.op);
    for (const Value* v : {&node.a, &node.b, &node.c}) {
      if (v == &node.b && n < 2) break;
      if (v == &node.c && n < 3) break;
      if (const auto j = node_of(*v); j >= 0) ++uses[static_cast<std::size_t>(j)];
    }
  }
  // Operand v when it is computed by a live node of one of `ops` used only here: that node's
  // index, else -1.
  auto single_use = [&](const Value& v, std::initializer_list<Op> ops) -> std::ptrdiff_t {
    const auto j = node_of(v);
    if (j < 0) return -1;
    const auto k = static_cast<std::size_t>(j);
    if (uses[k] != 1 || live[k] == 0) return -1;
    return std::find(ops.begin(), ops.end(), nodes_[k].op) != ops.end() ? j : -1;
  };
  // The factors of a product used only here: x*y (kMul; kSquare is x*x, the same
  // multiplication) or x*k (kMulC, by_constant).
  struct Product {
    Value x, y;
    bool by_constant = false;
    double k = 0.0;
    std::size_t node = 0;
  };
  auto product = [&](const Value& v) -> std::optional<Product> {
    const auto j = single_use(v, {Op::kMul, Op::kSquare, Op::kMulC});
    if (j < 0) return std::nullopt;
    const auto k = static_cast<std::size_t>(j);
    const NodeData& p = nodes_[k];
    Product result{.x = p.a, .y = p.op == Op::kSquare ? p.a : p.b, .node = k};
    if (p.op == Op::kMulC) {
      result.y = {};
      result.by_constant = true;
      result.k = p.imm;
    }
    return result;
  };
  // Replaces `node` by op(operands...; imm, imm2); the absorbed node is dead.
  auto rewrite = [&](NodeData& node,
                     Op op,
                     std::initializer_list<Value> operands,
                     double imm,
                     double imm2,
                     std::size_t absorbed) {
    Value slots[6] = {};
    std::copy(operands.begin(), operands.end(), slots);
    node = NodeData{.op = op,
                    .a = slots[0],
                    .b = slots[1],
                    .c = slots[2],
                    .d = slots[3],
                    .e = slots[4],
                    .f = slots[5],
                    .imm = imm,
                    .imm2 = imm2};
    live[absorbed] = 0;
  };
  // First level, consumers in order: a product into the addition, subtraction or product
  // that uses it; a product by a constant into a following constant addition. IEEE addition
  // and multiplication are commutative bit for bit (also on dual numbers, whose derivative
  // parts are sums of products), so c + a*b is fused as a*b + c; x - k is x + (-k) exactly.
  for (std::size_t i = 0; i < count; ++i) {
    if (live[i] == 0) continue;
    NodeData& node = nodes_[i];
    if (node.op == Op::kAddC || node.op == Op::kSubC) {
      const auto p = product(node.a);
      if (!p || !p->by_constant) continue;
      const double k2 = node.op == Op::kAddC ? node.imm : -node.imm;
      rewrite(node, Op::kMulCAddC, {p->x}, p->k, k2, p->node);
      continue;
    }
    if (node.op != Op::kAdd && node.op != Op::kSub && node.op != Op::kMul) continue;
    // The product operand: a (any operation), else b (c - a*b for a subtraction).
    const bool first_operand = product(node.a).has_value();
    const auto p = product(first_operand ? node.a : node.b);
    if (!p) continue;
    const Value other = first_operand ? node.b : node.a;
    const bool k = p->by_constant;
    switch (node.op) {
      case Op::kAdd:
        if (k) {
          rewrite(node, Op::kMulCAdd, {p->x, other}, p->k, 0.0, p->node);
        } else {
          rewrite(node, Op::kMulAdd, {p->x, p->y, other}, 0.0, 0.0, p->node);
        }
        break;
      case Op::kSub:
        if (first_operand) {
          if (k) {
            rewrite(node, Op::kMulCSub, {p->x, other}, p->k, 0.0, p->node);
          } else {
            rewrite(node, Op::kMulSub, {p->x, p->y, other}, 0.0, 0.0, p->node);
          }
        } else {
          if (k) {
            rewrite(node, Op::kSubMulC, {p->x, other}, p->k, 0.0, p->node);
          } else {
            rewrite(node, Op::kSubMul, {p->x, p->y, other}, 0.0, 0.0, p->node);
          }
        }
        break;
      default:
        if (k) {
          rewrite(node, Op::kMulCMul, {p->x, other}, p->k, 0.0, p->node);
        } else {
          rewrite(node, Op::kMulMul, {p->x, p->y, other}, 0.0, 0.0, p->node);
        }
        break;
    }
  }
  // Second level: P ± Q of two products, where the first level fused P and Q is the
  // remaining operand, a product used only there (uses are unchanged by the first level: a
  // fused product's operands are now used by its consumer instead). c - a*b and b - a*k
  // have no second level: had their c or b been such a product, the first level would have
  // fused it (the first operand is tried first).
  for (std::size_t i = 0; i < count; ++i) {
    if (live[i] == 0) continue;
    NodeData& node = nodes_[i];
    Product p;  // the product the first level fused
    Value rest;
    switch (node.op) {
      case Op::kMulAdd:
      case Op::kMulSub:
        p = Product{.x = node.a, .y = node.b, .by_constant = false, .k = 0.0, .node = 0};
        rest = node.c;
        break;
      case Op::kMulCAdd:
      case Op::kMulCSub:
        p = Product{.x = node.a, .y = {}, .by_constant = true, .k = node.imm, .node = 0};
        rest = node.b;
        break;
      default:
        continue;
    }
    auto q = product(rest);
    if (!q) continue;
    const bool subtract = node.op == Op::kMulSub || node.op == Op::kMulCSub;
    const std::size_t absorbed = q->node;
    // a*b + c*k is computed as c*k + a*b (addition commutes bit for bit).
    if (!subtract && !p.by_constant && q->by_constant) std::swap(p, *q);
    // [subtract][p by a constant][q by a constant]; a*b + c*k never occurs (swapped).
    static constexpr Op kFused[2][2][2] = {
        {{Op::kMulMulAdd, Op::kMulCMulAdd}, {Op::kMulCMulAdd, Op::kMulCMulCAdd}},
        {{Op::kMulMulSub, Op::kMulMulCSub}, {Op::kMulCMulSub, Op::kMulCMulCSub}}};
    Value operands[4] = {};  // the registers of p, then of q
    double constants[2] = {0.0, 0.0};
    int used_operands = 0, used_constants = 0;
    for (const Product* factor : {&p, &*q}) {
      operands[used_operands++] = factor->x;
      if (factor->by_constant) {
        constants[used_constants++] = factor->k;
      } else {
        operands[used_operands++] = factor->y;
      }
    }
    const Op op = kFused[subtract ? 1 : 0][p.by_constant ? 1 : 0][q->by_constant ? 1 : 0];
    rewrite(node,
            op,
            {operands[0], operands[1], operands[2], operands[3]},
            constants[0],
            constants[1],
            absorbed);
  }
  // Third level: a*b + S with S = c*d + e*f (second level) used only there: the sum of
  // three products (c*d + e*f) + a*b.
  for (std::size_t i = 0; i < count; ++i) {
    if (live[i] == 0 || nodes_[i].op != Op::kMulAdd) continue;
    NodeData& node = nodes_[i];
    const auto j = single_use(node.c, {Op::kMulMulAdd});
    if (j < 0) continue;
    const NodeData s = nodes_[static_cast<std::size_t>(j)];
    rewrite(node,
            Op::kDot3,
            {s.a, s.b, s.c, s.d, node.a, node.b},
            0.0,
            0.0,
            static_cast<std::size_t>(j));
  }
}

namespace {

// Cycles until an instruction's result can be used by the next instruction of the tape, on a
// current x86 core: the store and the forwarded load of the register (about 7), then the
// dependent operations of the kernel (about 4 each; more for division, square roots and
// library functions).
int latency(Op op) {
  switch (op) {
    case Op::kDiv:
    case Op::kDivC:
    case Op::kCDiv:
    case Op::kSqrt:
      return 20;
    case Op::kAdd:
    case Op::kSub:
    case Op::kMul:
    case Op::kNeg:
    case Op::kSquare:
    case Op::kAddC:
    case Op::kSubC:
    case Op::kCSub:
    case Op::kMulC:
    case Op::kAbs:
    case Op::kMin:
    case Op::kMax:
    case Op::kSelect:
    case Op::kSign:
      return 11;
    case Op::kDot3:
      return 19;
    default:
      if (op >= Op::kMulAdd) return 15;
      return 60;  // a library function: sin, exp, pow, ...
  }
}

// Cycles an instruction occupies the core (its share of the machine's throughput): about a
// dozen machine instructions for an arithmetic one, a hundred for a library function.
int issue_cost(Op op) { return latency(op) >= 60 ? 25 : 3; }

}  // namespace

std::vector<std::size_t> TapeBuilder::schedule(const std::vector<char>& live,
                                               const std::vector<std::ptrdiff_t>& partner) const {
  const auto count = nodes_.size();
  const auto first = static_cast<std::size_t>(Value::kFirstInstruction);
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  // The emitted instructions ("units"): live nodes except the second of a sine-cosine pair,
  // which is computed by the first.
  std::vector<std::size_t> unit_of(count, kNone);
  std::vector<std::size_t> units;
  for (std::size_t i = 0; i < count; ++i) {
    if (live[i] == 0) continue;
    const auto other = partner[i];
    if (other >= 0 && static_cast<std::size_t>(other) < i) {
      unit_of[i] = static_cast<std::size_t>(other);
      continue;
    }
    unit_of[i] = i;
    units.push_back(i);
  }
  if (!options_.schedule) return units;
  // Operands of the units: earlier units (the nodes are in a topological order).
  std::vector<std::vector<std::size_t>> operands(count), users(count);
  for (const std::size_t u : units) {
    const NodeData& node = nodes_[u];
    const int n = num_operands(node.op);
    const Value* slots[6] = {&node.a, &node.b, &node.c, &node.d, &node.e, &node.f};
    for (int k = 0; k < n; ++k) {
      const Value& v = *slots[k];
      if (v.constant || static_cast<std::size_t>(v.id) < first) continue;
      const std::size_t p = unit_of[static_cast<std::size_t>(v.id) - first];
      if (std::find(operands[u].begin(), operands[u].end(), p) == operands[u].end()) {
        operands[u].push_back(p);
        users[p].push_back(u);
      }
    }
  }
  // Height: the longest chain of latencies from a unit to the end of the program.
  std::vector<int> height(count, 0);
  for (auto it = units.rbegin(); it != units.rend(); ++it) {
    int below = 0;
    for (const std::size_t user : users[*it]) below = std::max(below, height[user]);
    height[*it] = below + latency(nodes_[*it].op);
  }
  // List scheduling on a simple model of the core: at each step the available unit
  // (operands done by now) of the longest chain (ties: program order), else time advances
  // to the next unit's operands. Dependent instructions are spread apart, so that the
  // out-of-order core finds independent work while a result travels through memory; any
  // order computes the same values. O(n log n) with two heaps.
  std::vector<int> waiting(count, 0), ready_at(count, 0);
  auto longer = [&](std::size_t x, std::size_t y) {  // priority_queue: "less" puts y first
    return std::tie(height[x], y) < std::tie(height[y], x);
  };
  auto later = [&](std::size_t x, std::size_t y) { return ready_at[x] > ready_at[y]; };
  std::priority_queue<std::size_t, std::vector<std::size_t>, decltype(longer)> available(longer);
  std::priority_queue<std::size_t, std::vector<std::size_t>, decltype(later)> pending(later);
  for (const std::size_t u : units) {
    waiting[u] = static_cast<int>(operands[u].size());
    if (waiting[u] == 0) available.push(u);
  }
  std::vector<std::size_t> order;
  order.reserve(units.size());
  int now = 0;
  while (!available.empty() || !pending.empty()) {
    if (available.empty()) now = std::max(now, ready_at[pending.top()]);
    while (!pending.empty() && ready_at[pending.top()] <= now) {
      available.push(pending.top());
      pending.pop();
    }
    const std::size_t u = available.top();
    available.pop();
    order.push_back(u);
    const int done = now + latency(nodes_[u].op);
    now += issue_cost(nodes_[u].op);
    for (const std::size_t user : users[u]) {
      ready_at[user] = std::max(ready_at[user], done);
      if (--waiting[user] == 0) pending.push(user);
    }
  }
  return order;
}

Tape TapeBuilder::finish() {
  const auto count = nodes_.size();
  const auto first = static_cast<std::size_t>(Value::kFirstInstruction);
  std::vector<char> live(count, 0);
  std::vector<char> live_input(static_cast<std::size_t>(num_inputs_), 0);
  auto mark = [&](const Value& v) {
    if (v.constant) return;
    const auto id = static_cast<std::size_t>(v.id);
    if (id >= first) {
      live[id - first] = 1;
    } else {
      live_input[id] = 1;
    }
  };
  for (const Value& v : outputs_) mark(v);
  for (auto i = count; i-- > 0;) {
    if (live[i] == 0) continue;
    const NodeData& node = nodes_[i];
    const int n = num_operands(node.op);
    mark(node.a);
    if (n >= 2) mark(node.b);
    if (n >= 3) mark(node.c);
    if (n >= 4) mark(node.d);
  }
  if (options_.fuse) fuse(live);
  std::vector<int> used_inputs;
  for (int i = 0; i < num_inputs_; ++i) {
    if (live_input[static_cast<std::size_t>(i)] != 0) used_inputs.push_back(i);
  }
  // Constant registers: constants that are operands of register-only operations, or outputs.
  std::vector<std::pair<int, double>> constants;
  std::map<std::uint64_t, int> constant_register;
  int next_register = num_inputs_;
  auto constant_reg = [&](double number) {
    const auto [it, inserted] = constant_register.emplace(bits(number), next_register);
    if (inserted) {
      constants.emplace_back(next_register, number);
      ++next_register;
    }
    return it->second;
  };
  for (std::size_t i = 0; i < count; ++i) {
    if (live[i] == 0) continue;
    const NodeData& node = nodes_[i];
    const int n = num_operands(node.op);
    if (node.a.constant) constant_reg(node.a.number);
    if (n >= 2 && node.b.constant) constant_reg(node.b.number);
    if (n >= 3 && node.c.constant) constant_reg(node.c.number);
    if (n >= 4 && node.d.constant) constant_reg(node.d.number);
    if (n >= 5 && node.e.constant) constant_reg(node.e.number);
    if (n >= 6 && node.f.constant) constant_reg(node.f.number);
  }
  for (const Value& v : outputs_) {
    if (v.constant) constant_reg(v.number);
  }
  // sin(x) and cos(x) of the same x become one kSinCos at the first of the two (x is
  // defined before both); `partner` maps each to the other, -1 for the rest.
  std::vector<std::ptrdiff_t> partner(count, -1);
  if (options_.fuse) {
    std::map<int, std::size_t> sine, cosine;  // operand id -> live node
    for (std::size_t i = 0; i < count; ++i) {
      const NodeData& node = nodes_[i];
      if (live[i] == 0 || node.a.constant) continue;
      if (node.op == Op::kSin) sine.emplace(node.a.id, i);
      if (node.op == Op::kCos) cosine.emplace(node.a.id, i);
    }
    for (const auto& [operand_id, s] : sine) {
      if (const auto it = cosine.find(operand_id); it != cosine.end()) {
        partner[s] = static_cast<std::ptrdiff_t>(it->second);
        partner[it->second] = static_cast<std::ptrdiff_t>(s);
      }
    }
  }
  std::vector<int> reg(count, 0);
  auto operand = [&](const Value& v) {
    if (v.constant) return constant_reg(v.number);
    const auto id = static_cast<std::size_t>(v.id);
    return id >= first ? reg[id - first] : v.id;
  };
  std::vector<Instruction> code;
  for (const std::size_t i : schedule(live, partner)) {
    const NodeData& node = nodes_[i];
    const auto other = partner[i];
    const int n = num_operands(node.op);
    Instruction ins;
    ins.op = node.op;
    ins.a = operand(node.a);
    ins.imm = node.imm;
    ins.imm2 = node.imm2;
    // Unused operand slots repeat a, a register that is always set.
    ins.b = n >= 2 ? operand(node.b) : ins.a;
    ins.c = n >= 3 ? operand(node.c) : ins.a;
    ins.d = n >= 4 ? operand(node.d) : ins.a;
    ins.e = n >= 5 ? operand(node.e) : ins.a;
    ins.f = n >= 6 ? operand(node.f) : ins.a;
    ins.out = next_register;
    if (other >= 0) {
      ins.op = Op::kSinCos;
      const bool is_sine = node.op == Op::kSin;
      reg[i] = next_register + (is_sine ? 0 : 1);
      reg[static_cast<std::size_t>(other)] = next_register + (is_sine ? 1 : 0);
      next_register += 2;
    } else {
      reg[i] = next_register++;
    }
    code.push_back(ins);
  }
  std::vector<int> outputs;
  for (const Value& v : outputs_) outputs.push_back(operand(v));
  Tape tape(num_inputs_,
            std::move(used_inputs),
            std::move(constants),
            std::move(code),
            std::move(outputs),
            next_register);
  nodes_.clear();
  known_.clear();
  outputs_.clear();
  definitions_.clear();
  return tape;
}

}  // namespace tomp::model
