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
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <span>
#include <string>
#include <type_traits>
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
  kSinCos,  ///< out = sin(a), out + 1 = cos(a): two registers (one sincos call)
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
  // Fused instructions, formed by TapeBuilder::finish() from an operation whose only use
  // is the next one. Each computes exactly the composition it replaces (same operations,
  // same order, same rounding), so fusing never changes a result; it saves an instruction
  // dispatch and the store and reload of the intermediate.
  kMulAdd,     ///< (a * b) + c
  kMulSub,     ///< (a * b) - c
  kSubMul,     ///< c - (a * b)
  kMulMul,     ///< (a * b) * c
  kMulCMul,    ///< (a * imm) * b
  kMulCAdd,    ///< (a * imm) + b
  kMulCSub,    ///< (a * imm) - b
  kSubMulC,    ///< b - (a * imm)
  kMulMulAdd,  ///< (a * b) + (c * d)
  kMulMulSub,  ///< (a * b) - (c * d)
  // The second level with a product by a constant (the Manutec r3's mass matrix and
  // Coriolis terms are full of them: a*k + b*c), then sums of three products (the rows of
  // the adjugate times a vector, a determinant) and the affine map of a constant-coefficient
  // polynomial. Same exactness as above; imm2 is a second constant operand.
  kMulCMulAdd,   ///< (a * imm) + (b * c)
  kMulCMulSub,   ///< (a * imm) - (b * c)
  kMulMulCSub,   ///< (a * b) - (c * imm)
  kMulCMulCAdd,  ///< (a * imm) + (b * imm2)
  kMulCMulCSub,  ///< (a * imm) - (b * imm2)
  kMulCAddC,     ///< (a * imm) + imm2
  kDot3,         ///< ((a * b) + (c * d)) + (e * f)
};

/// The name of an operation, for listings ("add", "sin", "mulc", ...).
const char* to_string(Op op);

/// Number of register operands of an operation (1 to 6).
int num_operands(Op op);

/// True when an operation uses its constant operand `imm`.
bool has_immediate(Op op);

/// True when an operation also uses its second constant operand `imm2`.
bool has_second_immediate(Op op);

/// Number of elementary operations an instruction computes: 2 for kSinCos, 2 to 5 for the
/// fused instructions (the operations they compose), 1 for the others.
int num_elementary(Op op);

/// One instruction: registers[out] = op(registers[a], ..., registers[f], imm, imm2)
/// (kSinCos also writes registers[out + 1]). Operand slots an operation does not use
/// repeat a.
struct Instruction {
  Op op = Op::kAdd;
  std::int32_t out = 0;
  std::int32_t a = 0;
  std::int32_t b = 0;
  std::int32_t c = 0;
  std::int32_t d = 0;  ///< the fourth operand of kMulMulAdd, kMulMulSub and kDot3
  std::int32_t e = 0;  ///< the fifth operand of kDot3
  std::int32_t f = 0;  ///< the sixth operand of kDot3
  double imm = 0.0;
  double imm2 = 0.0;  ///< the second constant of kMulCMulCAdd, kMulCMulCSub, kMulCAddC
};

