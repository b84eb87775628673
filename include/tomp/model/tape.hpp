// SPDX-License-Identifier: Apache-2.0
// A compiled expression program: a flat list of instructions over a register file,
// evaluated on any scalar of tomp (double, ad::Dual<N>, ad::DynamicDual<C>). Built by
// TapeBuilder (tape_builder.hpp) from expression trees, with constant folding and
// common-subexpression elimination; one tape computes several outputs (e.g. all state
// derivatives), sharing their common parts.
//
// Registers: [0, num_inputs) hold the inputs, then the constants the program needs, then
// one register per instruction (single assignment). Evaluation
//
//     double out[2];
//     tape.evaluate<double>([&](int input) { return inputs[input]; }, out);
//
// asks `load` for the inputs the program uses only, and writes the outputs.
//
// Work memory and threads: evaluate() runs in a per-thread work buffer (thread_local, one
// per scalar type) that grows to the largest tape evaluated on the thread and is then
// reused, so an evaluation allocates nothing after the first and a tape may be evaluated
// concurrently from several threads (ocp with threads > 1). A tape is immutable.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "tomp/ad/functions.hpp"
#include "tomp/ad/scalar.hpp"

namespace tomp::model {

/// The operations of a tape. "C" variants take the constant operand `imm` (x + c, c - x,
/// ...), which is cheaper on dual numbers than a constant register.
enum class Op : std::uint8_t {
  kAdd,     ///< a + b
  kSub,     ///< a - b
  kMul,     ///< a * b
  kDiv,     ///< a / b
  kNeg,     ///< -a
  kSquare,  ///< a * a (x^2)
  kPowInt,  ///< a ^ n, n = imm an integer
  kPow,     ///< a ^ b
  kAddC,    ///< a + imm
  kSubC,    ///< a - imm
  kCSub,    ///< imm - a
  kMulC,    ///< a * imm
  kDivC,    ///< a / imm
  kCDiv,    ///< imm / a
  kSin,
  kCos,
  kTan,
  kAsin,
  kAcos,
  kAtan,
  kSinh,
  kCosh,
  kTanh,
  kExp,
  kLog,
  kLog10,
  kSqrt,
  kAbs,
  kSign,
  kAtan2,   ///< atan2(a, b)
  kHypot,   ///< hypot(a, b)
  kMin,     ///< min(a, b)
  kMax,     ///< max(a, b)
  kSelect,  ///< if(a, b, c): b where a > 0, else c
};

/// The name of an operation, for listings ("add", "sin", "mulc", ...).
const char* to_string(Op op);

/// Number of register operands of an operation (1, 2 or 3).
int num_operands(Op op);

/// One instruction: registers[out] = op(registers[a], registers[b], registers[c], imm).
struct Instruction {
  Op op = Op::kAdd;
  std::int32_t out = 0;
  std::int32_t a = 0;
  std::int32_t b = 0;
  std::int32_t c = 0;
  double imm = 0.0;
};

/// Applies one operation to scalars of type T. The single definition used by evaluation
/// and by constant folding, so that a folded constant is exactly what the tape computes.
template <class T>
inline T apply(Op op, const T& a, const T& b, const T& c, double imm) {
  using std::abs, std::acos, std::asin, std::atan, std::atan2, std::cos, std::cosh, std::exp,
      std::hypot, std::log, std::log10, std::pow, std::sin, std::sinh, std::sqrt, std::tan,
      std::tanh;
  using tomp::max, tomp::min, tomp::select, tomp::sign;
  switch (op) {
    case Op::kAdd:
      return a + b;
    case Op::kSub:
      return a - b;
    case Op::kMul:
      return a * b;
    case Op::kDiv:
      return a / b;
    case Op::kNeg:
      return -a;
    case Op::kSquare:
      return a * a;
    case Op::kPowInt:
      if constexpr (std::is_same_v<T, double>) {
        return std::pow(a, imm);
      } else {
        return pow(a, static_cast<int>(imm));
      }
    case Op::kPow:
      return pow(a, b);
    case Op::kAddC:
      return a + imm;
    case Op::kSubC:
      return a - imm;
    case Op::kCSub:
      return imm - a;
    case Op::kMulC:
      return a * imm;
    case Op::kDivC:
      return a / imm;
    case Op::kCDiv:
      return imm / a;
    case Op::kSin:
      return sin(a);
    case Op::kCos:
      return cos(a);
    case Op::kTan:
      return tan(a);
    case Op::kAsin:
      return asin(a);
    case Op::kAcos:
      return acos(a);
    case Op::kAtan:
      return atan(a);
    case Op::kSinh:
      return sinh(a);
    case Op::kCosh:
      return cosh(a);
    case Op::kTanh:
      return tanh(a);
    case Op::kExp:
      return exp(a);
    case Op::kLog:
      return log(a);
    case Op::kLog10:
      return log10(a);
    case Op::kSqrt:
      return sqrt(a);
    case Op::kAbs:
      return abs(a);
    case Op::kSign:
      return T(sign(a));
    case Op::kAtan2:
      return atan2(a, b);
    case Op::kHypot:
      return hypot(a, b);
    case Op::kMin:
      return min(a, b);
    case Op::kMax:
      return max(a, b);
    case Op::kSelect:
      return select(a, b, c);
  }
  return T(std::nan(""));
}

namespace detail {

/// The calling thread's work registers for scalar type T (see the header comment).
template <class T>
std::vector<T>& work_registers(std::size_t size) {
  thread_local std::vector<T> registers;
  if (registers.size() < size) registers.resize(size);
  return registers;
}

}  // namespace detail

/// A compiled program; see the header comment. Build one with TapeBuilder.
class Tape {
 public:
  Tape() = default;
  Tape(int num_inputs,
       std::vector<int> used_inputs,
       std::vector<std::pair<int, double>> constants,
       std::vector<Instruction> code,
       std::vector<int> outputs,
       int num_registers)
      : num_inputs_(num_inputs),
        used_inputs_(std::move(used_inputs)),
        constants_(std::move(constants)),
        code_(std::move(code)),
        outputs_(std::move(outputs)),
        num_registers_(num_registers) {}

