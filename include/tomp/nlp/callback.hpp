// SPDX-License-Identifier: Apache-2.0
// The per-iteration callback of the solvers: it observes a record and may ask the solver to
// stop (cancellation). A callable returning void never stops; one returning CallbackAction
// decides. Used by nlp::SlsqpOptions and ocp::SolveOptions.
#pragma once

#include <concepts>
#include <functional>
#include <type_traits>
#include <utility>

namespace tomp::nlp {

/// What a callback asks the solver to do after an iteration.
enum class CallbackAction {
  kContinue,  ///< go on
  kStop,      ///< stop now; the solve ends with status "interrupted" at the current iterate
};

/// A type-erased callback for records of type Record: accepts any callable taking
/// `const Record&` and returning void (observe only) or CallbackAction. Empty by default.
template <class Record>
class IterationCallback {
 public:
  IterationCallback() = default;

  /// Wraps f; a void result means kContinue.
  template <class F>
  requires(!std::same_as<std::remove_cvref_t<F>, IterationCallback> &&
           std::invocable<F&, const Record&>)
      IterationCallback(F f) {  // NOLINT(google-explicit-constructor): assigned from lambdas
    using Result = std::invoke_result_t<F&, const Record&>;
    if constexpr (std::is_void_v<Result>) {
      function_ = [g = std::move(f)](const Record& record) mutable {
        g(record);
        return CallbackAction::kContinue;
      };
    } else {
      static_assert(std::is_same_v<Result, CallbackAction>,
                    "an iteration callback returns void or tomp::nlp::CallbackAction");
      function_ = std::move(f);
    }
  }

  /// True when a callable is set.
  explicit operator bool() const noexcept { return static_cast<bool>(function_); }

  /// Calls the callable (kContinue when empty).
  CallbackAction operator()(const Record& record) const {
    return function_ ? function_(record) : CallbackAction::kContinue;
  }

 private:
  std::function<CallbackAction(const Record&)> function_;
};

}  // namespace tomp::nlp