namespace detail {

/// out = f(*a): the result written in place. `out` never overlaps an operand (the tape is
/// single assignment), which __restrict tells the compiler, so that a dual number is
/// computed straight into its register instead of into a temporary that is then copied
/// (a third of the time per instruction on Dual<16>).
template <class T, class F>
[[gnu::always_inline]] inline void unary(T* __restrict out, const T* __restrict a, F f) {
  *out = f(*a);
}
/// out = f(*a, *b), in place as unary().
template <class T, class F>
[[gnu::always_inline]] inline void binary(T* __restrict out,
                                          const T* __restrict a,
                                          const T* __restrict b,
                                          F f) {
  *out = f(*a, *b);
}
/// out = f(*a, *b, *c), in place as unary().
template <class T, class F>
[[gnu::always_inline]] inline void ternary(
    T* __restrict out, const T* __restrict a, const T* __restrict b, const T* __restrict c, F f) {
  *out = f(*a, *b, *c);
}

/// out = f(*a, *b, ...) of four or more operands, in place as unary().
template <class T, class F, class... Operands>
[[gnu::always_inline]] inline void nary(T* __restrict out,
                                        F f,
                                        const Operands* __restrict... operands) {
  *out = f(*operands...);
}

/// out[0] = sin(*a), out[1] = cos(*a), in place as unary() (in one function, so that the
/// compiler sees the two calls of one argument).
template <class T>
[[gnu::always_inline]] inline void sine_cosine(T* __restrict out, const T* __restrict a) {
  using std::cos, std::sin;
  out[0] = sin(*a);
  out[1] = cos(*a);
}

/// Executes instruction `ins` (operation kOp) on the registers r of scalar type T. The
/// single definition of every operation, used by evaluation and by constant folding, so
/// that a folded constant is exactly what the tape computes. Each operation reads only
/// the operands it uses.
template <Op kOp, class T>
[[gnu::always_inline]] inline void execute(const Instruction& ins, T* r) {
  using std::abs, std::acos, std::asin, std::atan, std::atan2, std::cos, std::cosh, std::exp,
      std::hypot, std::log, std::log10, std::pow, std::sin, std::sinh, std::sqrt, std::tan,
      std::tanh;
  using tomp::max, tomp::min, tomp::select, tomp::sign;
  T* out = r + ins.out;
  [[maybe_unused]] const T* a = r + ins.a;
  [[maybe_unused]] const double imm = ins.imm;
  [[maybe_unused]] const double imm2 = ins.imm2;
  if constexpr (kOp == Op::kAdd) {
    binary(out, a, r + ins.b, [](const T& x, const T& y) { return x + y; });
  } else if constexpr (kOp == Op::kSub) {
    binary(out, a, r + ins.b, [](const T& x, const T& y) { return x - y; });
  } else if constexpr (kOp == Op::kMul) {
    binary(out, a, r + ins.b, [](const T& x, const T& y) { return x * y; });
  } else if constexpr (kOp == Op::kDiv) {
    binary(out, a, r + ins.b, [](const T& x, const T& y) { return x / y; });
  } else if constexpr (kOp == Op::kNeg) {
    unary(out, a, [](const T& x) { return -x; });
  } else if constexpr (kOp == Op::kSquare) {
    unary(out, a, [](const T& x) { return x * x; });
  } else if constexpr (kOp == Op::kPowInt) {
    unary(out, a, [imm](const T& x) {
      if constexpr (std::is_same_v<T, double>) {
        return std::pow(x, imm);
      } else {
        return pow(x, static_cast<int>(imm));
      }
    });
  } else if constexpr (kOp == Op::kPow) {
    binary(out, a, r + ins.b, [](const T& x, const T& y) { return pow(x, y); });
  } else if constexpr (kOp == Op::kAddC) {
    unary(out, a, [imm](const T& x) { return x + imm; });
  } else if constexpr (kOp == Op::kSubC) {
    unary(out, a, [imm](const T& x) { return x - imm; });
  } else if constexpr (kOp == Op::kCSub) {
    unary(out, a, [imm](const T& x) { return imm - x; });
  } else if constexpr (kOp == Op::kMulC) {
    unary(out, a, [imm](const T& x) { return x * imm; });
  } else if constexpr (kOp == Op::kDivC) {
    unary(out, a, [imm](const T& x) { return x / imm; });
  } else if constexpr (kOp == Op::kCDiv) {
    unary(out, a, [imm](const T& x) { return imm / x; });
  } else if constexpr (kOp == Op::kSin) {
    unary(out, a, [](const T& x) { return sin(x); });
  } else if constexpr (kOp == Op::kCos) {
    unary(out, a, [](const T& x) { return cos(x); });
  } else if constexpr (kOp == Op::kSinCos) {
    // Written as the two functions of one operand: the compiler computes them with one
    // sincos call, as it does for sin(x) and cos(x) in C++ code (glibc's sincos gives
    // sin's and cos's values bit for bit).
    sine_cosine(out, a);
  } else if constexpr (kOp == Op::kTan) {
    unary(out, a, [](const T& x) { return tan(x); });
  } else if constexpr (kOp == Op::kAsin) {
    unary(out, a, [](const T& x) { return asin(x); });
  } else if constexpr (kOp == Op::kAcos) {
    unary(out, a, [](const T& x) { return acos(x); });
  } else if constexpr (kOp == Op::kAtan) {
    unary(out, a, [](const T& x) { return atan(x); });
  } else if constexpr (kOp == Op::kSinh) {
    unary(out, a, [](const T& x) { return sinh(x); });
  } else if constexpr (kOp == Op::kCosh) {
    unary(out, a, [](const T& x) { return cosh(x); });
  } else if constexpr (kOp == Op::kTanh) {
    unary(out, a, [](const T& x) { return tanh(x); });
  } else if constexpr (kOp == Op::kExp) {
    unary(out, a, [](const T& x) { return exp(x); });
  } else if constexpr (kOp == Op::kLog) {
    unary(out, a, [](const T& x) { return log(x); });
  } else if constexpr (kOp == Op::kLog10) {
    unary(out, a, [](const T& x) { return log10(x); });
  } else if constexpr (kOp == Op::kSqrt) {
    unary(out, a, [](const T& x) { return sqrt(x); });
  } else if constexpr (kOp == Op::kAbs) {
    unary(out, a, [](const T& x) { return abs(x); });
  } else if constexpr (kOp == Op::kSign) {
    unary(out, a, [](const T& x) { return T(sign(x)); });
  } else if constexpr (kOp == Op::kAtan2) {
    binary(out, a, r + ins.b, [](const T& x, const T& y) { return atan2(x, y); });
  } else if constexpr (kOp == Op::kHypot) {
    binary(out, a, r + ins.b, [](const T& x, const T& y) { return hypot(x, y); });
  } else if constexpr (kOp == Op::kMin) {
    binary(out, a, r + ins.b, [](const T& x, const T& y) { return min(x, y); });
  } else if constexpr (kOp == Op::kMax) {
    binary(out, a, r + ins.b, [](const T& x, const T& y) { return max(x, y); });
  } else if constexpr (kOp == Op::kSelect) {
    *out = select(*a, r[ins.b], r[ins.c]);
  } else if constexpr (kOp == Op::kMulAdd) {
    ternary(
        out, a, r + ins.b, r + ins.c, [](const T& x, const T& y, const T& z) { return x * y + z; });
  } else if constexpr (kOp == Op::kMulSub) {
    ternary(
        out, a, r + ins.b, r + ins.c, [](const T& x, const T& y, const T& z) { return x * y - z; });
  } else if constexpr (kOp == Op::kSubMul) {
    ternary(
        out, a, r + ins.b, r + ins.c, [](const T& x, const T& y, const T& z) { return z - x * y; });
  } else if constexpr (kOp == Op::kMulMul) {
    ternary(
        out, a, r + ins.b, r + ins.c, [](const T& x, const T& y, const T& z) { return x * y * z; });
  } else if constexpr (kOp == Op::kMulCMul) {
    binary(out, a, r + ins.b, [imm](const T& x, const T& y) { return x * imm * y; });
  } else if constexpr (kOp == Op::kMulCAdd) {
    binary(out, a, r + ins.b, [imm](const T& x, const T& y) { return x * imm + y; });
  } else if constexpr (kOp == Op::kMulCSub) {
    binary(out, a, r + ins.b, [imm](const T& x, const T& y) { return x * imm - y; });
  } else if constexpr (kOp == Op::kSubMulC) {
    binary(out, a, r + ins.b, [imm](const T& x, const T& y) { return y - x * imm; });
  } else if constexpr (kOp == Op::kMulMulAdd) {
    nary(
        out,
        [](const T& x, const T& y, const T& z, const T& w) { return x * y + z * w; },
        a,
        r + ins.b,
        r + ins.c,
        r + ins.d);
  } else if constexpr (kOp == Op::kMulMulSub) {
    nary(
        out,
        [](const T& x, const T& y, const T& z, const T& w) { return x * y - z * w; },
        a,
        r + ins.b,
        r + ins.c,
        r + ins.d);
  } else if constexpr (kOp == Op::kMulCMulAdd) {
    ternary(out, a, r + ins.b, r + ins.c, [imm](const T& x, const T& y, const T& z) {
      return x * imm + y * z;
    });
  } else if constexpr (kOp == Op::kMulCMulSub) {
    ternary(out, a, r + ins.b, r + ins.c, [imm](const T& x, const T& y, const T& z) {
      return x * imm - y * z;
    });
  } else if constexpr (kOp == Op::kMulMulCSub) {
    ternary(out, a, r + ins.b, r + ins.c, [imm](const T& x, const T& y, const T& z) {
      return x * y - z * imm;
    });
  } else if constexpr (kOp == Op::kMulCMulCAdd) {
    binary(out, a, r + ins.b, [imm, imm2](const T& x, const T& y) { return x * imm + y * imm2; });
  } else if constexpr (kOp == Op::kMulCMulCSub) {
    binary(out, a, r + ins.b, [imm, imm2](const T& x, const T& y) { return x * imm - y * imm2; });
  } else if constexpr (kOp == Op::kMulCAddC) {
    unary(out, a, [imm, imm2](const T& x) { return x * imm + imm2; });
  } else if constexpr (kOp == Op::kDot3) {
    nary(
        out,
        [](const T& x, const T& y, const T& z, const T& w, const T& u, const T& v) {
          return x * y + z * w + u * v;
        },
        a,
        r + ins.b,
        r + ins.c,
        r + ins.d,
        r + ins.e,
        r + ins.f);
  } else {
    static_assert(kOp == Op::kAdd, "an operation without a kernel");
  }
}

// Every operation, in the order of Op (the dispatch tables below are indexed by it).
#define TOMP_TAPE_OPERATIONS(X) \
  X(kAdd)                       \
  X(kSub)                       \
  X(kMul)                       \
  X(kDiv)                       \
  X(kNeg)                       \
  X(kSquare)                    \
  X(kPowInt)                    \
  X(kPow)                       \
  X(kAddC)                      \
  X(kSubC)                      \
  X(kCSub)                      \
  X(kMulC)                      \
  X(kDivC)                      \
  X(kCDiv)                      \
  X(kSin)                       \
  X(kCos)                       \
  X(kSinCos)                    \
  X(kTan)                       \
  X(kAsin)                      \
  X(kAcos)                      \
  X(kAtan)                      \
  X(kSinh)                      \
  X(kCosh)                      \
  X(kTanh)                      \
  X(kExp)                       \
  X(kLog)                       \
  X(kLog10)                     \
  X(kSqrt)                      \
  X(kAbs)                       \
  X(kSign)                      \
  X(kAtan2)                     \
  X(kHypot)                     \
  X(kMin)                       \
  X(kMax)                       \
  X(kSelect)                    \
  X(kMulAdd)                    \
  X(kMulSub)                    \
  X(kSubMul)                    \
  X(kMulMul)                    \
  X(kMulCMul)                   \
  X(kMulCAdd)                   \
  X(kMulCSub)                   \
  X(kSubMulC)                   \
  X(kMulMulAdd)                 \
  X(kMulMulSub)                 \
  X(kMulCMulAdd)                \
  X(kMulCMulSub)                \
  X(kMulMulCSub)                \
  X(kMulCMulCAdd)               \
  X(kMulCMulCSub)               \
  X(kMulCAddC)                  \
  X(kDot3)

/// Executes one instruction, dispatching on its operation.
template <class T>
inline void execute(const Instruction& ins, T* r) {
  switch (ins.op) {
#define TOMP_TAPE_CASE(name)   \
  case Op::name:               \
    execute<Op::name>(ins, r); \
    return;
    TOMP_TAPE_OPERATIONS(TOMP_TAPE_CASE)
#undef TOMP_TAPE_CASE
  }
  r[ins.out] = T(std::nan(""));
}

/// The operation of the instruction that ends every non-empty code of a Tape (one past
/// the last Op): the threaded loop stops there without comparing addresses.
inline constexpr auto kEndOfCode = static_cast<Op>(static_cast<int>(Op::kDot3) + 1);

/// Executes the instructions from ip up to the kEndOfCode one on the registers r. With GCC
/// and Clang by direct threading: every operation's code ends in its own jump to the next
/// one's (labels as values), instead of one shared switch with its bounds check and loop
/// counter; that halves the machine instructions spent on dispatch and gives the branch
/// predictor one jump per operation to learn the program by.
template <class T>
void run(const Instruction* ip, T* r) {
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
#define TOMP_TAPE_LABEL(name) &&label_##name,
  static const void* const kLabels[] = {TOMP_TAPE_OPERATIONS(TOMP_TAPE_LABEL) && label_end};
#undef TOMP_TAPE_LABEL
  static_assert(std::size(kLabels) == static_cast<std::size_t>(kEndOfCode) + 1,
                "TOMP_TAPE_OPERATIONS lists every operation");
  goto* kLabels[static_cast<int>(ip->op)];
#define TOMP_TAPE_HANDLER(name)             \
  label_##name : execute<Op::name>(*ip, r); \
  ++ip;                                     \
  goto* kLabels[static_cast<int>(ip->op)];
  TOMP_TAPE_OPERATIONS(TOMP_TAPE_HANDLER)
#undef TOMP_TAPE_HANDLER
label_end:
  return;
#pragma GCC diagnostic pop
#else
  for (; ip->op != kEndOfCode; ++ip) execute(*ip, r);
#endif
}

/// The calling thread's work registers for scalar type T (see the header comment).
template <class T>
std::vector<T>& work_registers(std::size_t size) {
  thread_local std::vector<T> registers;
  if (registers.size() < size) registers.resize(size);
  return registers;
}

}  // namespace detail