  /// Evaluates the program: `load(i)` returns input i (convertible to T) and is called once
  /// for every input the program uses; writes num_outputs() values to out.
  template <class T, class Load>
  void evaluate(Load&& load, T* out) const {
    std::vector<T>& work = detail::work_registers<T>(static_cast<std::size_t>(num_registers_));
    T* r = work.data();
    for (const int input : used_inputs_) r[input] = load(input);
    for (const auto& [reg, value] : constants_) r[reg] = T(value);
    for (const Instruction& ins : code_) {
      r[ins.out] = apply<T>(ins.op, r[ins.a], r[ins.b], r[ins.c], ins.imm);
    }
    for (std::size_t i = 0; i < outputs_.size(); ++i) out[i] = r[outputs_[i]];
  }

  /// Number of inputs (the input registers).
  int num_inputs() const { return num_inputs_; }
  /// Number of outputs.
  int num_outputs() const { return static_cast<int>(outputs_.size()); }
  /// Number of instructions.
  int num_instructions() const { return static_cast<int>(code_.size()); }
  /// Number of constant registers.
  int num_constants() const { return static_cast<int>(constants_.size()); }
  /// Number of registers (inputs, constants, instruction results).
  int num_registers() const { return num_registers_; }
  /// The inputs the program reads, ascending.
  const std::vector<int>& used_inputs() const { return used_inputs_; }
  /// The instructions, in execution order.
  const std::vector<Instruction>& code() const { return code_; }
  /// The registers holding the outputs.
  const std::vector<int>& outputs() const { return outputs_; }
  /// True when output i is a constant; its value in *value.
  bool output_is_constant(int i, double* value = nullptr) const;
  /// A readable listing of the program, one instruction per line ("r5 = mul r1 r4").
  std::string listing() const;

 private:
  int num_inputs_ = 0;
  std::vector<int> used_inputs_;
  std::vector<std::pair<int, double>> constants_;
  std::vector<Instruction> code_;
  std::vector<int> outputs_;
  int num_registers_ = 0;
};

}  // namespace tomp::model
