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
      return 2;
    case Op::kSelect:
    case Op::kMulAdd:
    case Op::kMulSub:
    case Op::kSubMul:
    case Op::kMulMul:
      return 3;
    case Op::kMulMulAdd:
    case Op::kMulMulSub:
      return 4;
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
      return true;
    default:
      return false;
  }
}

int num_elementary(Op op) {
  if (op == Op::kMulMulAdd || op == Op::kMulMulSub) return 3;
  return op == Op::kSinCos || op >= Op::kMulAdd ? 2 : 1;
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
    if (has_immediate(ins.op)) text += fmt::format(" {}", ins.imm);
    text += "\n";
  }
  for (std::size_t i = 0; i < outputs_.size(); ++i) {
    text += fmt::format("out{} = r{}\n", i, outputs_[i]);
  }
  return text;
}

TapeBuilder::TapeBuilder(int num_inputs) : num_inputs_(num_inputs) {}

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
  if (op == Op::kSinCos || num_operands(op) > 3) {
    // Two results, or four operands: formed by finish(), never applied.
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
  nodes_.push_back(NodeData{.op = op, .a = a, .b = b, .c = c, .d = {}, .imm = imm});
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
  // The producer of operand v when it is a product (kMul or kMulC) used only here.
  auto product = [&](const Value& v) -> NodeData* {
    const auto j = node_of(v);
    if (j < 0) return nullptr;
    const auto k = static_cast<std::size_t>(j);
    NodeData& p = nodes_[k];
    if (uses[k] != 1 || (p.op != Op::kMul && p.op != Op::kMulC)) return nullptr;
    return &p;
  };
  // Consumers in order; a producer fused into its consumer is dead. IEEE addition and
  // multiplication are commutative bit for bit (also on dual numbers, whose derivative
  // parts are sums of products), so c + a*b is fused as a*b + c.
  for (std::size_t i = 0; i < count; ++i) {
    if (live[i] == 0) continue;
    NodeData& node = nodes_[i];
    if (node.op != Op::kAdd && node.op != Op::kSub && node.op != Op::kMul) continue;
    // The product operand: a (any operation), else b (c - a*b for a subtraction).
    const bool first_operand = product(node.a) != nullptr;
    const Value& operand = first_operand ? node.a : node.b;
    NodeData* p = product(operand);
    if (p == nullptr) continue;
    const Value other = first_operand ? node.b : node.a;
    const auto j = static_cast<std::size_t>(node_of(operand));
    const bool by_constant = p->op == Op::kMulC;
    Op fused = Op::kAdd;
    switch (node.op) {
      case Op::kAdd:
        fused = by_constant ? Op::kMulCAdd : Op::kMulAdd;
        break;
      case Op::kSub:
        fused = first_operand ? (by_constant ? Op::kMulCSub : Op::kMulSub)
                              : (by_constant ? Op::kSubMulC : Op::kSubMul);
        break;
      default:
        fused = by_constant ? Op::kMulCMul : Op::kMulMul;
        break;
    }
    // Operands: the product's, then the other one (kMulC's constant becomes imm).
    const NodeData product_node = *p;
    node.op = fused;
    node.a = product_node.a;
    if (by_constant) {
      node.b = other;
      node.c = {};
      node.imm = product_node.imm;
    } else {
      node.b = product_node.b;
      node.c = other;
    }
    live[j] = 0;
  }
  // Second level: a*b ± P with P = c*d a product used only there (uses are unchanged by
  // the first level: a fused product's operands are now used by its consumer instead).
  for (std::size_t i = 0; i < count; ++i) {
    if (live[i] == 0) continue;
    NodeData& node = nodes_[i];
    if (node.op != Op::kMulAdd && node.op != Op::kMulSub) continue;
    const NodeData* p = product(node.c);
    if (p == nullptr || p->op != Op::kMul) continue;
    const auto j = static_cast<std::size_t>(node_of(node.c));
    node.op = node.op == Op::kMulAdd ? Op::kMulMulAdd : Op::kMulMulSub;
    node.c = p->a;
    node.d = p->b;
    live[j] = 0;
  }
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
  fuse(live);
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
  }
  for (const Value& v : outputs_) {
    if (v.constant) constant_reg(v.number);
  }
  // sin(x) and cos(x) of the same x become one kSinCos at the first of the two (x is
  // defined before both); `partner` maps each to the other, -1 for the rest.
  std::vector<std::ptrdiff_t> partner(count, -1);
  {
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
  for (std::size_t i = 0; i < count; ++i) {
    if (live[i] == 0) continue;
    const NodeData& node = nodes_[i];
    const auto other = partner[i];
    if (other >= 0 && static_cast<std::size_t>(other) < i) continue;  // fused into `other`
    const int n = num_operands(node.op);
    Instruction ins{
        .op = node.op, .out = 0, .a = operand(node.a), .b = 0, .c = 0, .d = 0, .imm = node.imm};
    // Unused operand slots repeat a, a register that is always set.
    ins.b = n >= 2 ? operand(node.b) : ins.a;
    ins.c = n >= 3 ? operand(node.c) : ins.a;
    ins.d = n >= 4 ? operand(node.d) : ins.a;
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