/// Applies one operation to scalars of type T (detail::execute; kSinCos gives the sine).
template <class T>
inline T apply(Op op, const T& a, const T& b, const T& c, double imm) {
  T r[5] = {a, b, c, T(), T()};
  detail::execute(Instruction{.op = op, .out = 3, .a = 0, .b = 1, .c = 2, .d = 0, .imm = imm}, r);
  return r[3];
}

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
        num_registers_(num_registers) {
    if (!code_.empty()) code_.push_back(Instruction{.op = detail::kEndOfCode});
  }

  /// Evaluates the program: `load(i)` returns input i (convertible to T) and is called once
  /// for every input the program uses; writes num_outputs() values to out. The inputs are
  /// copied into the registers: a few copies per call are cheaper than reaching every
  /// operand through a table of addresses.
  template <class T, class Load>
  void evaluate(Load&& load, T* out) const {
    T* r = detail::work_registers<T>(static_cast<std::size_t>(num_registers_)).data();
    for (const int input : used_inputs_) r[input] = load(input);
    for (const auto& [reg, value] : constants_) r[reg] = T(value);
    if (!code_.empty()) detail::run<T>(code_.data(), r);
    for (std::size_t i = 0; i < outputs_.size(); ++i) out[i] = r[outputs_[i]];
  }

  /// Number of inputs (the input registers).
  int num_inputs() const { return num_inputs_; }
  /// Number of outputs.
  int num_outputs() const { return static_cast<int>(outputs_.size()); }
  /// Number of instructions.
  int num_instructions() const { return static_cast<int>(code().size()); }
  /// Number of elementary operations the instructions compute (a fused instruction or a
  /// kSinCos counts 2): the measure of common-subexpression elimination and folding,
  /// independent of fusion.
  int num_operations() const;
  /// Number of constant registers.
  int num_constants() const { return static_cast<int>(constants_.size()); }
  /// Number of registers (inputs, constants, instruction results).
  int num_registers() const { return num_registers_; }
  /// The inputs the program reads, ascending.
  const std::vector<int>& used_inputs() const { return used_inputs_; }
  /// The instructions, in execution order.
  std::span<const Instruction> code() const {
    return {code_.data(), code_.empty() ? 0 : code_.size() - 1};
  }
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
  std::vector<Instruction> code_;  // the instructions, then one kEndOfCode if non-empty
  std::vector<int> outputs_;
  int num_registers_ = 0;
};

}  // namespace tomp::model
